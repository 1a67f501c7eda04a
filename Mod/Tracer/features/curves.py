"""Parametric curve features: one Part::FeaturePython per traced curve (Tracer.curves).

A feature links its face(s) (and, for a parallel, its base edge), keeps the curve's inputs as
properties, and on recompute calls one function of Tracer.curves. Its Shape is a compound of
B-spline edges through the ODE samples; where the curve is planar it also fills a sketch
(`obj.Sketch`) that lies in the curve's plane. Macro equivalents of the workbench commands:

    Tracer.makeSection(doc, (obj, 'Face1'), point=V(0, 0, 1), normal=V(0, 0, 1))
    Tracer.makeGradient(doc, (obj, 'Face1'), start_uv=(0.3, 0.4), direction=V(0, 0, -1))
    Tracer.makeClosestPoint(doc, (obj, 'Face1'), point=V(1, 2, 3))
    Tracer.makeIntersection(doc, (a, 'Face1'), (b, 'Face1'), implicit_b=True)
    Tracer.makeParallel(doc, (obj, 'Face1'), (obj, 'Edge1'), distance=0.5, method='geodesic')
    Tracer.makeIsoDistance(doc, (obj, 'Face1'), pole_uv=(0, 1.2), distance=0.5)
    Tracer.makeHelix(doc, (obj, 'Face1'), start_uv=(0, 0), direction=V(0, 0, 1), angle=45)
    Tracer.makeSilhouette(doc, (obj, 'Face1'), direction=V(1, 1, 1))   # or eye=V(...)
"""

import math

import FreeCAD

from ..api import curves as C
from .document import NoState, linked_shape, recompute_new, transaction
from ..api.errors import InvalidInputError

KINDS = ("Section", "Gradient", "ClosestPoint", "Intersection", "Parallel", "IsoDistance", "Helix", "Silhouette")

# The inputs of each kind: (property type, name, group, tooltip).
_INPUTS = {
    "Section": [("App::PropertyVector", "Point", "Plane", "A point of the cutting plane"),
                ("App::PropertyVector", "Normal", "Plane", "The cutting plane's normal"),
                ("App::PropertyEnumeration", "ArcLength", "Tracing", "Arc length of the ODE: on the surface or in (u, v)")],
    "Gradient": [("App::PropertyFloat", "StartU", "Start", "Start point: the face's u"),
                 ("App::PropertyFloat", "StartV", "Start", "Start point: the face's v"),
                 ("App::PropertyVector", "Direction", "Field", "The constant field (-Z: a water drop)")],
    "ClosestPoint": [("App::PropertyVector", "Point", "Point", "The point to project onto the face"),
                     ("App::PropertyFloat", "Distance", "Result", "Distance from Point to the face")],
    "Intersection": [("App::PropertyLinkSub", "FaceB", "Surfaces", "The second face"),
                     ("App::PropertyBool", "ImplicitA", "Surfaces", "Use face A's exact implicit form (analytic faces)"),
                     ("App::PropertyBool", "ImplicitB", "Surfaces", "Use face B's exact implicit form (analytic faces)")],
    "Parallel": [("App::PropertyLinkSub", "BaseCurve", "Base", "The base curve: an edge lying on the face"),
                 ("App::PropertyDistance", "Offset", "Base", "Distance along the surface (negative: the other side)"),
                 ("App::PropertyEnumeration", "Method", "Base", "Geodesics orthogonal to the base curve, or normal sections")],
    "IsoDistance": [("App::PropertyFloat", "PoleU", "Pole", "The pole: the face's u"),
                    ("App::PropertyFloat", "PoleV", "Pole", "The pole: the face's v"),
                    ("App::PropertyDistance", "Radius", "Pole", "Geodesic distance from the pole")],
    "Helix": [("App::PropertyFloat", "StartU", "Start", "Start point: the face's u"),
              ("App::PropertyFloat", "StartV", "Start", "Start point: the face's v"),
              ("App::PropertyVector", "Direction", "Helix", "The direction the helix keeps its angle to"),
              ("App::PropertyAngle", "Angle", "Helix", "Constant angle between the curve and Direction")],
    "Silhouette": [("App::PropertyEnumeration", "Projection", "View", "Central (from Eye) or parallel (along Direction)"),
                   ("App::PropertyVector", "Eye", "View", "The viewpoint of a central projection"),
                   ("App::PropertyVector", "Direction", "View", "The view direction of a parallel projection")],
}
_ENUMS = {"ArcLength": ["surface", "uv"], "Method": ["geodesic", "normal_section"], "Projection": ["Parallel", "Central"]}


class CurveFeature(NoState):
    """Proxy of a traced-curve Part::FeaturePython; execute() reads the properties and calls
    one function of Tracer.curves."""

    def __init__(self, obj, kind):
        if kind not in KINDS:
            raise InvalidInputError(f"unknown curve kind {kind!r}; one of {KINDS}")
        obj.addProperty("App::PropertyString", "Kind", "Curve", "What the curve is")
        obj.Kind = kind
        obj.setEditorMode("Kind", 1)
        obj.addProperty("App::PropertyLinkSub", "Face", "Surfaces", "The face: (object, 'FaceN')")
        for prop, name, group, tip in _INPUTS[kind]:
            obj.addProperty(prop, name, group, tip)
            if name in _ENUMS:
                setattr(obj, name, _ENUMS[name])
        obj.addProperty("App::PropertyFloat", "Tolerance", "Tracing", "ODE tolerance (absolute and relative)")
        obj.Tolerance = 1e-10
        obj.addProperty("App::PropertyFloat", "FitTolerance", "Tracing",
                        "Largest distance of the B-spline edge from the traced curve")
        obj.FitTolerance = 1e-7
        obj.addProperty("App::PropertyInteger", "Components", "Result", "Number of curves found")
        obj.addProperty("App::PropertyStringList", "Stops", "Result", "Why each curve ended")
        obj.addProperty("App::PropertyFloatList", "Lengths", "Result", "Arc length of each curve")
        obj.addProperty("App::PropertyLink", "Sketch", "Result", "The curves in their plane, when planar")
        for name in ("Components", "Stops", "Lengths", "Sketch") + (("Distance",) if kind == "ClosestPoint" else ()):
            obj.setEditorMode(name, 1)
        obj.Proxy = self

    def onDocumentRestored(self, obj):
        obj.Proxy = self

    # --- recompute -------------------------------------------------------------------------

    def trace(self, obj):
        """The curves of the feature's current properties."""
        face = linked_shape(obj.Face, f"{obj.Label}: Face")
        # Samples close enough that the interpolating B-spline stays within FitTolerance of
        # the curve: a cubic through samples h apart on a curve of radius rho errs by about
        # h^4 / (384 rho^3); rho >= size / 16 is assumed (tighter curves are sampled by the
        # ODE's own error control, but their fit may exceed FitTolerance).
        size = max(face.BoundBox.DiagonalLength, 1e-12)
        rho = size / 16
        step = (384.0 * max(obj.FitTolerance, 1e-15) * rho ** 3) ** 0.25
        kind, tol = obj.Kind, {"tolerance": obj.Tolerance, "max_step": min(step, size / 32)}
        if kind == "Section":
            return C.section(face, obj.Point, obj.Normal, arc=obj.ArcLength, **tol)
        if kind == "Gradient":
            return C.gradient(face, obj.Direction, (obj.StartU, obj.StartV), **tol)
        if kind == "ClosestPoint":
            return C.closest_point(face, obj.Point)
        if kind == "Intersection":
            face_b = linked_shape(obj.FaceB, f"{obj.Label}: FaceB")
            a = C.Implicit.of_face(face) if obj.ImplicitA else face
            b = C.Implicit.of_face(face_b) if obj.ImplicitB else face_b
            return C.intersect(a, b, **tol)
        if kind == "Parallel":
            base = linked_shape(obj.BaseCurve, f"{obj.Label}: BaseCurve", prefix="Edge", single_face=False)
            return C.parallel(face, base, obj.Offset.Value, method=obj.Method, **tol)
        if kind == "IsoDistance":
            return C.isodistance(face, (obj.PoleU, obj.PoleV), obj.Radius.Value, **tol)
        if kind == "Helix":
            return C.helix(face, (obj.StartU, obj.StartV), obj.Direction, math.radians(obj.Angle.Value), **tol)
        if kind == "Silhouette":
            if obj.Projection == "Central":
                return C.silhouette(face, eye=obj.Eye, **tol)
            return C.silhouette(face, direction=obj.Direction, **tol)
        raise InvalidInputError(f"unknown curve kind {kind!r}")

    def execute(self, obj):
        import Part

        self.last_error = None
        try:
            found = self.trace(obj)
        except Exception as e:  # kept for the make* functions, which re-raise it
            self.last_error = e
            if isinstance(e, NotImplementedError):  # FreeCAD 0.20 would swallow it
                raise RuntimeError(str(e)) from e
            raise
        if obj.Kind == "ClosestPoint":
            obj.Shape = Part.Vertex(found[0].points[0])
            obj.Distance = found[0].distance
        else:
            edges = [c.edge() for c in found if len(c.points) >= 2]
            obj.Shape = Part.makeCompound(edges)
        obj.Components = len(found)
        obj.Stops = [c.stop for c in found]
        obj.Lengths = [float(c.length) for c in found]
        self._fill_sketch(obj, found)

    def _fill_sketch(self, obj, found):
        """The curves in a sketch in their plane when they are planar (all in one plane);
        otherwise no sketch (an existing one is emptied)."""
        plane = _common_plane(found, max(obj.Tolerance, 1e-9) * 100)
        sketch = obj.Sketch
        if plane is None:
            if sketch is not None:
                sketch.deleteAllGeometry()
                sketch.recompute()
                sketch.purgeTouched()
            return
        if sketch is None:
            sketch = obj.Document.addObject("Sketcher::SketchObject", f"{obj.Name}Sketch")
            obj.Sketch = sketch
            if FreeCAD.GuiUp:  # the same curves as the feature: shown on demand
                sketch.ViewObject.Visibility = False
        sketch.Label = f"{obj.Label} sketch"
        sketch.deleteAllGeometry()
        origin, normal = plane
        placement = FreeCAD.Placement(origin, FreeCAD.Rotation(FreeCAD.Vector(0, 0, 1), normal))
        sketch.Placement = placement
        inverse = placement.inverse().toMatrix()
        for edge in obj.Shape.Edges:
            curve = edge.Curve.copy()
            curve.transform(inverse)
            for k, p in enumerate(curve.getPoles(), start=1):  # flatten the rounding noise
                curve.setPole(k, FreeCAD.Vector(p.x, p.y, 0), curve.getWeight(k))
            sketch.addGeometry(curve, False)
        sketch.recompute()
        sketch.purgeTouched()  # filled by this recompute: the document's need not run it again


def _common_plane(found, tolerance):
    """(origin, normal) of the one plane all the curves lie in, or None."""
    points = [p for c in found for p in c.points]
    if len(points) < 3:
        return None
    import Part

    try:
        plane = Part.makePolygon(points).findPlane(tolerance)
    except Exception:
        return None
    if plane is None:
        return None
    return plane.projectPoint(points[0]), plane.Axis


def make_curve(doc, kind, face, name=None, **inputs):
    """Creates and recomputes a curve feature (one undo step); returns it. On failure the
    document is left as it was and the error is raised. `inputs` are property values."""
    if doc is None:
        raise InvalidInputError(f"make{kind}: no document")
    if face is None or not isinstance(face, tuple):
        raise InvalidInputError(f"make{kind}: give the face as (object, 'FaceN')")
    with transaction(doc, kind):
        obj = doc.addObject("Part::FeaturePython", name or kind)
        CurveFeature(obj, kind)
        obj.Face = (face[0], [face[1]] if face[1] else [])
        for prop, value in inputs.items():
            if prop not in obj.PropertiesList:
                raise InvalidInputError(f"make{kind}: no input {prop!r}")
            if isinstance(value, tuple) and len(value) == 2 and hasattr(value[0], "Document"):
                value = (value[0], [value[1]])  # a link (object, 'SubName')
            setattr(obj, prop, value)
        if FreeCAD.GuiUp:
            from ..gui.view_provider import ViewProviderCurve

            ViewProviderCurve(obj.ViewObject)
            vobj = obj.ViewObject
            vobj.LineColor = vobj.PointColor = (0.8, 0.1, 0.15)  # the traced curve stands out
            vobj.LineWidth, vobj.PointSize = 3.0, 6.0
        recompute_new(obj, f"make{kind}")
        if obj.Sketch is not None:
            obj.Sketch.purgeTouched()
    return obj


def _vec(v):
    return FreeCAD.Vector(*C.vector3(v))


def makeSection(doc, face, point, normal, arc="surface", tolerance=1e-10):
    return make_curve(doc, "Section", face, Point=_vec(point), Normal=_vec(normal), ArcLength=arc, Tolerance=tolerance)


def makeGradient(doc, face, start_uv, direction=(0, 0, -1), tolerance=1e-10):
    return make_curve(doc, "Gradient", face, StartU=float(start_uv[0]), StartV=float(start_uv[1]),
                      Direction=_vec(direction), Tolerance=tolerance)


def makeClosestPoint(doc, face, point):
    return make_curve(doc, "ClosestPoint", face, Point=_vec(point))


def makeIntersection(doc, face, face_b, implicit_a=False, implicit_b=False, tolerance=1e-10):
    return make_curve(doc, "Intersection", face, FaceB=face_b, ImplicitA=bool(implicit_a), ImplicitB=bool(implicit_b),
                      Tolerance=tolerance)


def makeParallel(doc, face, base_edge, distance, method="geodesic", tolerance=1e-10):
    return make_curve(doc, "Parallel", face, BaseCurve=base_edge, Offset=float(distance), Method=method,
                      Tolerance=tolerance)


def makeIsoDistance(doc, face, pole_uv, distance, tolerance=1e-10):
    return make_curve(doc, "IsoDistance", face, PoleU=float(pole_uv[0]), PoleV=float(pole_uv[1]),
                      Radius=float(distance), Tolerance=tolerance)


def makeHelix(doc, face, start_uv, direction=(0, 0, 1), angle=45.0, tolerance=1e-10):
    """`angle` in degrees (the property editor's unit)."""
    return make_curve(doc, "Helix", face, StartU=float(start_uv[0]), StartV=float(start_uv[1]),
                      Direction=_vec(direction), Angle=float(angle), Tolerance=tolerance)


def makeSilhouette(doc, face, eye=None, direction=None, tolerance=1e-10):
    if (eye is None) == (direction is None):
        raise InvalidInputError("makeSilhouette: give either eye or direction")
    if eye is not None:
        return make_curve(doc, "Silhouette", face, Projection="Central", Eye=_vec(eye), Tolerance=tolerance)
    return make_curve(doc, "Silhouette", face, Projection="Parallel", Direction=_vec(direction), Tolerance=tolerance)
