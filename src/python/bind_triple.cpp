// Binding of the triple module (triple points of three deforming surfaces): conversions only.
// Surfaces arrive as _core.Surface, fields as _core.OffsetField; points leave as 3-tuples and
// parameters as 2-tuples, like module.cpp's Tracker binding.
#include <pybind11/functional.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "conversions.h"
#include "tracer/triple/triple_cut.h"
#include "tracer/triple/triple_tracker.h"

namespace py = pybind11;
using namespace tracer;

namespace {

using namespace tracer::python;

std::shared_ptr<const DeformingSurface> deforming(const Surface& s, std::shared_ptr<OffsetField> f) {
  return std::make_shared<DeformingSurface>(s, std::move(f));
}

// TripleTrackResult.stats as a dict, one line per field.
const Field<TripleTrackStats> kTripleStats[] = {
    {"seeds", [](const TripleTrackStats& s) { return pyValue(s.seeds); }},
    {"seed_seconds", [](const TripleTrackStats& s) { return pyValue(s.seedSeconds); }},
    {"event_seconds", [](const TripleTrackStats& s) { return pyValue(s.eventSeconds); }},
    {"march_seconds", [](const TripleTrackStats& s) { return pyValue(s.marchSeconds); }},
    {"march_steps", [](const TripleTrackStats& s) { return pyValue(s.march.steps); }},
    {"march_rejected", [](const TripleTrackStats& s) { return pyValue(s.march.rejected); }},
    {"event_cell_triples_solved", [](const TripleTrackStats& s) { return pyValue(s.eventSolve.triplesEvent); }},
    {"event_solver_boxes", [](const TripleTrackStats& s) { return pyValue(s.eventSolve.solver.boxes); }},
};

using Rows = py::array_t<double, py::array::c_style | py::array::forcecast>;

// The rows of an n x K array as vectors (K = 2 or 3).
template <class V>
std::vector<V> fromRows(const Rows& a, const char* what) {
  constexpr int K = V::RowsAtCompileTime;
  if (a.ndim() != 2 || a.shape(1) != K)
    throw py::value_error(std::string(what) + ": expected an n x " + std::to_string(K) + " array");
  std::vector<V> out(a.shape(0));
  const double* d = a.data();
  for (size_t i = 0; i < out.size(); ++i)
    for (int k = 0; k < K; ++k) out[i](k) = d[K * i + k];
  return out;
}

}  // namespace

void bindTriple(py::module_& m) {
  m.def("attach_triple_points", [](const std::vector<std::tuple<int, bool, Rows, Rows, Rows>>& curves,
                                   const std::vector<std::tuple<Tuple3, Tuple2, Tuple2, Tuple2, int>>& marks,
                                   double same) {
    std::vector<PairPolyline> c;
    for (const auto& [pair, closed, points, uv1, uv2] : curves) {
      if (pair < 0 || pair > 2) throw py::value_error("attach_triple_points: pair must be 0 (A-B), 1 (A-C) or 2 (B-C)");
      PairPolyline pl;
      pl.pair = pair;
      pl.closed = closed;
      pl.points = fromRows<Vec3>(points, "points");
      pl.uvFirst = fromRows<Vec2>(uv1, "uv_first");
      pl.uvSecond = fromRows<Vec2>(uv2, "uv_second");
      if (pl.uvFirst.size() != pl.points.size() || pl.uvSecond.size() != pl.points.size())
        throw py::value_error("attach_triple_points: a curve's points and (u, v) rows differ in number");
      c.push_back(std::move(pl));
    }
    std::vector<TripleMark> p;
    for (const auto& [point, a, b, cc, id] : marks) p.push_back({toVec3(point), {toVec2(a), toVec2(b), toVec2(cc)}, id});
    const std::vector<std::vector<TripleVertex>> vertices = attachTriplePoints(c, p, same);
    // Per curve: None if it took no triple point, else (points, uv_first, uv_second, vertices).
    py::list out;
    for (size_t i = 0; i < c.size(); ++i) {
      if (vertices[i].empty()) {
        out.append(py::none());
        continue;
      }
      const PairPolyline& pl = c[i];
      std::vector<std::pair<int, int>> v;
      for (const TripleVertex& x : vertices[i]) v.emplace_back(x.sample, x.id);
      out.append(py::make_tuple(
          rowArray<3>(pl.points.size(), [&](size_t k, double* r) { r[0] = pl.points[k].x(), r[1] = pl.points[k].y(), r[2] = pl.points[k].z(); }),
          rowArray<2>(pl.points.size(), [&](size_t k, double* r) { r[0] = pl.uvFirst[k].x(), r[1] = pl.uvFirst[k].y(); }),
          rowArray<2>(pl.points.size(), [&](size_t k, double* r) { r[0] = pl.uvSecond[k].x(), r[1] = pl.uvSecond[k].y(); }),
          v));
    }
    return out;
  }, py::arg("curves"), py::arg("points"), py::arg("same") = 1e-12,
     "Triple points put into the nearest curve of each pair (triple_cut.h). curves: (pair 0/1/2 for A-B/A-C/B-C, "
     "closed, points n x 3, uv_first n x 2, uv_second n x 2); points: (point, uv_a, uv_b, uv_c, id).");
  m.def("pieces_between", [](int samples, bool closed, const std::vector<std::pair<int, int>>& vertices) {
    std::vector<TripleVertex> v;
    for (const auto& [k, id] : vertices) v.push_back({k, id});
    return piecesBetween(samples, closed, v);
  }, py::arg("samples"), py::arg("closed"), py::arg("vertices"),
     "Sample ranges (first, last) of a curve's pieces between its vertices (sample, id).");

  py::class_<TripleTrackOptions>(m, "TripleTrackOptions", "Options of TripleTracker.")
      .def(py::init<>())
      .def_readwrite("tolerance", &TripleTrackOptions::tolerance,
                     "Newton residual of every reported point, relative to the surfaces' size.")
      .def_readwrite("event_radius", &TripleTrackOptions::eventRadius,
                     "Half-distance of a pair's points below which it is computed from the event.")
      .def_readwrite("events", &TripleTrackOptions::events, "False: no pair events (points only marched).")
      .def_property("max_step", [](const TripleTrackOptions& o) { return o.march.maxStep; },
                    [](TripleTrackOptions& o, double v) { o.march.maxStep = v; })
      .def_property("step_error", [](const TripleTrackOptions& o) { return o.march.stepError; },
                    [](TripleTrackOptions& o, double v) { o.march.stepError = v; });

  py::class_<TriplePoint>(m, "TriplePoint", "A point where the three surfaces meet.")
      .def_property_readonly("point", [](const TriplePoint& p) { return toTuple(p.point); })
      .def_property_readonly("uv_a", [](const TriplePoint& p) { return toTuple(p.uvA); })
      .def_property_readonly("uv_b", [](const TriplePoint& p) { return toTuple(p.uvB); })
      .def_property_readonly("uv_c", [](const TriplePoint& p) { return toTuple(p.uvC); })
      .def_readonly("time", &TriplePoint::t)
      .def_readonly("id", &TriplePoint::id, "Stays with the point from frame to frame.")
      .def("__repr__", [](const TriplePoint& p) {
        return "TriplePoint(id=" + std::to_string(p.id) + ", point=(" + std::to_string(p.point.x()) + ", " +
               std::to_string(p.point.y()) + ", " + std::to_string(p.point.z()) + "))";
      });

  py::class_<TripleFrame>(m, "TripleFrame")
      .def_readonly("time", &TripleFrame::time)
      .def_readonly("triple_points", &TripleFrame::points);

  py::class_<TripleTrackEvent>(m, "TripleEvent")
      .def_readonly("kind", &TripleTrackEvent::kind, "'triple_create', 'triple_annihilate', 'triple_exit' or 'degenerate'.")
      .def_readonly("time", &TripleTrackEvent::time)
      .def_property_readonly("point", [](const TripleTrackEvent& e) { return toTuple(e.point.point); })
      .def_property_readonly("uv_a", [](const TripleTrackEvent& e) { return toTuple(e.point.uvA); })
      .def_property_readonly("uv_b", [](const TripleTrackEvent& e) { return toTuple(e.point.uvB); })
      .def_property_readonly("uv_c", [](const TripleTrackEvent& e) { return toTuple(e.point.uvC); })
      .def_property_readonly("ids", [](const TripleTrackEvent& e) { return std::make_tuple(e.ids[0], e.ids[1]); },
                             "Ids of the two points created or removed (the second -1 for an exit); for 'degenerate', the "
                             "numbers of points dropped and found afresh.");

  py::class_<TripleTrackResult>(m, "TripleTrackResult")
      .def_readonly("frames", &TripleTrackResult::frames)
      .def_readonly("events", &TripleTrackResult::events)
      .def_property_readonly("stats", [](const TripleTrackResult& r) { return toDict(r.stats, kTripleStats); });

  py::class_<TripleTracker>(m, "TripleTracker", "Triple points of three deforming surfaces over time.")
      .def(py::init([](const Surface& a, std::shared_ptr<OffsetField> fa, const Surface& b,
                       std::shared_ptr<OffsetField> fb, const Surface& c, std::shared_ptr<OffsetField> fc,
                       const TripleTrackOptions& o) {
             return std::make_unique<TripleTracker>(deforming(a, fa), deforming(b, fb), deforming(c, fc), o);
           }),
           py::arg("surface_a"), py::arg("field_a"), py::arg("surface_b"), py::arg("field_b"), py::arg("surface_c"),
           py::arg("field_c"), py::arg("options") = TripleTrackOptions())
      .def(py::init([](std::shared_ptr<DeformingSurface> a, std::shared_ptr<DeformingSurface> b,
                       std::shared_ptr<DeformingSurface> c, const TripleTrackOptions& o) {
             return std::make_unique<TripleTracker>(a, b, c, o);
           }),
           py::arg("a"), py::arg("b"), py::arg("c"), py::arg("options") = TripleTrackOptions())
      .def("run", [](const TripleTracker& t, const std::vector<double>& times, py::object progress) {
        const TripleProgress cb = progressCallback(progress);
        py::gil_scoped_release release;
        return t.run(times, cb);
      }, py::arg("times"), py::arg("progress") = py::none(),
         "Frames at `times` (monotone); progress(done, total, t) may return False to cancel.");
}
