// Binding of the trace module (curves on surfaces by ODEs): conversions only. Vectors arrive
// as 3-tuples and parameters as 2-tuples; curves leave as TracedCurve with lists of tuples.
// Every trace function returns a list of TracedCurve, one per component. The GIL is released
// around the C++ work and taken back for each call of a Python callable (implicit_function,
// TraceOptions.stop).
#include <pybind11/functional.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <optional>

#include "conversions.h"
#include "tracer/core/error.h"
#include "tracer/trace/contact_points.h"
#include "tracer/trace/gradient.h"
#include "tracer/trace/helix.h"
#include "tracer/trace/intersection.h"
#include "tracer/trace/parallel.h"
#include "tracer/trace/section.h"
#include "tracer/trace/silhouette.h"

namespace py = pybind11;
using namespace tracer;

namespace {

using namespace tracer::python;

using ImplicitHandle = std::shared_ptr<ImplicitSurface>;

ImplicitHandle handle(ImplicitPtr p) { return std::const_pointer_cast<ImplicitSurface>(p); }

// A Python object kept alive by C++ (a callable), released under the GIL whenever the last C++
// copy goes, which may happen with the GIL released.
std::shared_ptr<py::object> keep(py::object o) {
  return std::shared_ptr<py::object>(new py::object(std::move(o)), [](py::object* p) {
    py::gil_scoped_acquire gil;
    delete p;
  });
}

// A parametric face or an implicit surface: which one a Python argument is.
struct SurfaceArg {
  const Surface* parametric = nullptr;
  ImplicitPtr implicit;
};

SurfaceArg surfaceArg(const py::object& o, const char* what) {
  SurfaceArg a;
  if (py::isinstance<Surface>(o)) {
    a.parametric = &o.cast<const Surface&>();
  } else if (py::isinstance<ImplicitSurface>(o)) {
    a.implicit = o.cast<ImplicitHandle>();
  } else {
    throw InvalidInput(std::string(what) + ": expected a Surface or an ImplicitSurface");
  }
  return a;
}

std::vector<double> floats(const py::object& o, const char* what) {
  try {
    return o.cast<std::vector<double>>();
  } catch (const py::cast_error&) {
    throw InvalidInput(std::string(what) + ": expected a tuple of numbers");
  }
}

TraceOptions optionsOr(const std::optional<TraceOptions>& o) { return o ? *o : TraceOptions{}; }

DistanceMethod distanceMethod(const std::string& method, const char* what) {
  if (method == "geodesic") return DistanceMethod::Geodesic;
  if (method == "normal_section") return DistanceMethod::NormalSection;
  throw InvalidInput(std::string(what) + ": method must be 'geodesic' or 'normal_section', not '" +
                     method + "'");
}

}  // namespace

void bindTrace(py::module_& m) {
  py::class_<ImplicitSurface, ImplicitHandle>(
      m, "ImplicitSurface",
      "An implicit surface f(x, y, z) = 0 with exact gradient (and Hessian for the primitives).")
      .def("value",
           [](const ImplicitSurface& s, double x, double y, double z) {
             return s.value({x, y, z});
           })
      .def("gradient",
           [](const ImplicitSurface& s, double x, double y, double z) {
             Vec3 g;
             s.evaluate({x, y, z}, g);
             return toTuple(g);
           })
      .def("__repr__",
           [](const ImplicitSurface& s) { return "<ImplicitSurface " + s.describe() + ">"; });

  m.def(
      "implicit_plane",
      [](const Tuple3& o, const Tuple3& n) { return handle(makeImplicitPlane(toVec3(o), toVec3(n))); },
      py::arg("origin"), py::arg("normal"),
      "The plane (x - origin) . n / |n| = 0 (unbounded: curves need a box).");
  m.def(
      "implicit_sphere",
      [](const Tuple3& c, double r) { return handle(makeImplicitSphere(toVec3(c), r)); },
      py::arg("center"), py::arg("radius"), "The sphere (|x - c|^2 - r^2) / (2 r) = 0.");
  m.def(
      "implicit_cylinder",
      [](const Tuple3& o, const Tuple3& a, double r) {
        return handle(makeImplicitCylinder(toVec3(o), toVec3(a), r));
      },
      py::arg("origin"), py::arg("axis"), py::arg("radius"),
      "The infinite cylinder of `radius` about the line through `origin` along `axis` (curves need "
      "a box).");
  m.def(
      "implicit_cone",
      [](const Tuple3& p, const Tuple3& a, double h) {
        return handle(makeImplicitCone(toVec3(p), toVec3(a), h));
      },
      py::arg("apex"), py::arg("axis"), py::arg("half_angle"),
      "The double cone with `apex`, `axis` and `half_angle` in (0, pi/2), both nappes (curves need "
      "a box).");
  m.def(
      "implicit_torus",
      [](const Tuple3& c, const Tuple3& a, double R, double r) {
        return handle(makeImplicitTorus(toVec3(c), toVec3(a), R, r));
      },
      py::arg("center"), py::arg("axis"), py::arg("major"), py::arg("minor"),
      "The ring torus (quartic) with `center`, `axis`, major > minor > 0 radii.");
  m.def(
      "implicit_function",
      [](py::function fn, double scale, std::optional<std::pair<Tuple3, Tuple3>> box) {
        auto f = keep(fn);
        ImplicitFunction cxx = [f](const Vec3& x, Vec3& grad) {
          py::gil_scoped_acquire gil;
          const auto r = (*f)(x.x(), x.y(), x.z()).cast<std::tuple<double, Tuple3>>();
          grad = toVec3(std::get<1>(r));
          return std::get<0>(r);
        };
        Vec3 lo = Vec3::Constant(1), hi = Vec3::Constant(-1);
        if (box) {
          lo = toVec3(box->first);
          hi = toVec3(box->second);
        }
        return handle(makeImplicitFunction(cxx, scale, lo, hi));
      },
      py::arg("fn"), py::arg("scale") = 1.0, py::arg("box") = py::none(),
      "A user surface: fn(x, y, z) -> (value, (gx, gy, gz)). `scale` is a length scale for\n"
      "tolerances, `box` an optional ((xmin, ymin, zmin), (xmax, ymax, zmax)) holding it.\n"
      "Its Hessian (for silhouettes) is taken by differences of the gradient.");

  py::class_<TraceOptions>(m, "TraceOptions", "Integration options shared by every trace function.")
      .def(py::init<>())
      .def_readwrite("abs_tol", &TraceOptions::absTol, "Dormand-Prince absolute tolerance (1e-10)")
      .def_readwrite("rel_tol", &TraceOptions::relTol, "Dormand-Prince relative tolerance (1e-10)")
      .def_readwrite("max_step", &TraceOptions::maxStep, "largest step (arc length); 0: size / 32")
      .def_readwrite("max_length", &TraceOptions::maxLength, "stop after this arc length (inf)")
      .def_readwrite("max_steps", &TraceOptions::maxSteps, "step-count guard per direction (20000)")
      .def_readwrite("close_tol", &TraceOptions::closeTol,
                     "closing distance relative to the size (1e-7)")
      .def_readwrite("both_directions", &TraceOptions::bothDirections,
                     "trace an open curve backward from its start too (True)")
      .def_readwrite("grid", &TraceOptions::grid, "seed grid per direction for components (32)")
      .def_property(
          "box_min", [](const TraceOptions& o) { return toTuple(o.boxMin); },
          [](TraceOptions& o, const Tuple3& v) { o.boxMin = toVec3(v); },
          "box for unbounded implicit surfaces (unset while box_min > box_max)")
      .def_property(
          "box_max", [](const TraceOptions& o) { return toTuple(o.boxMax); },
          [](TraceOptions& o, const Tuple3& v) { o.boxMax = toVec3(v); })
      .def_property(
          "stop", [](const TraceOptions&) { return py::none(); },
          [](TraceOptions& o, py::object fn) {
            if (fn.is_none()) {
              o.stop = nullptr;
              return;
            }
            auto f = keep(fn);
            o.stop = [f](const Vec3& p) {
              py::gil_scoped_acquire gil;
              return (*f)(p.x(), p.y(), p.z()).cast<double>();
            };
          },
          "user stopping function fn(x, y, z) -> float: the curve stops where it changes sign "
          "(write-only; reads None)");

  py::class_<TracedCurve>(m, "TracedCurve", "One traced component.")
      .def_property_readonly(
          "points",
          [](const TracedCurve& c) {
            std::vector<Tuple3> r;
            for (const Vec3& p : c.points) r.push_back(toTuple(p));
            return r;
          },
          "3D points in tracing order")
      .def_property_readonly(
          "uv",
          [](const TracedCurve& c) {
            std::vector<Tuple2> r;
            for (const Vec2& p : c.uv) r.push_back(toTuple(p));
            return r;
          },
          "parameters on the (first) parametric surface, as Surface.point takes them; [] if none")
      .def_property_readonly(
          "uv_b",
          [](const TracedCurve& c) {
            std::vector<Tuple2> r;
            for (const Vec2& p : c.uvB) r.push_back(toTuple(p));
            return r;
          },
          "parameters on the second surface of a parametric/parametric intersection; [] otherwise")
      .def_readonly("length", &TracedCurve::length, "arc length on the surface")
      .def_property_readonly(
          "stop", [](const TracedCurve& c) { return std::string(stopName(c.stop)); },
          "why the end stopped: 'boundary', 'closed', 'length', 'event', "
          "'max_steps', 'singular', 'stationary', 'no_helix', 'converged'")
      .def_property_readonly(
          "start_stop", [](const TracedCurve& c) { return std::string(stopName(c.startStop)); },
          "why the beginning stopped (two-sided traces)")
      .def_readonly("closed", &TracedCurve::closed, "the last point is the first")
      .def("__len__", [](const TracedCurve& c) { return c.points.size(); })
      .def("__repr__", [](const TracedCurve& c) {
        return "<TracedCurve " + std::string(c.closed ? "closed" : "open") + ", " +
               std::to_string(c.points.size()) + " points, length " + std::to_string(c.length) +
               ", stop '" + stopName(c.stop) + "'>";
      });

  m.def(
      "trace_section",
      [](py::object surface, const Tuple3& point, const Tuple3& normal,
         std::optional<TraceOptions> options, const std::string& arc, py::object start) {
        if (arc != "surface" && arc != "uv")
          throw InvalidInput("trace_section: arc must be 'surface' or 'uv', not '" + arc + "'");
        const SurfaceArg s = surfaceArg(surface, "trace_section");
        SectionOptions o;
        o.trace = optionsOr(options);
        o.uvArcLength = arc == "uv";
        if (s.parametric) {
          std::optional<Vec2> st;
          if (!start.is_none()) st = toVec2(start.cast<Tuple2>());
          py::gil_scoped_release nogil;
          return planeSection(*s.parametric, toVec3(point), toVec3(normal), o, st);
        }
        if (o.uvArcLength) throw InvalidInput("trace_section: arc='uv' needs a parametric surface");
        std::optional<Vec3> st;
        if (!start.is_none()) st = toVec3(start.cast<Tuple3>());
        py::gil_scoped_release nogil;
        return planeSection(s.implicit, toVec3(point), toVec3(normal), o, st);
      },
      py::arg("surface"), py::arg("point"), py::arg("normal"), py::arg("options") = py::none(),
      py::arg("arc") = "surface", py::arg("start") = py::none(),
      "Plane section through `point` with `normal` of a Surface or ImplicitSurface: every\n"
      "component, or the one through `start` ((u, v) for a Surface, (x, y, z) for an implicit\n"
      "surface). `arc`: the ODE's arc length, 'surface' (3D) or 'uv' (parameter plane).");

  m.def(
      "trace_gradient",
      [](const Surface& surface, const Tuple3& direction, const Tuple2& startUv,
         std::optional<TraceOptions> options) {
        py::gil_scoped_release nogil;
        return std::vector<TracedCurve>{
            gradientCurve(surface, toVec3(direction), toVec2(startUv), optionsOr(options))};
      },
      py::arg("surface"), py::arg("direction"), py::arg("start_uv"),
      py::arg("options") = py::none(),
      "The gradient curve of the constant field `direction` projected on the tangent plane\n"
      "(steepest descent of the height -direction . x) from `start_uv`: a one-curve list. It\n"
      "stops at a stationary point ('stationary') or the boundary.");

  m.def(
      "closest_point",
      [](const Surface& surface, const Tuple3& point, std::optional<Tuple2> startUv) {
        std::optional<Vec2> st;
        if (startUv) st = toVec2(*startUv);
        ClosestPoint r;
        {
          py::gil_scoped_release nogil;
          r = closestPoint(surface, toVec3(point), st);
        }
        return std::make_tuple(toTuple(r.point), toTuple(r.uv), r.distance);
      },
      py::arg("surface"), py::arg("point"), py::arg("start_uv") = py::none(),
      "The foot of `point` on the face by the gradient flow of |S - Q|^2 (from `start_uv` or\n"
      "the nearest of a grid of samples), finished by Newton: (point, uv, distance).");

  m.def(
      "trace_intersection",
      [](py::object a, py::object b, py::object start, std::optional<TraceOptions> options) {
        SurfaceArg sa = surfaceArg(a, "trace_intersection"),
                   sb = surfaceArg(b, "trace_intersection");
        if (!sa.parametric && sb.parametric) std::swap(sa, sb);  // the parametric one first
        std::optional<IntersectionStart> st;
        if (!start.is_none()) {
          const std::vector<double> v = floats(start, "trace_intersection start");
          IntersectionStart s;
          if (v.size() == 3) {
            s.point = Vec3(v[0], v[1], v[2]);
          } else if (v.size() == 2 && sa.parametric) {
            s.uv = Vec2(v[0], v[1]);
          } else if (v.size() == 4 && sa.parametric && sb.parametric) {
            s.uv = Vec2(v[0], v[1]);
            s.uvB = Vec2(v[2], v[3]);
          } else {
            throw InvalidInput(
                "trace_intersection: start must be (x, y, z), (u, v) or (u1, v1, u2, v2)");
          }
          st = s;
        }
        const TraceOptions o = optionsOr(options);
        py::gil_scoped_release nogil;
        if (sa.parametric && sb.parametric) return intersect(*sa.parametric, *sb.parametric, o, st);
        if (sa.parametric) return intersect(*sa.parametric, sb.implicit, o, st);
        return intersect(sa.implicit, sb.implicit, o, st);
      },
      py::arg("a"), py::arg("b"), py::arg("start") = py::none(), py::arg("options") = py::none(),
      "The intersection curves of `a` and `b` (each a Surface or an ImplicitSurface) traced by\n"
      "ODE: every component, or the one found by gradient flow from `start` ((x, y, z) near\n"
      "the curve, (u, v) on the parametric one, or (u1, v1, u2, v2)). `.uv` is on the first\n"
      "parametric surface (an implicit `a` with a parametric `b`: on `b`), `.uv_b` on `b`.");

  py::class_<ContactPoint>(m, "ContactPoint",
                           "A point where two faces touch (contact_points.h): isolated, or where they are\n"
                           "tangent on an intersection curve.")
      .def_property_readonly("point", [](const ContactPoint& c) { return toTuple(c.point); })
      .def_property_readonly("uv_a", [](const ContactPoint& c) { return toTuple(c.uvA); },
                             "parameters on A, as Surface.point takes them")
      .def_property_readonly("uv_b", [](const ContactPoint& c) { return toTuple(c.uvB); })
      .def_property_readonly(
          "place", [](const ContactPoint& c) { return std::string(contactPlaceName(c.place)); },
          "'interior', 'edge_a', 'edge_b', 'corner_a', 'corner_b' or 'edges'")
      .def_readonly("boundary_a", &ContactPoint::boundaryA, "A's edge or corner ('u0', 'u1v0'), or ''")
      .def_readonly("boundary_b", &ContactPoint::boundaryB)
      .def_readonly("gap", &ContactPoint::gap, "distance between the two faces' points")
      .def_readonly("tangent", &ContactPoint::tangent, "the faces' normals are parallel there")
      .def_readonly("isolated", &ContactPoint::isolated, "no intersection curve leaves it")
      .def_readonly("degenerate", &ContactPoint::degenerate, "classified by the ring probe")
      .def_readonly("unresolved", &ContactPoint::unresolved, "on a contact curve or area (not classified)")
      .def("__repr__", [](const ContactPoint& c) {
        return "<ContactPoint " + std::string(contactPlaceName(c.place)) + (c.isolated ? " isolated" : "") +
               " at (" + std::to_string(c.point.x()) + ", " + std::to_string(c.point.y()) + ", " +
               std::to_string(c.point.z()) + ")>";
      });

  m.def(
      "contact_points",
      [](const Surface& a, const Surface& b, double tolerance) {
        ContactOptions o;
        o.tolerance = tolerance;
        py::gil_scoped_release nogil;
        return findContactPoints(a, b, o);
      },
      py::arg("a"), py::arg("b"), py::arg("tolerance") = ContactOptions{}.tolerance,
      "Every contact point of two Surfaces (the subdivision solver on the tangency systems and the\n"
      "boundaries' contacts), classified: a list of ContactPoint.");

  m.def(
      "intersect_faces",
      [](const Surface& a, const Surface& b, std::optional<TraceOptions> options) {
        const TraceOptions o = optionsOr(options);
        StaticIntersection r;
        {
          py::gil_scoped_release nogil;
          r = intersectFaces(a, b, o);
        }
        return std::make_tuple(r.curves, r.points, r.contacts.overBudget);
      },
      py::arg("a"), py::arg("b"), py::arg("options") = py::none(),
      "The whole intersection of two Surfaces: (curves, isolated contact points, unresolved), where\n"
      "unresolved > 0 counts the places the faces touch along a curve or over an area (not reported).");

  m.def(
      "trace_parallel",
      [](const Surface& surface, const std::vector<Tuple2>& curveUv, double distance,
         const std::string& method, std::optional<TraceOptions> options) {
        DistanceOptions o;
        o.trace = optionsOr(options);
        o.method = distanceMethod(method, "trace_parallel");
        std::vector<Vec2> base;
        for (const Tuple2& t : curveUv) base.push_back(toVec2(t));
        py::gil_scoped_release nogil;
        return std::vector<TracedCurve>{parallelCurve(surface, base, distance, o)};
      },
      py::arg("surface"), py::arg("curve_uv"), py::arg("distance"), py::arg("method") = "geodesic",
      py::arg("options") = py::none(),
      "The parallel curve at `distance` of the curve given by its (u, v) points: a point per base\n"
      "point, the end of a geodesic orthogonal to the curve (or of the normal section whose plane\n"
      "is normal to it). distance > 0 goes to N x T. A one-curve list; stop 'boundary' if arcs\n"
      "left the face.");

  m.def(
      "trace_isodistance",
      [](const Surface& surface, const Tuple2& poleUv, double distance,
         std::optional<TraceOptions> options, const std::string& method, int samples) {
        DistanceOptions o;
        o.trace = optionsOr(options);
        o.samples = samples;
        o.method = distanceMethod(method, "trace_isodistance");
        py::gil_scoped_release nogil;
        return std::vector<TracedCurve>{isoDistanceCurve(surface, toVec2(poleUv), distance, o)};
      },
      py::arg("surface"), py::arg("pole_uv"), py::arg("distance"), py::arg("options") = py::none(),
      py::arg("method") = "normal_section", py::arg("samples") = 64,
      "The polar iso-distance curve: ends of arcs of length `distance` from the pole in\n"
      "`samples` directions, along normal sections through the pole (the paper's rotating\n"
      "planes) or geodesics (geodesic circles). A one-curve list.");

  m.def(
      "trace_helix",
      [](py::object surface, py::object start, const Tuple3& direction, double angle,
         std::optional<TraceOptions> options, int sign) {
        const SurfaceArg s = surfaceArg(surface, "trace_helix");
        HelixOptions o;
        o.trace = optionsOr(options);
        o.sign = sign;
        const std::vector<double> v = floats(start, "trace_helix start");
        if (s.parametric) {
          if (v.size() != 2) throw InvalidInput("trace_helix: the start on a Surface is (u, v)");
          py::gil_scoped_release nogil;
          return std::vector<TracedCurve>{
              helix(*s.parametric, Vec2(v[0], v[1]), toVec3(direction), angle, o)};
        }
        if (v.size() != 3)
          throw InvalidInput("trace_helix: the start on an implicit surface is (x, y, z)");
        py::gil_scoped_release nogil;
        return std::vector<TracedCurve>{
            helix(s.implicit, Vec3(v[0], v[1], v[2]), toVec3(direction), angle, o)};
      },
      py::arg("surface"), py::arg("start"), py::arg("direction"), py::arg("angle"),
      py::arg("options") = py::none(), py::arg("sign") = 1,
      "The helix at the constant `angle` (radians) to `direction` from `start` ((u, v) on a\n"
      "Surface, (x, y, z) on an implicit surface); `sign` picks one of the two helices. It\n"
      "stops with 'no_helix' where the discriminant vanishes; a start where it is negative\n"
      "raises DegenerateGeometryError. A one-curve list.");

  m.def(
      "trace_silhouette",
      [](py::object surface, std::optional<Tuple3> eye, std::optional<Tuple3> direction,
         std::optional<TraceOptions> options) {
        const SurfaceArg s = surfaceArg(surface, "trace_silhouette");
        View view;
        if (eye) view.eye = toVec3(*eye);
        if (direction) view.direction = toVec3(*direction);
        const TraceOptions o = optionsOr(options);
        py::gil_scoped_release nogil;
        return s.parametric ? silhouette(*s.parametric, view, o) : silhouette(s.implicit, view, o);
      },
      py::arg("surface"), py::arg("eye") = py::none(), py::arg("direction") = py::none(),
      py::arg("options") = py::none(),
      "The silhouette seen from `eye` (central view) or along `direction` (parallel view):\n"
      "every component.");
}
