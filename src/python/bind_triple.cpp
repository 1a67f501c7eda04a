// Binding of the triple module (triple points of three deforming surfaces): conversions only.
// Surfaces arrive as _core.Surface, fields as _core.OffsetField; points leave as 3-tuples and
// parameters as 2-tuples, like module.cpp's Tracker binding.
#include <pybind11/functional.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "conversions.h"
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

}  // namespace

void bindTriple(py::module_& m) {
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
