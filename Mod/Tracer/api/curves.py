"""Curves on surfaces traced by ODEs (Dormand-Prince 4(5) with event location): the macro API.

    from Tracer import curves
    for c in curves.section(face, FreeCAD.Vector(0, 0, 1), FreeCAD.Vector(0, 0, 1)):
        print(c.closed, c.length, c.stop, len(c.points))
        Part.show(c.edge())

Every function returns a list of `Curve`, one per component, with `.points` (FreeCAD.Vector),
`.uv` (the face's own parameters, as Part.Face.valueAt takes them), `.length` (3D arc length),
`.stop` (why the curve ended: 'boundary', 'closed', 'length', 'event', 'max_steps',
'singular', 'stationary', 'no_helix', 'converged') and `.closed`.

A surface argument is a face (a Part.Face, a shape with one face, a document object with one
face, or `(obj, 'FaceN')`) or an `Implicit` surface: `Implicit.of_face(face)` for FreeCAD's
analytic faces (plane, sphere, cylinder, cone, torus), `Implicit.sphere(...)` and the like,
or `Implicit.function(fn)` for any callable `fn(x, y, z) -> (value, (gx, gy, gz))`.
"""

import math

from .. import _core
from .errors import InvalidInputError
from .shapes import face_of, vector3

ARC_CHOICES = ("surface", "uv")
PARALLEL_METHODS = ("geodesic", "normal_section")


# --- surfaces -----------------------------------------------------------------------------


class Implicit:
    """An implicit surface f(x) = 0 with an exact gradient, for the curve functions."""

    def __init__(self, core, description):
        self._core = core
        self.description = description

    def __repr__(self):
        return f"<Tracer.curves.Implicit {self.description}>"

    @staticmethod
    def plane(origin, normal):
        return Implicit(_core.implicit_plane(vector3(origin, "origin"), vector3(normal, "normal")),
                        f"plane through {tuple(origin)}")

    @staticmethod
    def sphere(center, radius):
        return Implicit(_core.implicit_sphere(vector3(center, "center"), _positive(radius, "radius")),
                        f"sphere of radius {radius}")

    @staticmethod
    def cylinder(origin, axis, radius):
        return Implicit(_core.implicit_cylinder(vector3(origin, "origin"), vector3(axis, "axis"),
                                                _positive(radius, "radius")), f"cylinder of radius {radius}")

    @staticmethod
    def cone(apex, axis, half_angle):
        """`half_angle` in radians, between the axis and the cone's lines."""
        return Implicit(_core.implicit_cone(vector3(apex, "apex"), vector3(axis, "axis"), float(half_angle)),
                        f"cone of half angle {half_angle}")

    @staticmethod
    def torus(center, axis, major, minor):
        return Implicit(_core.implicit_torus(vector3(center, "center"), vector3(axis, "axis"),
                                             _positive(major, "major radius"), _positive(minor, "minor radius")),
                        f"torus {major} x {minor}")

    @staticmethod
    def function(fn, box=None, scale=1.0):
        """`fn(x, y, z) -> (value, (gx, gy, gz))`, the gradient exact (it drives the ODEs).
        `box` = (min corner, max corner) bounds the surface for curves that need every
        component (sections, silhouettes, intersections without a start); `scale` is its
        length scale for the tolerances."""
        if not callable(fn):
            raise InvalidInputError(f"Implicit.function: expected a callable f(x, y, z), got {type(fn).__name__}")
        if box is not None:
            box = (vector3(box[0], "box min"), vector3(box[1], "box max"))
        return Implicit(_core.implicit_function(fn, _positive(scale, "scale"), box),
                        getattr(fn, "__name__", "function"))

    @staticmethod
    def of_face(face):
        """The exact implicit form of an analytic face's whole surface (its trimming is not
        kept): Part.Plane, Sphere, Cylinder, Cone and Toroid."""
        import Part

        s = face_of(_shape(face), "Implicit.of_face").Surface
        if isinstance(s, Part.Plane):
            return Implicit.plane(s.Position, s.Axis)
        if isinstance(s, Part.Sphere):
            return Implicit.sphere(s.Center, s.Radius)
        if isinstance(s, Part.Cylinder):
            return Implicit.cylinder(s.Center, s.Axis, s.Radius)
        if isinstance(s, Part.Cone):
            return Implicit.cone(s.Apex, s.Axis, s.SemiAngle)
        if isinstance(s, Part.Toroid):
            return Implicit.torus(s.Center, s.Axis, s.MajorRadius, s.MinorRadius)
        raise InvalidInputError(
            f"Implicit.of_face: a {type(s).__name__} face has no exact implicit form here; "
            "use the face itself (parametric) or Implicit.function")


def _positive(x, what):
    x = float(x)
    if not (x > 0 and math.isfinite(x)):
        raise InvalidInputError(f"{what} must be a positive number, got {x}")
    return x


def _shape(face):
    """A Part shape from a face, a shape, a document object or (obj, 'FaceN')."""
    if isinstance(face, tuple) and len(face) == 2 and isinstance(face[1], str):
        obj, sub = face
        try:
            return obj.Shape.getElement(sub) if sub else obj.Shape
        except Exception as e:
            raise InvalidInputError(f"{getattr(obj, 'Label', obj)}: no element {sub!r} ({e})") from None
    if hasattr(face, "Shape") and not hasattr(face, "ShapeType"):
        return face.Shape
    return face


class _Parametric:
    """A face and its core surface, with the map between the face's own parameters and the
    core's (the same for B-spline faces; analytic faces are converted, so they differ)."""

    def __init__(self, face, what):
        self.face = face_of(_shape(face), what)
        self.core = _core.Surface.from_brep(self.face.exportBrepToString())
        self.same_parameters = self._check_same_parameters()

    def _check_same_parameters(self):
        u0, u1, v0, v1 = self.core.box
        size = max(self.face.BoundBox.DiagonalLength, 1e-300)
        for a, b in ((0.3, 0.6), (0.7, 0.2), (0.5, 0.9)):
            u, v = u0 + a * (u1 - u0), v0 + b * (v1 - v0)
            p = self.core.point(u, v)
            q = self.face.valueAt(u, v)
            if math.dist(p, (q.x, q.y, q.z)) > 1e-12 * size:
                return False
        return True

    def to_core(self, uv, what="start_uv"):
        """Core parameters of a point given by the face's own (u, v)."""
        u, v = _pair(uv, what)
        if self.same_parameters:
            return (u, v)
        p = self.face.valueAt(u, v)
        _, core_uv, _ = _core.closest_point(self.core, (p.x, p.y, p.z), None)
        return tuple(core_uv)

    def to_face(self, points, core_uv):
        """The face's own parameters of a curve's samples, continuous across periodic seams
        (`core_uv`: the core's parameters of the samples, or None to project the points)."""
        if self.same_parameters and core_uv is not None:
            return [tuple(q) for q in core_uv]
        import FreeCAD

        s = self.face.Surface
        out = []
        periods = (s.UPeriod() if s.isUPeriodic() else 0.0, s.VPeriod() if s.isVPeriodic() else 0.0)
        for p in points:
            u, v = s.parameter(FreeCAD.Vector(*p))
            if out:  # unwrap: the nearest copy to the previous sample
                u, v = (_nearest_copy(x, prev, per) for x, prev, per in zip((u, v), out[-1], periods))
            out.append((u, v))
        return out


def _nearest_copy(x, previous, period):
    if period <= 0:
        return x
    return x + period * round((previous - x) / period)


def _pair(uv, what):
    try:
        u, v = float(uv[0]), float(uv[1])
    except (TypeError, IndexError, ValueError):
        raise InvalidInputError(f"{what}: expected (u, v), got {uv!r}") from None
    if not (math.isfinite(u) and math.isfinite(v)):
        raise InvalidInputError(f"{what}: has NaN or infinite components: {(u, v)}")
    return u, v


def _surface(arg, what):
    """An Implicit, or a _Parametric for anything that is a face."""
    if isinstance(arg, Implicit):
        return arg
    if arg is None:
        raise InvalidInputError(f"{what}: nothing given (an empty selection?)")
    return _Parametric(arg, what)


def _core_of(s):
    return s._core if isinstance(s, Implicit) else s.core


# --- results ------------------------------------------------------------------------------


class Curve:
    """One component of a traced curve."""

    __slots__ = ("points", "uv", "uv_b", "length", "stop", "start_stop", "closed", "distance")

    def __init__(self, core_curve, surface=None, surface_b=None):
        import FreeCAD

        pts = [tuple(p) for p in core_curve.points]
        self.points = [FreeCAD.Vector(*p) for p in pts]
        self.uv = surface.to_face(pts, core_curve.uv) if isinstance(surface, _Parametric) and core_curve.uv else []
        self.uv_b = (surface_b.to_face(pts, core_curve.uv_b)
                     if isinstance(surface_b, _Parametric) and getattr(core_curve, "uv_b", None) else [])
        self.length = core_curve.length
        self.stop = core_curve.stop
        self.start_stop = getattr(core_curve, "start_stop", core_curve.stop)
        self.closed = core_curve.closed
        self.distance = None

    def __len__(self):
        return len(self.points)

    def __repr__(self):
        kind = "closed" if self.closed else "open"
        return f"<Tracer.curves.Curve {kind}, {len(self.points)} points, length {self.length:.6g}, stop '{self.stop}'>"

    def edge(self):
        """A B-spline edge interpolating the samples (periodic for a closed curve)."""
        import Part

        # Interpolation needs well separated points: drop the ones closer than a millionth of
        # the curve's extent to the last kept one (a flow creeping into its end takes tiny
        # steps; the closing point of a closed curve repeats its start).
        gap = 1e-6 * max(1e-300, _extent(self.points))
        pts = []
        for p in self.points:
            if not pts or (p - pts[-1]).Length > gap:
                pts.append(p)
        if self.closed and len(pts) > 2 and (pts[-1] - pts[0]).Length <= gap:
            pts = pts[:-1]
        if len(pts) < 2:
            raise InvalidInputError(f"a curve of {len(pts)} point cannot make an edge")
        bs = Part.BSplineCurve()
        bs.interpolate(pts, PeriodicFlag=bool(self.closed and len(pts) > 2))
        return bs.toShape()

    def plane(self, tolerance=1e-7):
        """The Part.Plane the samples lie in within `tolerance`, or None (a line, or not planar)."""
        import Part

        if len(self.points) < 3:
            return None
        try:
            return Part.makePolygon(self.points).findPlane(tolerance)
        except Exception:  # a degenerate polygon
            return None


def _extent(pts):
    xs, ys, zs = ([getattr(p, c) for p in pts] for c in "xyz")
    return math.dist((min(xs), min(ys), min(zs)), (max(xs), max(ys), max(zs)))


# --- options ------------------------------------------------------------------------------


def _options(tolerance=None, max_length=None, max_steps=None, max_step=None, both_directions=None, box=None):
    """Core TraceOptions: `tolerance` sets both the absolute and the relative tolerance;
    `max_step` bounds the sample spacing (arc length)."""
    o = _core.TraceOptions()
    if max_step is not None:
        o.max_step = _positive(max_step, "max_step")
    if tolerance is not None:
        tol = float(tolerance)
        if not (tol > 0 and math.isfinite(tol)):
            raise InvalidInputError(f"tolerance must be a positive number, got {tolerance}")
        o.abs_tol = o.rel_tol = tol
    if max_length is not None:
        o.max_length = _positive(max_length, "max_length")
    if max_steps is not None:
        o.max_steps = int(max_steps)
    if both_directions is not None:
        o.both_directions = bool(both_directions)
    if box is not None:  # (min corner, max corner) for unbounded implicit surfaces
        o.box_min, o.box_max = vector3(box[0], "box min"), vector3(box[1], "box max")
    return o


def _curves(core_curves, surface=None, surface_b=None):
    # A component that does not leave its start (a seed on a face's corner whose curve runs
    # straight out of the domain) is no curve: dropped.
    out = [Curve(c, surface, surface_b) for c in core_curves]
    return [c for c in out if c.closed or (len(c.points) > 1 and c.length > 1e-6 * max(1.0, c.points[0].Length))]


def _direction(v, what):
    d = vector3(v, what)
    if math.hypot(*d) == 0:
        raise InvalidInputError(f"{what} is the zero vector")
    return d


# --- the curves ---------------------------------------------------------------------------


def section(face, point, normal, arc="surface", **options):
    """The plane section through `point` with `normal`: every component. `arc` is the ODE's
    arc length: 'surface' (3D) or 'uv' (in the parameter plane; parametric faces only)."""
    if arc not in ARC_CHOICES:
        raise InvalidInputError(f"section: arc must be one of {ARC_CHOICES}, not {arc!r}")
    s = _surface(face, "section")
    return _curves(_core.trace_section(_core_of(s), vector3(point, "point"), _direction(normal, "normal"),
                                       _options(**options), arc=arc), s)


def gradient(face, direction, start_uv, both_directions=False, **options):
    """The gradient curve of the constant field `direction` from `start_uv` (the face's own
    parameters): steepest descent of the height -direction . x (a water drop for -Z), down
    only unless `both_directions` (then also up, against the field, to the start)."""
    options["both_directions"] = both_directions
    s = _surface(face, "gradient")
    if isinstance(s, Implicit):
        raise InvalidInputError("gradient: give a face (a parametric surface), not an implicit surface")
    return _curves(_core.trace_gradient(s.core, _direction(direction, "direction"), s.to_core(start_uv),
                                        _options(**options)), s)


class _Foot:
    """A closest point as a one-point curve (the core result has point, uv, distance)."""

    def __init__(self, point, uv):
        self.points, self.uv, self.length, self.stop, self.closed = [point], [uv], 0.0, "converged", False


def closest_point(face, point, start_uv=None):
    """The point of the face nearest to `point`, by the gradient flow of the squared distance
    (from `start_uv`, or the nearest of a grid of samples), finished by Newton. A one-curve
    list: `.points[0]` is the foot point, `.uv[0]` its parameters, `.distance` the distance."""
    s = _surface(face, "closest_point")
    if isinstance(s, Implicit):
        raise InvalidInputError("closest_point: give a face (a parametric surface), not an implicit surface")
    start = None if start_uv is None else s.to_core(start_uv)
    foot, uv, distance = _core.closest_point(s.core, vector3(point, "point"), start)
    curve = Curve(_Foot(tuple(foot), tuple(uv)), s)
    curve.distance = distance
    return [curve]


class ContactPoint:
    """A point where two faces touch without crossing (an isolated point of their
    intersection): `.kind` 'contact', `.point` (FreeCAD.Vector), `.uv` and `.uv_b` (each face's
    own parameters), `.place` ('interior', 'edge_a', 'edge_b', 'corner_a', 'corner_b', 'edges':
    where on the faces), `.boundary` and `.boundary_b` (the edge or corner of each face it lies
    on, 'u0', 'u1v0', or ''), `.tangent` (the faces' normals are parallel there), `.gap` (the
    distance between the two faces' points)."""

    __slots__ = ("kind", "point", "uv", "uv_b", "place", "boundary", "boundary_b", "tangent", "gap")

    def __init__(self, core_point, a, b):
        import FreeCAD

        p = tuple(core_point.point)
        self.kind = "contact"
        self.point = FreeCAD.Vector(*p)
        self.uv = a.to_face([p], [core_point.uv_a])[0]
        self.uv_b = b.to_face([p], [core_point.uv_b])[0]
        self.place = core_point.place
        self.boundary, self.boundary_b = core_point.boundary_a, core_point.boundary_b
        self.tangent = core_point.tangent
        self.gap = core_point.gap

    def __repr__(self):
        return f"<Tracer.curves.ContactPoint {self.place} at ({self.point.x:.6g}, {self.point.y:.6g}, {self.point.z:.6g})>"


class Intersection(list):
    """The curves of an intersection (a list of Curve), with `.points`: the isolated contact
    points (ContactPoint) of two faces, and `.complete`: False where the faces touch along a
    curve or over an area, which is not reported (a warning says so)."""

    def __init__(self, curves=(), points=(), complete=True):
        super().__init__(curves)
        self.points = list(points)
        self.complete = complete


def intersect(shape_a, shape_b, start=None, **options):
    """The intersection of two surfaces, each a face or an Implicit: every component, or the
    one through `start` (a point near the intersection). `.uv` are on A (when A is a face),
    `.uv_b` on B (when both are faces). An Intersection (a list of Curve); for two faces
    without a start, its `.points` are the isolated points where they only touch."""
    a, b = _surface(shape_a, "intersect: A"), _surface(shape_b, "intersect: B")
    start = None if start is None else vector3(start, "start")
    if start is None and isinstance(a, _Parametric) and isinstance(b, _Parametric):
        curves, points, unresolved = _core.intersect_faces(a.core, b.core, _options(**options))
        if unresolved:
            import warnings

            warnings.warn(f"intersect: the faces touch along a curve or over an area in {unresolved} place(s); "
                          "such contacts are not reported", stacklevel=2)
        return Intersection(_curves(curves, a, b), [ContactPoint(p, a, b) for p in points], not unresolved)
    return Intersection(_curves(_core.trace_intersection(_core_of(a), _core_of(b), start, _options(**options)), a,
                                b if isinstance(a, _Parametric) else None))


def parallel(face, curve, distance, method="geodesic", **options):
    """Parallel curves at `distance` of a base curve on the face: by geodesics orthogonal to the
    base curve, or by normal sections (planes normal to its tangent). `curve` is a Curve of
    this module, an edge on the face, or a list of the face's (u, v). Both sides: the result
    holds the curve on the left (+distance) and, for a negative distance, on the right."""
    if method not in PARALLEL_METHODS:
        raise InvalidInputError(f"parallel: method must be one of {PARALLEL_METHODS}, not {method!r}")
    s = _surface(face, "parallel")
    if isinstance(s, Implicit):
        raise InvalidInputError("parallel: give a face (a parametric surface), not an implicit surface")
    uv = [s.to_core(q, "curve") for q in _base_uv(s, curve)]
    if len(uv) < 2:
        raise InvalidInputError("parallel: the base curve needs at least 2 points")
    d = float(distance)
    if not math.isfinite(d) or d == 0:
        raise InvalidInputError(f"parallel: distance must be a non-zero number, got {distance}")
    return _curves(_core.trace_parallel(s.core, uv, d, method, _options(**options)), s)


def _base_uv(s, curve, samples=200):
    """The base curve as the face's own (u, v) samples."""
    if isinstance(curve, Curve):
        if not curve.uv:
            raise InvalidInputError("parallel: the base curve has no (u, v) on a face")
        return curve.uv
    if hasattr(curve, "ShapeType"):  # an edge (or a wire) lying on the face
        edges = curve.Edges
        if not edges:
            raise InvalidInputError("parallel: the base curve shape has no edge")
        points = [p for e in edges for p in e.discretize(samples)]
        return s.to_face([(p.x, p.y, p.z) for p in points], None)
    return list(curve)


def isodistance(face, pole_uv, distance, **options):
    """The polar iso-distance curve (geodesic circle) of radius `distance` around the pole at
    `pole_uv` (the face's own parameters)."""
    s = _surface(face, "isodistance")
    if isinstance(s, Implicit):
        raise InvalidInputError("isodistance: give a face (a parametric surface), not an implicit surface")
    return _curves(_core.trace_isodistance(s.core, s.to_core(pole_uv, "pole_uv"), _positive(distance, "distance"),
                                           _options(**options)), s)


def helix(face, start_uv, direction, angle, **options):
    """The helix from `start_uv` (a face's (u, v); for an Implicit, a 3D point on it) at the
    constant `angle` (radians) to `direction`. Where no helix exists (the surface is too steep
    or too flat for the angle: the discriminant is negative) the curve stops with
    stop == 'no_helix'."""
    s = _surface(face, "helix")
    if isinstance(s, Implicit):
        start = vector3(start_uv, "start")
    else:
        start = s.to_core(start_uv)
    return _curves(_core.trace_helix(_core_of(s), start, _direction(direction, "direction"), float(angle),
                                     _options(**options)), s)


def silhouette(face, eye=None, direction=None, **options):
    """The silhouette (contour generator) of the face seen from the point `eye` (central
    projection) or along `direction` (parallel projection): every component."""
    if (eye is None) == (direction is None):
        raise InvalidInputError("silhouette: give either eye (a point) or direction (a vector), not both or none")
    s = _surface(face, "silhouette")
    eye = None if eye is None else vector3(eye, "eye")
    direction = None if direction is None else _direction(direction, "direction")
    return _curves(_core.trace_silhouette(_core_of(s), eye, direction, _options(**options)), s)
