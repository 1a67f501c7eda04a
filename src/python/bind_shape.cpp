// Binding of the whole-shape tracker (shape_tracker.h): conversions only. Shapes arrive as BREP
// strings with one _core.DeformingSurface per face (made in Python from shape_surfaces() and the
// side's field); a run's wires and pair curves leave as NumPy arrays made per frame on request.
#include <BRep_Builder.hxx>
#include <BRepTools.hxx>
#include <Standard_Failure.hxx>
#include <TopoDS_Shape.hxx>
#include <pybind11/functional.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <sstream>

#include "conversions.h"
#include "shape_result.h"
#include "tracer/core/error.h"
#include "tracer/track/curve_fit.h"
#include "tracer/track/shape_tracker.h"
#include "tracer/track/wire_shape.h"

namespace py = pybind11;
using namespace tracer;

py::dict trackStatsDict(const TrackStats& s);  // module.cpp

namespace {

using namespace tracer::python;

TopoDS_Shape shapeFromBrep(const std::string& brep, const char* what) {
  if (brep.empty()) throw InvalidInput(std::string(what) + ": empty BREP string");
  std::istringstream in(brep);
  TopoDS_Shape shape;
  BRep_Builder builder;
  BRepTools::Read(shape, in, builder);
  if (shape.IsNull()) throw InvalidInput(std::string(what) + ": the BREP string holds no shape");
  return shape;
}

const Field<ShapeTrackStats> kShapeStats[] = {
    {"faces_a", [](const ShapeTrackStats& s) { return pyValue(s.facesA); }},
    {"faces_b", [](const ShapeTrackStats& s) { return pyValue(s.facesB); }},
    {"pairs", [](const ShapeTrackStats& s) { return pyValue(s.pairs); }},
    {"tracked_pairs", [](const ShapeTrackStats& s) { return pyValue(s.tracked); }},
    {"fallbacks", [](const ShapeTrackStats& s) { return pyValue(s.fallbacks); }},
    {"fallback_reasons", [](const ShapeTrackStats& s) { return pyValue(s.fallbackReasons); }},
    {"unverified_frames", [](const ShapeTrackStats& s) { return pyValue(s.unverifiedFrames); }},
    {"event_fallbacks", [](const ShapeTrackStats& s) { return pyValue(s.eventFallbacks); }},
    {"evolution_reseeds", [](const ShapeTrackStats& s) { return pyValue(s.evolutionReseeds); }},
    {"degenerate_pieces", [](const ShapeTrackStats& s) { return pyValue(s.degeneratePieces); }},
    {"pole_passes", [](const ShapeTrackStats& s) { return pyValue(s.polePasses); }},
    {"contact_mismatches", [](const ShapeTrackStats& s) { return pyValue(s.contactMismatches); }},
    {"cull_seconds", [](const ShapeTrackStats& s) { return pyValue(s.cullSeconds); }},
    {"track_seconds", [](const ShapeTrackStats& s) { return pyValue(s.trackSeconds); }},
    {"join_seconds", [](const ShapeTrackStats& s) { return pyValue(s.joinSeconds); }},
};

// Per-frame scalars: ShapeTrackResult.frame_fields() gives each as a list over the frames.
const Field<ShapeFrame> kShapeFrameFields[] = {
    {"time", [](const ShapeFrame& f) { return pyValue(f.time); }},
    {"wire_count", [](const ShapeFrame& f) { return pyValue(f.wires.size()); }},
    {"verified", [](const ShapeFrame& f) { return pyValue(f.verified); }},
    {"unjoined", [](const ShapeFrame& f) { return pyValue(f.unjoined); }},
};

py::array_t<double> pointRows(const std::vector<Sample>& s) {
  return rowArray<3>(s.size(), [&](size_t k, double* row) {
    row[0] = s[k].p.x(), row[1] = s[k].p.y(), row[2] = s[k].p.z();
  });
}

}  // namespace

void bindShape(py::module_& m) {
  m.def("shape_surfaces", [](const std::string& brep) {
    const TopoDS_Shape shape = shapeFromBrep(brep, "shape");
    std::vector<Surface> out;
    for (const TopoDS_Face& f : ShapeSide::facesOf(shape)) out.push_back(Surface::fromFace(f));
    if (out.empty()) throw InvalidInput("shape: it holds no face (a solid, shell, compound or faces are needed)");
    return out;
  }, py::arg("brep"), "The surface of every face of the shape in a BREP string, in shape.Faces order.");

  py::class_<ShapeSide, std::shared_ptr<ShapeSide>>(m, "ShapeSide", "A shape's faces as deforming surfaces, and its edges.")
      .def(py::init([](const std::string& brep, const std::vector<std::shared_ptr<DeformingSurface>>& surfaces) {
        std::vector<std::shared_ptr<const DeformingSurface>> s(surfaces.begin(), surfaces.end());
        return std::make_shared<ShapeSide>(shapeFromBrep(brep, "shape"), std::move(s));
      }), py::arg("brep"), py::arg("surfaces"))
      .def_property_readonly("face_count", &ShapeSide::faceCount)
      .def("shared_edges", [](const ShapeSide& s) {
        // (edge index, faces) of every edge bounding two faces or more.
        std::vector<std::pair<int, std::vector<int>>> out;
        for (const ShapeEdge& e : s.edges())
          if (e.faces.size() > 1) out.emplace_back(e.index, e.faces);
        return out;
      });

  py::class_<PyShapeResult>(m, "ShapeTrackResult")
      .def_property_readonly("pairs", [](const PyShapeResult& r) {
        std::vector<std::tuple<int, int, double, double>> out;
        for (const ShapePair& p : r.result.pairs) out.emplace_back(p.faceA, p.faceB, p.t0, p.t1);
        return out;
      }, "The tracked face pairs: (face of A, face of B, t0, t1 of the part of the run they are tracked on).")
      .def_property_readonly("stats", [](const PyShapeResult& r) { return toDict(r.result.stats, kShapeStats); })
      .def("pair_stats", [](const PyShapeResult& r, size_t p) { return trackStatsDict(r.pair(p).stats); },
           py::arg("pair"), "Pair p's tracker counters (as TrackResult.stats).")
      .def_readonly("core_seconds", &PyShapeResult::coreSeconds)
      .def_readonly("core_cpu_seconds", &PyShapeResult::coreCpuSeconds)
      .def("__len__", [](const PyShapeResult& r) { return r.result.frames.size(); })
      .def("frame_fields", [](const PyShapeResult& r) {
        py::dict out = toLists(r.result.frames, kShapeFrameFields);
        py::list loops(r.result.frames.size());
        for (size_t i = 0; i < r.result.frames.size(); ++i) {
          size_t n = 0;
          for (const TrackResult& p : r.result.pairResults) n += p.frames[i].loops.size();
          loops[i] = n;
        }
        out["loop_count"] = loops;
        return out;
      }, "Per-frame scalars (time, wire_count, loop_count, verified, unjoined): name -> list over the frames.")
      .def("frame_wires", [](const PyShapeResult& r, size_t i) {
        // Per wire: (points n x 3 array, closed, pieces as (pair, loop, reversed)).
        const ShapeFrame& f = r.frame(i);
        const std::vector<PairCurves> curves = r.result.curves(i);
        py::list out;
        for (const Wire& w : f.wires) {
          std::vector<std::tuple<int, int, bool>> pieces;
          for (const WirePiece& p : w.pieces) pieces.emplace_back(p.pair, p.loop, p.reversed);
          out.append(py::make_tuple(pointRows(wireSamples(curves, w)), w.closed, pieces));
        }
        return out;
      }, py::arg("index"))
      .def("frame_points", [](const PyShapeResult& r, size_t i) {
        // Every pair's isolated points at frame i (a creation or annihilation at its very time).
        py::list out;
        for (size_t p = 0; p < r.result.pairResults.size(); ++p) {
          const TrackResult& res = r.pair(p);
          if (i >= res.frames.size()) throw py::index_error("frame index out of range");
          for (const Vec3& q : res.frames[i].points) out.append(py::make_tuple(q.x(), q.y(), q.z()));
        }
        return out;
      }, py::arg("index"))
      .def("pair_frame", [](const PyShapeResult& r, size_t p, size_t i) {
        // Pair p's curves at frame i: (sample_time, verified, [(points, closed, ends)]).
        const TrackResult& res = r.pair(p);
        if (i >= res.frames.size()) throw py::index_error("frame index out of range");
        const Frame& f = res.frames[i];
        const IntersectionPair& geo = *r.result.pairGeometry[p];
        py::list loops;
        for (const Loop& l : f.loops) {
          std::vector<std::pair<std::string, std::string>> ends;
          if (!l.closed)
            for (const CurveEnd& e : l.ends)
              ends.emplace_back(e.side == 0 ? "A" : e.side == 1 ? "B" : "",
                                e.onBoundary() ? boundaryName((e.side == 0 ? geo.a() : geo.b()).base(), e.curve) : "");
          loops.append(py::make_tuple(pointRows(l.samples), l.closed, ends));
        }
        return py::make_tuple(f.sampleTime, f.verified, loops);
      }, py::arg("pair"), py::arg("frame"))
      .def("pair_loop_face_parameters", [](const PyShapeResult& r, size_t p, size_t i, size_t j, int side) {
        if (side != 0 && side != 1) throw py::value_error("side must be 0 (shape A's face) or 1 (shape B's face)");
        const TrackResult& res = r.pair(p);
        if (i >= res.frames.size() || j >= res.frames[i].loops.size()) throw py::index_error("loop index out of range");
        const Loop& l = res.frames[i].loops[j];
        const IntersectionPair& geo = *r.result.pairGeometry[p];
        const Surface& s = (side == 0 ? geo.a() : geo.b()).base();
        return rowArray<2>(l.samples.size(), [&](size_t k, double* row) {
          const Vec2 uv = s.faceParameters(side == 0 ? l.samples[k].s : l.samples[k].sh);
          row[0] = uv.x(), row[1] = uv.y();
        });
      }, py::arg("pair"), py::arg("frame"), py::arg("loop"), py::arg("side"))
      .def("pair_events", [](const PyShapeResult& r, size_t p) {
        // Pair p's events, each with its (u, v) on both faces' own surfaces.
        const TrackResult& res = r.pair(p);
        const IntersectionPair& geo = *r.result.pairGeometry[p];
        py::list out;
        for (const Event& e : res.events)
          out.append(py::make_tuple(e, toTuple(geo.a().base().faceParameters(e.uvA)),
                                    toTuple(geo.b().base().faceParameters(e.uvB))));
        return out;
      }, py::arg("pair"))
      .def_property_readonly("contact_events", [](const PyShapeResult& r) {
        py::list out;
        for (const ContactEvent& e : r.result.contact.events) {
          py::dict d;
          d["kind"] = e.kind;
          d["time"] = e.time;
          d["point"] = toTuple(e.point);
          d["pair"] = e.pair;
          d["event"] = e.event;
          d["exact"] = e.exact;
          out.append(d);
        }
        return out;
      }, "contact_begin / contact_end: dicts of kind, time, point, pair, event (index in the pair's events), exact.")
      .def_property_readonly("contact_intervals", [](const PyShapeResult& r) {
        std::vector<std::tuple<double, double, bool, bool>> out;
        for (const ContactInterval& c : r.result.contact.intervals) out.emplace_back(c.begin, c.end, c.fromStart, c.toEnd);
        return out;
      }, "(begin, end, from_start, to_end) of every interval of contact.")
      .def_property_readonly("first_contact", [](const PyShapeResult& r) -> py::object {
        if (!r.result.contact.contact) return py::none();
        return py::make_tuple(r.result.contact.firstContact, toTuple(r.result.contact.firstPoint));
      }, "(time, point) of the first contact, None if the shapes never meet.")
      .def("frame_brep", [](const PyShapeResult& r, size_t i, double tolerance) {
        r.frame(i);
        std::string brep;
        {
          py::gil_scoped_release release;
          brep = toBrepString(wiresToCompound(r.result, i, tolerance));
        }
        return brep;
      }, py::arg("index"), py::arg("tolerance"),
         "BREP string of a compound with one wire per wire of frame `index` (B-spline edges within tolerance).");

  py::class_<ShapeTracker>(m, "ShapeTracker")
      .def(py::init([](std::shared_ptr<ShapeSide> a, std::shared_ptr<ShapeSide> b, double t0, double t1,
                       const TrackOptions& o, int slabs, double join, bool parallel) {
        ShapeTrackOptions so;
        so.track = o;
        so.cullSlabs = slabs;
        so.joinDistance = join;
        so.parallel = parallel;
        return std::make_unique<ShapeTracker>(a, b, t0, t1, so);
      }), py::arg("a"), py::arg("b"), py::arg("t0"), py::arg("t1"), py::arg("options"),
         py::arg("cull_slabs") = 64, py::arg("join_distance") = 0.0, py::arg("parallel") = true)
      .def("even_times", &ShapeTracker::evenTimes, py::arg("frames"))
      .def_property_readonly("pairs", [](const ShapeTracker& t) {
        std::vector<std::tuple<int, int, double, double>> out;
        for (const ShapePair& p : t.pairs()) out.emplace_back(p.faceA, p.faceB, p.t0, p.t1);
        return out;
      })
      .def("run", [](const ShapeTracker& t, const std::vector<double>& times, py::object progress) {
        const ProgressCallback cb = progressCallback(progress);
        PyShapeResult out;
        out.tolerance = t.options().track.tolerance;
        {
          py::gil_scoped_release release;
          const Stopwatch clock;
          out.result = t.run(times, cb);
          out.coreSeconds = clock.wall();
          out.coreCpuSeconds = clock.cpu();
        }
        return out;
      }, py::arg("times"), py::arg("progress") = py::none(),
         "Frames at `times`; progress(done, total, t) may return False to cancel.");
}
