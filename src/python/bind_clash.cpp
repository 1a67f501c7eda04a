// Binding of the clash study (clash_study.h): conversions only. Parts arrive as _core.ShapeSide
// objects (made in Python as for a whole object); each tracked pair's result leaves as a
// _core.ShapeTrackResult (bind_shape.cpp), kept inside the study's result.
#include <pybind11/functional.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "conversions.h"
#include "shape_result.h"
#include "tracer/clash/clash_study.h"
#include "tracer/core/error.h"

namespace py = pybind11;
using namespace tracer;

namespace {

using namespace tracer::python;

const Field<ClashStats> kClashStats[] = {
    {"parts", [](const ClashStats& s) { return pyValue(s.parts); }},
    {"pairs", [](const ClashStats& s) { return pyValue(s.pairs); }},
    {"near", [](const ClashStats& s) { return pyValue(s.near); }},
    {"culled", [](const ClashStats& s) { return pyValue(s.culled); }},
    {"tracked", [](const ClashStats& s) { return pyValue(s.tracked); }},
    {"permanent", [](const ClashStats& s) { return pyValue(s.permanent); }},
    {"fallbacks", [](const ClashStats& s) { return pyValue(s.sampled); }},
    {"fallback_reasons", [](const ClashStats& s) { return pyValue(s.fallbackReasons); }},
    {"face_pairs", [](const ClashStats& s) { return pyValue(s.facePairs); }},
    {"face_fallbacks", [](const ClashStats& s) { return pyValue(s.faceFallbacks); }},
    {"unverified_frames", [](const ClashStats& s) { return pyValue(s.unverifiedFrames); }},
    {"box_tests", [](const ClashStats& s) { return pyValue(s.boxTests); }},
    {"proven", [](const ClashStats& s) { return pyValue(s.proven); }},
    {"distance_checks", [](const ClashStats& s) { return pyValue(s.distanceChecks); }},
    {"box_seconds", [](const ClashStats& s) { return pyValue(s.boxSeconds); }},
    {"cull_seconds", [](const ClashStats& s) { return pyValue(s.cullSeconds); }},
    {"permanent_seconds", [](const ClashStats& s) { return pyValue(s.permanentSeconds); }},
    {"prove_seconds", [](const ClashStats& s) { return pyValue(s.proveSeconds); }},
    {"track_seconds", [](const ClashStats& s) { return pyValue(s.trackSeconds); }},
};

const char* kindName(ClashKind k) {
  switch (k) {
    case ClashKind::Culled:
      return "culled";
    case ClashKind::Tracked:
      return "tracked";
    case ClashKind::Permanent:
      return "permanent";
    case ClashKind::Sampled:
      return "sampled";
  }
  return "";
}

// A near pair as a dict: a, b, kind, t0, t1, face_pairs, reason, point, sampled_intervals.
py::dict pairDict(const ClashPair& p) {
  py::dict d;
  d["a"] = p.a;
  d["b"] = p.b;
  d["kind"] = kindName(p.kind);
  d["t0"] = p.t0;
  d["t1"] = p.t1;
  d["face_pairs"] = p.facePairs.size();
  d["reason"] = p.reason;
  d["point"] = toTuple(p.point);
  std::vector<std::tuple<double, double, bool, bool>> iv;
  for (const ContactInterval& c : p.sampledIntervals) iv.emplace_back(c.begin, c.end, c.fromStart, c.toEnd);
  d["sampled_intervals"] = iv;
  return d;
}

// A run's result: the pairs (their whole-object results moved into `results`, one per pair;
// empty for the pairs not tracked).
struct PyClashResult {
  ClashResult meta;
  std::vector<PyShapeResult> results;
  double coreSeconds = 0, coreCpuSeconds = 0;
};

}  // namespace

void bindClash(py::module_& m) {
  py::class_<ClashStudy>(m, "ClashStudy", "The clash study of N moving parts (clash_study.h).")
      .def(py::init([](const std::vector<std::shared_ptr<ShapeSide>>& sides, const std::vector<std::string>& names,
                       double t0, double t1, const TrackOptions& o, int slabs, double join, bool parallel) {
        if (names.size() != sides.size()) throw InvalidInput("ClashStudy: one name per part is needed");
        std::vector<ClashPart> parts;
        for (size_t i = 0; i < sides.size(); ++i) parts.push_back({sides[i], names[i]});
        ClashOptions co;
        co.track.track = o;
        co.track.joinDistance = join;
        co.slabs = slabs;
        co.parallel = parallel;
        py::gil_scoped_release release;
        return std::make_unique<ClashStudy>(std::move(parts), t0, t1, co);
      }), py::arg("parts"), py::arg("names"), py::arg("t0"), py::arg("t1"), py::arg("options"),
         py::arg("slabs") = 64, py::arg("join_distance") = 0.0, py::arg("parallel") = true)
      .def_property_readonly("stats", [](const ClashStudy& s) { return toDict(s.stats(), kClashStats); })
      .def_property_readonly("pairs", [](const ClashStudy& s) {
        py::list out;
        for (const ClashPair& p : s.pairs()) out.append(pairDict(p));
        return out;
      }, "The near pairs not culled, before the run: dicts of a, b, kind, t0, t1, face_pairs, reason, point.")
      .def("run", [](const ClashStudy& s, const std::vector<double>& times, py::object progress) {
        const ProgressCallback cb = progressCallback(progress);
        PyClashResult out;
        {
          py::gil_scoped_release release;
          const Stopwatch clock;
          out.meta = s.run(times, cb);
          out.coreSeconds = clock.wall();
          out.coreCpuSeconds = clock.cpu();
          for (ClashPair& p : out.meta.pairs) {
            PyShapeResult r;
            r.tolerance = s.options().track.track.tolerance;
            r.result = std::move(p.result);
            out.results.push_back(std::move(r));
          }
        }
        return out;
      }, py::arg("times"), py::arg("progress") = py::none(),
         "Tracks the near pairs at `times`; progress(done, total, t) may return False to cancel.");

  py::class_<PyClashResult>(m, "ClashResult")
      .def_property_readonly("times", [](const PyClashResult& r) { return r.meta.times; })
      .def_property_readonly("stats", [](const PyClashResult& r) { return toDict(r.meta.stats, kClashStats); })
      .def_property_readonly("verified", [](const PyClashResult& r) {
        return std::vector<bool>(r.meta.verified.begin(), r.meta.verified.end());
      }, "Per frame: every pair's frame verified (no fallback).")
      .def_property_readonly("pairs", [](const PyClashResult& r) {
        py::list out;
        for (const ClashPair& p : r.meta.pairs) out.append(pairDict(p));
        return out;
      })
      .def("pair_result", [](const PyClashResult& r, size_t q) -> const PyShapeResult& {
        if (q >= r.results.size()) throw py::index_error("pair index out of range");
        return r.results[q];
      }, py::arg("pair"), py::return_value_policy::reference_internal,
         "Pair q's whole-object result (a ShapeTrackResult; empty unless it was tracked).")
      .def_readonly("core_seconds", &PyClashResult::coreSeconds)
      .def_readonly("core_cpu_seconds", &PyClashResult::coreCpuSeconds);
}
