"""Workbench commands of the curves on surfaces (Tracer.curves): one command per curve kind.
Imported by Tracer.commands; registers its commands with FreeCADGui.

Each command reads the selection (a face, and where the kind needs it a picked point, a second
face, an edge or a vertex), makes the parametric feature with sensible defaults (one undo
step) and selects it, so that its inputs can be edited in the property editor; a failure shows
a message and leaves the document unchanged. The macro equivalent of each is the make*
function of Tracer.features.curves that it calls.
"""

import FreeCAD
import FreeCADGui

from ..gui import icon


def _selection():
    """(faces, edges, vertices, picked) of the selection: faces/edges as (obj, 'SubName'),
    vertices as points, picked points on the faces in selection order."""
    faces, edges, vertices, picked = [], [], [], []
    for sel in FreeCADGui.Selection.getSelectionEx():
        obj = sel.Object
        names = list(sel.SubElementNames)
        points = list(sel.PickedPoints) if hasattr(sel, "PickedPoints") else []
        if not names:
            shape = getattr(obj, "Shape", None)
            if shape is not None and not shape.isNull() and len(shape.Faces) == 1:
                faces.append((obj, "Face1"))
            continue
        for k, name in enumerate(names):
            if name.startswith("Face"):
                faces.append((obj, name))
                if k < len(points):
                    picked.append(points[k])
            elif name.startswith("Edge"):
                edges.append((obj, name))
            elif name.startswith("Vertex"):
                vertices.append(obj.Shape.getElement(name).Point)
    return faces, edges, vertices, picked


def _face_shape(face):
    return face[0].Shape.getElement(face[1])


def _point_on(face, picked):
    """A picked point, else the face's centre of mass projected onto the face."""
    shape = _face_shape(face)
    if picked:
        return picked[0]
    return shape.Surface.value(*shape.Surface.parameter(shape.CenterOfMass))


def _uv_on(face, picked):
    shape = _face_shape(face)
    return shape.Surface.parameter(_point_on(face, picked))


def _size(face):
    return _face_shape(face).BoundBox.DiagonalLength


def _view_direction():
    try:
        return FreeCADGui.ActiveDocument.ActiveView.getViewDirection()
    except Exception:
        return FreeCAD.Vector(0, 0, -1)


class _CurveCommand:
    """A command that makes one kind of curve feature from the selection."""

    kind, menu, tip, needs = "", "", "", ""

    def GetResources(self):
        return {"Pixmap": icon(f"Tracer_{self.kind}"), "MenuText": self.menu,
                "ToolTip": f"{self.tip}\nSelect {self.needs}."}

    def IsActive(self):
        if FreeCAD.ActiveDocument is None or FreeCADGui.Control.activeDialog():
            return False
        return self.accepts(*_selection())

    def Activated(self):
        from ..features import curves as CF

        doc = FreeCAD.ActiveDocument
        selection = _selection()
        if not self.accepts(*selection):
            FreeCAD.Console.PrintError(f"Tracer: select {self.needs}\n")
            return
        try:
            obj = self.make(CF, doc, *selection)
        except Exception as e:
            FreeCAD.Console.PrintError(f"Tracer: {self.menu}: {e}\n")
            from PySide import QtGui

            QtGui.QMessageBox.critical(FreeCADGui.getMainWindow(), "Tracer",
                                       f"{self.menu}: {type(e).__name__}: {e}")
            return
        FreeCAD.Console.PrintMessage(f"Tracer: {obj.Label}: {obj.Components} curve(s), stops {list(obj.Stops)}\n")
        FreeCADGui.Selection.clearSelection()
        FreeCADGui.Selection.addSelection(obj)

    # A subclass says what selection it takes, and makes its feature from it.
    def accepts(self, faces, edges, vertices, picked):
        return len(faces) == 1 and not edges and not vertices

    def make(self, CF, doc, faces, edges, vertices, picked):
        raise NotImplementedError


class SectionCommand(_CurveCommand):
    kind, menu, needs = "Section", "Plane section", "one face (the plane goes through the picked point)"
    tip = "Trace the section of a face by a plane normal to the view direction"

    def make(self, CF, doc, faces, edges, vertices, picked):
        return CF.makeSection(doc, faces[0], _point_on(faces[0], picked), _view_direction())


class GradientCommand(_CurveCommand):
    kind, menu, needs = "Gradient", "Gradient curve", "one face (the curve starts at the picked point)"
    tip = "Trace the steepest descent of height (a water drop's path) from a point of a face"

    def make(self, CF, doc, faces, edges, vertices, picked):
        return CF.makeGradient(doc, faces[0], _uv_on(faces[0], picked), direction=(0, 0, -1))


class ClosestPointCommand(_CurveCommand):
    kind, menu, needs = "ClosestPoint", "Closest point", "one face and one vertex"
    tip = "Find the point of a face closest to a vertex, by the gradient flow of the distance"

    def accepts(self, faces, edges, vertices, picked):
        return len(faces) == 1 and len(vertices) == 1 and not edges

    def make(self, CF, doc, faces, edges, vertices, picked):
        return CF.makeClosestPoint(doc, faces[0], vertices[0])


class IntersectionCommand(_CurveCommand):
    kind, menu, needs = "Intersection", "Surface intersection", "two faces"
    tip = "Trace every intersection curve of two faces by ODEs (each face parametric, or implicit when analytic)"

    def accepts(self, faces, edges, vertices, picked):
        return len(faces) == 2 and not edges and not vertices

    def make(self, CF, doc, faces, edges, vertices, picked):
        return CF.makeIntersection(doc, faces[0], faces[1])


class ParallelCommand(_CurveCommand):
    kind, menu, needs = "Parallel", "Parallel curve", "one face and one edge lying on it"
    tip = "Trace the curve at a constant geodesic distance from an edge on a face"

    def accepts(self, faces, edges, vertices, picked):
        return len(faces) == 1 and len(edges) == 1 and not vertices

    def make(self, CF, doc, faces, edges, vertices, picked):
        return CF.makeParallel(doc, faces[0], edges[0], 0.1 * _size(faces[0]))


class IsoDistanceCommand(_CurveCommand):
    kind, menu, needs = "IsoDistance", "Iso-distance curve", "one face (the pole is the picked point)"
    tip = "Trace the geodesic circle around a pole on a face"

    def make(self, CF, doc, faces, edges, vertices, picked):
        return CF.makeIsoDistance(doc, faces[0], _uv_on(faces[0], picked), 0.1 * _size(faces[0]))


class HelixCommand(_CurveCommand):
    kind, menu, needs = "Helix", "Helix", "one face (the helix starts at the picked point)"
    tip = "Trace a curve at a constant angle (45 degrees) to the Z axis on a face"

    def make(self, CF, doc, faces, edges, vertices, picked):
        return CF.makeHelix(doc, faces[0], _uv_on(faces[0], picked), direction=(0, 0, 1), angle=45.0)


class SilhouetteCommand(_CurveCommand):
    kind, menu, needs = "Silhouette", "Silhouette", "one face"
    tip = "Trace the silhouette of a face seen along the current view direction"

    def make(self, CF, doc, faces, edges, vertices, picked):
        return CF.makeSilhouette(doc, faces[0], direction=_view_direction())


_COMMANDS = [SectionCommand, GradientCommand, ClosestPointCommand, IntersectionCommand, ParallelCommand,
             IsoDistanceCommand, HelixCommand, SilhouetteCommand]
for _cls in _COMMANDS:
    FreeCADGui.addCommand(f"Tracer_{_cls.kind}", _cls())

TOOLBAR = [f"Tracer_{c.kind}" for c in _COMMANDS]  # command names, in toolbar order
MENU = list(TOOLBAR)
