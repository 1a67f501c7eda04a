// Tracer._core: the pybind11 binding of the C++ core. Conversions only: shapes arrive as
// BREP strings, vectors as 3-tuples; results leave as plain tuples and lists, and a run's
// samples as NumPy arrays made per frame on request (the result stays in C++). Every C++
// failure is translated here, once, into a Python exception of the same meaning.
#include <Standard_Failure.hxx>
#include <pybind11/functional.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <array>
#include <sstream>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include "conversions.h"
#include "tracer/core/error.h"
#include "tracer/track/curve_fit.h"
#include "tracer/track/tracker.h"

namespace py = pybind11;
using namespace tracer;

namespace {

using namespace tracer::python;

EvolutionField parseField(const std::string& name) {
  if (name == "zeta") return EvolutionField::Zeta;
  if (name == "eta") return EvolutionField::Eta;
  if (name == "chi") return EvolutionField::Chi;
  throw InvalidInput("evolution field must be 'zeta', 'eta' or 'chi', not '" + name + "'");
}

std::string fieldName(EvolutionField f) {
  switch (f) {
    case EvolutionField::Zeta: return "zeta";
    case EvolutionField::Eta: return "eta";
    case EvolutionField::Chi: return "chi";
  }
  return "?";
}

// A run's result with the pair it came from, so that curves can be fitted on demand, and the
// time the C++ run took (the rest of Tracker.run's time is the Python result's).
struct PyTrackResult {
  TrackResult result;
  std::shared_ptr<const IntersectionPair> pair;
  double tolerance = 1e-7;
  double coreSeconds = 0, coreCpuSeconds = 0;

  const Frame& frame(size_t i) const {
    if (i >= result.frames.size()) throw py::index_error("frame index out of range");
    return result.frames[i];
  }
  const Loop& loop(size_t i, size_t j) const {
    const Frame& f = frame(i);
    if (j >= f.loops.size()) throw py::index_error("loop index out of range");
    return f.loops[j];
  }
};

// res.stats: TrackStats as a dict, one line per field.
const Field<TrackStats> kTrackStats[] = {
    {"steps", [](const TrackStats& s) { return pyValue(s.steps); }},
    {"dense_frames", [](const TrackStats& s) { return pyValue(s.denseFrames); }},
    {"pole_passes", [](const TrackStats& s) { return pyValue(s.polePasses); }},
    {"edge_contacts", [](const TrackStats& s) { return pyValue(s.edgeContacts); }},
    {"degenerate_pieces", [](const TrackStats& s) { return pyValue(s.degeneratePieces); }},
    {"pole_duplicates", [](const TrackStats& s) { return pyValue(s.poleDuplicates); }},
    {"rejected_steps", [](const TrackStats& s) { return pyValue(s.rejectedSteps); }},
    {"samples_evolved", [](const TrackStats& s) { return pyValue(s.samplesEvolved); }},
    {"velocities_evaluated", [](const TrackStats& s) { return pyValue(s.velocitiesEvaluated); }},
    {"refine_iterations", [](const TrackStats& s) { return pyValue(s.refineIterations); }},
    {"mean_refine_iterations", [](const TrackStats& s) { return pyValue(s.meanRefineIterations()); }},
    {"inserted", [](const TrackStats& s) { return pyValue(s.inserted); }},
    {"deleted", [](const TrackStats& s) { return pyValue(s.deleted); }},
    {"seed_intss_lines", [](const TrackStats& s) { return pyValue(s.seed.intssLines); }},
    {"seed_points", [](const TrackStats& s) { return pyValue(s.seed.seedPoints); }},
    {"seed_marched", [](const TrackStats& s) { return pyValue(s.seed.marched); }},
    {"seed_grid_points", [](const TrackStats& s) { return pyValue(s.seed.gridPoints); }},
    {"seed_grid_curves", [](const TrackStats& s) { return pyValue(s.seed.gridCurves); }},
    {"seed_complete", [](const TrackStats& s) { return pyValue(s.seed.complete()); }},
    {"seed_solver_backup", [](const TrackStats& s) { return pyValue(s.seed.solverBackup); }},
    {"fallbacks", [](const TrackStats& s) { return pyValue(s.fallbacks); }},
    {"retries", [](const TrackStats& s) { return pyValue(s.retries); }},
    {"evolution_reseeds", [](const TrackStats& s) { return pyValue(s.evolutionReseeds); }},
    {"near_event_frames", [](const TrackStats& s) { return pyValue(s.nearEventFrames); }},
    {"refined_back_frames", [](const TrackStats& s) { return pyValue(s.refinedBackFrames); }},
    {"seeded_frames", [](const TrackStats& s) { return pyValue(s.seededFrames); }},
    {"unverified_frames", [](const TrackStats& s) { return pyValue(s.unverifiedFrames); }},
    {"snapshot_fallbacks", [](const TrackStats& s) { return pyValue(s.snapshotFallbacks); }},
    {"fallback_reasons", [](const TrackStats& s) { return pyValue(s.fallbackReasons); }},
    {"search_seconds", [](const TrackStats& s) { return pyValue(s.searchSeconds); }},
    {"boundary_seconds", [](const TrackStats& s) { return pyValue(s.boundarySeconds); }},
    {"seed_seconds", [](const TrackStats& s) { return pyValue(s.seedSeconds); }},
    {"evolve_seconds", [](const TrackStats& s) { return pyValue(s.evolveSeconds); }},
    {"run_seconds", [](const TrackStats& s) { return pyValue(s.runSeconds); }},
};

// Per-frame scalars, one line per field: TrackResult.frame_fields() gives each as a list over
// the frames, and the Python Frame shows every one as an attribute (f.time, f.loop_count, ...).
const Field<Frame> kFrameFields[] = {
    {"time", [](const Frame& f) { return pyValue(f.time); }},
    {"sample_time", [](const Frame& f) { return pyValue(f.sampleTime); }},
    {"loop_count", [](const Frame& f) { return pyValue(f.loops.size()); }},
    {"verified", [](const Frame& f) { return pyValue(f.verified); }},
};

// An open loop's ends as (face, boundary name), e.g. ('A', 'u0') or ('B', 'edge3'); [] for a
// closed loop.
std::vector<std::pair<std::string, std::string>> endNames(const PyTrackResult& r, const Loop& l) {
  std::vector<std::pair<std::string, std::string>> out;
  if (l.closed) return out;
  for (const CurveEnd& e : l.ends) {
    if (!e.onBoundary()) {
      out.emplace_back("", "");
      continue;
    }
    const Surface& s = (e.side == 0 ? r.pair->a() : r.pair->b()).base();
    out.emplace_back(e.side == 0 ? "A" : "B", boundaryName(s, e.curve));
  }
  return out;
}

}  // namespace

// A TrackStats as the dict res.stats gives (bind_shape.cpp: each face pair's).
py::dict trackStatsDict(const TrackStats& s) { return toDict(s, kTrackStats); }

// bind_trace.cpp: curves on surfaces by ODEs.
void bindTrace(py::module_& m);
// bind_triple.cpp: triple points of three surfaces.
void bindTriple(py::module_& m);
// bind_shape.cpp: whole shapes (many faces on either side).
void bindShape(py::module_& m);
// bind_clash.cpp: the clash study of many moving parts.
void bindClash(py::module_& m);

PYBIND11_MODULE(_core, m) {
  m.doc() = "Tracer C++ core: deforming-surface intersection tracking (conversions only).";

#if defined(__GLIBC__)
  // A run's frames are many small blocks (the demo's 1001 frames: 10 MB of samples). glibc gives
  // free memory at the top of its heap back to the system once 128 KB lie there, so a run after
  // a freed result (a feature recomputed, a macro run again) faults every page in again, which
  // on a virtual machine can cost as much as the tracking itself. glibc raises both thresholds
  // on its own (to the size of a large freed block: at most 32 MB, and twice that) once such a
  // block is freed; they are set to those values at once.
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 64 << 20);
#endif

  // Exceptions: one Python class per C++ class, translated once here.
  static py::exception<Error> tracerError(m, "TracerError", PyExc_RuntimeError);
  static py::object invalidInput = py::reinterpret_steal<py::object>(PyErr_NewExceptionWithDoc(
      "_core.InvalidInputError", "Bad input: the message names the problem.",
      py::make_tuple(tracerError, py::handle(PyExc_ValueError)).release().ptr(), nullptr));
  static py::object degenerate = py::reinterpret_steal<py::object>(PyErr_NewExceptionWithDoc(
      "_core.DegenerateGeometryError", "Degenerate geometry where regular geometry is needed.",
      py::make_tuple(tracerError, py::handle(PyExc_ValueError)).release().ptr(), nullptr));
  static py::exception<NotConverged> notConverged(m, "NotConvergedError", tracerError.ptr());
  static py::exception<Cancelled> cancelled(m, "CancelledError", tracerError.ptr());
  static py::object unsupported = py::reinterpret_steal<py::object>(PyErr_NewExceptionWithDoc(
      "_core.UnsupportedError", "A capability this version does not have yet.",
      py::make_tuple(tracerError, py::handle(PyExc_NotImplementedError)).release().ptr(), nullptr));
  static py::exception<Standard_Failure> kernelError(m, "GeometryKernelError", tracerError.ptr());
  m.attr("InvalidInputError") = invalidInput;
  m.attr("DegenerateGeometryError") = degenerate;
  m.attr("UnsupportedError") = unsupported;
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InvalidInput& e) {
      PyErr_SetString(invalidInput.ptr(), e.what());
    } catch (const DegenerateGeometry& e) {
      PyErr_SetString(degenerate.ptr(), e.what());
    } catch (const NotConverged& e) {
      PyErr_SetString(notConverged.ptr(), e.what());
    } catch (const Cancelled& e) {
      PyErr_SetString(cancelled.ptr(), e.what());
    } catch (const Unsupported& e) {
      PyErr_SetString(unsupported.ptr(), e.what());
    } catch (const Error& e) {
      PyErr_SetString(tracerError.ptr(), e.what());
    } catch (const Standard_Failure& e) {
      std::ostringstream msg;
      msg << "OCCT " << e.DynamicType()->Name() << ": " << e.GetMessageString();
      PyErr_SetString(kernelError.ptr(), msg.str().c_str());
    }
  });

  py::class_<Surface>(m, "Surface", "A face's surface as an exact B-spline on its UV box.")
      .def_static("from_brep", &Surface::fromBrep, py::arg("brep"),
                  "The surface of the single face in a BREP string (Part.Shape.exportBrepToString()).")
      .def_property_readonly("box", [](const Surface& s) {
        return std::make_tuple(s.box().u0, s.box().u1, s.box().v0, s.box().v1);
      })
      .def_property_readonly("periodic", [](const Surface& s) {
        return std::make_tuple(s.periodic(0), s.periodic(1));
      })
      .def_property_readonly("rational", [](const Surface& s) { return s.patches().rational(); })
      .def("point", [](const Surface& s, double u, double v) { return toTuple(s.point({u, v})); })
      .def("d1", [](const Surface& s, double u, double v) {
        const SurfaceD1 d = s.d1({u, v});
        return std::make_tuple(toTuple(d.p), toTuple(d.du), toTuple(d.dv));
      });

  py::class_<OffsetField, std::shared_ptr<OffsetField>>(m, "OffsetField", "U(s) of X(s,t) = x(s) + t U(s).")
      .def("value", [](const OffsetField& f, double u, double v) { return toTuple(f.value({u, v})); })
      .def("__repr__", &OffsetField::describe);
  m.def("static_field", [] { return std::const_pointer_cast<OffsetField>(makeStaticField()); });
  m.def("translation_field", [](const Tuple3& v) {
    return std::const_pointer_cast<OffsetField>(makeTranslationField(toVec3(v)));
  }, py::arg("vector"));
  m.def("morph_field", [](const Surface& base, const Surface& target) {
    return std::const_pointer_cast<OffsetField>(makeMorphField(base, target));
  }, py::arg("base"), py::arg("target"));
  m.def("normal_offset_field", [](const Surface& base, double d, double tol) {
    py::gil_scoped_release release;
    return std::const_pointer_cast<OffsetField>(makeNormalOffsetField(base, d, tol));
  }, py::arg("base"), py::arg("distance"), py::arg("tolerance"));
  m.def("pole_field", [](const Surface& base, const std::vector<std::vector<Tuple3>>& poles) {
    std::vector<std::vector<Vec3>> p;
    for (const auto& row : poles) {
      p.emplace_back();
      for (const auto& v : row) p.back().push_back(toVec3(v));
    }
    return std::const_pointer_cast<OffsetField>(makePoleField(base, p));
  }, py::arg("base"), py::arg("poles"));
  m.def("pole_counts", [](const Surface& base) {
    return std::make_tuple(base.bspline()->NbUPoles(), base.bspline()->NbVPoles());
  }, py::arg("base"), "Rows and columns of poles a pole field on this surface needs.");

  py::class_<RigidMotion, std::shared_ptr<RigidMotion>>(m, "RigidMotion",
                                                        "A rigid motion g(t) of a face: rotation, screw or keyframed placements.")
      .def("apply", [](const RigidMotion& g, const Tuple3& y, double t) { return toTuple(g.at(t).apply(toVec3(y))); },
           py::arg("point"), py::arg("t"), "g(t) applied to a point of the face as given.")
      .def("__repr__", &RigidMotion::describe);
  // Angles in radians here (the Python package converts FreeCAD's degrees).
  m.def("rotation_motion", [](const Tuple3& c, const Tuple3& k, double angle, double t0, double t1) {
    return std::const_pointer_cast<RigidMotion>(makeRotationMotion(toVec3(c), toVec3(k), angle, t0, t1));
  }, py::arg("center"), py::arg("axis"), py::arg("angle"), py::arg("t0"), py::arg("t1"));
  m.def("screw_motion", [](const Tuple3& c, const Tuple3& k, double angle, double advance, double t0, double t1) {
    return std::const_pointer_cast<RigidMotion>(makeScrewMotion(toVec3(c), toVec3(k), angle, advance, t0, t1));
  }, py::arg("center"), py::arg("axis"), py::arg("angle"), py::arg("advance"), py::arg("t0"), py::arg("t1"));
  // Placements as (3 rows of the rotation matrix, translation).
  m.def("placement_motion", [](const std::vector<double>& times,
                               const std::vector<std::pair<std::array<Tuple3, 3>, Tuple3>>& placements) {
    std::vector<Rigid> g;
    for (const auto& [rows, p] : placements) {
      Rigid r;
      for (int i = 0; i < 3; ++i) r.R.row(i) = toVec3(rows[i]).transpose();
      r.p = toVec3(p);
      g.push_back(r);
    }
    return std::const_pointer_cast<RigidMotion>(makePlacementMotion(times, g));
  }, py::arg("times"), py::arg("placements"));

  py::class_<DeformingSurface, std::shared_ptr<DeformingSurface>>(m, "DeformingSurface")
      .def(py::init([](const Surface& base, std::shared_ptr<OffsetField> field, std::shared_ptr<RigidMotion> motion,
                       bool requireTransversal) {
        return std::make_shared<DeformingSurface>(base, field, motion, requireTransversal);
      }), py::arg("base"), py::arg("field"), py::arg("motion") = nullptr, py::arg("require_transversal") = true)
      .def("point", [](const DeformingSurface& d, double u, double v, double t) {
        return toTuple(d.point({u, v}, t));
      }, py::arg("u"), py::arg("v"), py::arg("t"))
      .def_property_readonly("base", &DeformingSurface::base);

  py::class_<TrackOptions>(m, "TrackOptions")
      .def(py::init<>())
      .def_readwrite("tolerance", &TrackOptions::tolerance)
      .def_property("evolution", [](const TrackOptions& o) { return fieldName(o.field); },
                    [](TrackOptions& o, const std::string& n) { o.field = parseField(n); })
      .def_property("max_spacing", [](const TrackOptions& o) { return o.spacing.maxSpacing; },
                    [](TrackOptions& o, double v) { o.spacing.maxSpacing = v; })
      .def_property("min_spacing", [](const TrackOptions& o) { return o.spacing.minSpacing; },
                    [](TrackOptions& o, double v) { o.spacing.minSpacing = v; })
      .def_property("max_turning", [](const TrackOptions& o) { return o.spacing.maxTurning; },
                    [](TrackOptions& o, double v) { o.spacing.maxTurning = v; })
      .def_readwrite("max_step", &TrackOptions::maxStep)
      .def_readwrite("min_step", &TrackOptions::minStep)
      .def_readwrite("max_refine_iterations", &TrackOptions::maxRefineIterations)
      .def_readwrite("parallel_threshold", &TrackOptions::parallelThreshold)
      .def_readwrite("events", &TrackOptions::events)
      .def_readwrite("boundaries", &TrackOptions::boundaries)
      .def_readwrite("fallback", &TrackOptions::fallback)
      .def_readwrite("event_radius", &TrackOptions::eventRadius);

  py::class_<Loop>(m, "Loop")
      .def_property_readonly("points", [](const Loop& l) {
        std::vector<Tuple3> r;
        for (const Sample& q : l.samples) r.push_back(toTuple(q.p));
        return r;
      })
      .def_property_readonly("uv_a", [](const Loop& l) {
        std::vector<Tuple2> r;
        for (const Sample& q : l.samples) r.push_back(toTuple(q.s));
        return r;
      })
      .def_property_readonly("uv_b", [](const Loop& l) {
        std::vector<Tuple2> r;
        for (const Sample& q : l.samples) r.push_back(toTuple(q.sh));
        return r;
      })
      .def_property_readonly("tangents", [](const Loop& l) {
        std::vector<Tuple3> r;
        for (const Sample& q : l.samples) r.push_back(toTuple(q.tangent));
        return r;
      })
      .def_readonly("closed", &Loop::closed)
      .def_property_readonly("ends", [](const Loop& l) {
        // An open segment's two ends (at its first and last sample): the face whose boundary
        // each lies on ('A' or 'B') and the boundary curve's index (boundary.h; names come
        // from TrackResult.loop_ends); a closed loop has none.
        std::vector<std::pair<std::string, int>> r;
        if (!l.closed)
          for (const CurveEnd& e : l.ends) r.emplace_back(e.side == 0 ? "A" : e.side == 1 ? "B" : "", e.curve);
        return r;
      })
      .def("__len__", [](const Loop& l) { return l.samples.size(); });

  py::class_<Frame>(m, "Frame")
      .def_readonly("time", &Frame::time)
      .def_readonly("sample_time", &Frame::sampleTime)
      .def_readonly("verified", &Frame::verified)
      .def_readonly("loops", &Frame::loops);

  py::class_<TransitionPoint>(m, "TransitionPoint")
      .def_readonly("time", &TransitionPoint::t)
      .def_property_readonly("type", [](const TransitionPoint& p) { return toString(p.type); })
      .def_property_readonly("point", [](const TransitionPoint& p) { return toTuple(p.point); })
      .def_property_readonly("uv_a", [](const TransitionPoint& p) { return toTuple(p.s); })
      .def_property_readonly("uv_b", [](const TransitionPoint& p) { return toTuple(p.sh); })
      .def_readonly("certified", &TransitionPoint::certified);

  py::class_<Event>(m, "Event")
      .def_readonly("kind", &Event::kind)
      .def_readonly("time", &Event::time)
      .def_property_readonly("point", [](const Event& e) { return toTuple(e.point); })
      .def_property_readonly("uv_a", [](const Event& e) { return toTuple(e.uvA); })
      .def_property_readonly("uv_b", [](const Event& e) { return toTuple(e.uvB); })
      .def_readonly("offset", &Event::offset)
      .def_property_readonly("surface",
                             [](const Event& e) {
                               return e.side == 0 ? "A" : e.side == 1 ? "B" : e.side == 2 ? "AB" : "";
                             })
      .def_readonly("boundary", &Event::boundary)
      .def_readonly("detail", &Event::detail)
      .def_readonly("branches", &Event::branches)
      .def_readonly("dimension", &Event::dimension)
      .def_property_readonly("extent", [](const Event& e) { return std::make_pair(toTuple(e.extentLo), toTuple(e.extentHi)); })
      .def_readonly("curves_before", &Event::curvesBefore)
      .def_readonly("curves_after", &Event::curvesAfter)
      .def_readonly("reseeded", &Event::reseeded);

  py::class_<PyTrackResult>(m, "TrackResult")
      .def_property_readonly("frames", [](const PyTrackResult& r) { return r.result.frames; })
      .def_property_readonly("events", [](const PyTrackResult& r) { return r.result.events; })
      .def_property_readonly("transitions", [](const PyTrackResult& r) { return r.result.transitions; })
      .def_property_readonly("boundary_points", [](const PyTrackResult& r) {
        // Boundary tangency, corner, crossing and apex points found in [t0, t1] (dicts).
        py::list out;
        for (const BoundaryPoint& p : r.result.boundaryPoints) {
          py::dict d;
          d["kind"] = p.kind == BoundaryPointKind::Corner     ? "corner"
                      : p.kind == BoundaryPointKind::Crossing ? "crossing"
                      : p.kind == BoundaryPointKind::Apex     ? "apex"
                                                              : "tangency";
          d["surface"] = p.kind == BoundaryPointKind::Crossing ? "AB" : p.side == 0 ? "A" : "B";
          d["boundary"] = p.name;
          d["time"] = p.t;
          d["point"] = toTuple(p.point);
          out.append(d);
        }
        return out;
      })
      .def_property_readonly("stats", [](const PyTrackResult& r) { return trackStatsDict(r.result.stats); })
      .def_readonly("core_seconds", &PyTrackResult::coreSeconds, "Wall time of the C++ run, seconds.")
      .def_readonly("core_cpu_seconds", &PyTrackResult::coreCpuSeconds,
                    "Process CPU time of the C++ run (every thread), seconds.")
      .def("__len__", [](const PyTrackResult& r) { return r.result.frames.size(); })
      .def("frame_fields", [](const PyTrackResult& r) { return toLists(r.result.frames, kFrameFields); }, "Per-frame scalars (time, sample_time, loop_count, ...): name -> list over the frames.")
      .def("frame_points", [](const PyTrackResult& r, size_t i) {
        // The isolated points of frame i (a creation or annihilation at its very time).
        py::list out;
        for (const Vec3& p : r.frame(i).points) out.append(py::make_tuple(p.x(), p.y(), p.z()));
        return out;
      }, py::arg("index"))
      .def("frame_loops", [](const PyTrackResult& r, size_t i) {
        // Per loop: (points, closed, ends): points an n x 3 read-only float64 array.
        py::list out;
        for (const Loop& l : r.frame(i).loops) {
          py::array_t<double> points = rowArray<3>(l.samples.size(), [&](size_t k, double* row) {
            const Vec3& p = l.samples[k].p;
            row[0] = p.x(), row[1] = p.y(), row[2] = p.z();
          });
          out.append(py::make_tuple(points, l.closed, endNames(r, l)));
        }
        return out;
      }, py::arg("index"), "Per loop of frame `index`: (points n x 3 array, closed, ends as (face, boundary)).")
      .def("loop_face_parameters", [](const PyTrackResult& r, size_t i, size_t j, int side) {
        if (side != 0 && side != 1) throw py::value_error("side must be 0 (face A) or 1 (face B)");
        const Loop& l = r.loop(i, j);
        const Surface& s = (side == 0 ? r.pair->a() : r.pair->b()).base();
        return rowArray<2>(l.samples.size(), [&](size_t k, double* row) {
          const Vec2 uv = s.faceParameters(side == 0 ? l.samples[k].s : l.samples[k].sh);
          row[0] = uv.x(), row[1] = uv.y();
        });
      }, py::arg("frame"), py::arg("loop"), py::arg("side"),
         "The samples' (u, v) on face A's (side 0) or face B's (side 1) own surface: an n x 2 read-only array.")
      .def("face_parameters", [](const PyTrackResult& r, size_t i) {
        if (i >= r.result.frames.size()) throw py::index_error("frame index out of range");
        // Per loop: the samples' (u, v) on face A's and face B's own surfaces.
        std::vector<std::pair<std::vector<Tuple2>, std::vector<Tuple2>>> out;
        for (const Loop& l : r.result.frames[i].loops) {
          out.emplace_back();
          for (const Sample& q : l.samples) {
            out.back().first.push_back(toTuple(r.pair->a().base().faceParameters(q.s)));
            out.back().second.push_back(toTuple(r.pair->b().base().faceParameters(q.sh)));
          }
        }
        return out;
      }, py::arg("index"), "Per loop, the samples' (u, v) on each face's own (FreeCAD) surface.")
      .def("loop_ends", [](const PyTrackResult& r, size_t i) {
        std::vector<std::vector<std::pair<std::string, std::string>>> out;
        for (const Loop& l : r.frame(i).loops) out.push_back(endNames(r, l));
        return out;
      }, py::arg("index"), "Per loop, its ends as (face, boundary name); [] for a closed loop.")
      .def("event_face_parameters", [](const PyTrackResult& r) {
        std::vector<std::pair<Tuple2, Tuple2>> out;
        for (const Event& e : r.result.events)
          out.emplace_back(toTuple(r.pair->a().base().faceParameters(e.uvA)),
                           toTuple(r.pair->b().base().faceParameters(e.uvB)));
        return out;
      }, "Per event, its (u, v) on each face's own surface.")
      .def("frame_brep", [](const PyTrackResult& r, size_t i, double tolerance) {
        if (i >= r.result.frames.size()) throw py::index_error("frame index out of range");
        const Frame& f = r.result.frames[i];
        std::string brep;
        {
          py::gil_scoped_release release;
          brep = toBrepString(loopsToCompound(*r.pair, f.sampleTime, f.loops, tolerance));
        }
        return brep;
      }, py::arg("index"), py::arg("tolerance"),
         "BREP string of a compound with one B-spline edge per loop of frame `index`, within tolerance.");

  py::class_<Tracker>(m, "Tracker")
      .def(py::init([](std::shared_ptr<DeformingSurface> a, std::shared_ptr<DeformingSurface> b,
                       double t0, double t1, const TrackOptions& o) {
        return std::make_unique<Tracker>(a, b, t0, t1, o);
      }), py::arg("a"), py::arg("b"), py::arg("t0"), py::arg("t1"), py::arg("options"))
      .def("even_times", &Tracker::evenTimes, py::arg("frames"))
      .def_property_readonly("t0", &Tracker::t0)
      .def_property_readonly("t1", &Tracker::t1)
      .def("run", [](const Tracker& t, const std::vector<double>& times, py::object progress) {
        const ProgressCallback cb = progressCallback(progress);
        PyTrackResult out;
        out.pair = t.pairPtr();
        out.tolerance = t.options().tolerance;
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

  bindTrace(m);
  bindTriple(m);
  bindShape(m);
  bindClash(m);
}
