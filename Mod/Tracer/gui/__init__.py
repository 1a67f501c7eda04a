"""Tracer's GUI: the Track view provider, its task panel and the time slider.

Imported only when FreeCAD runs with its GUI (by the commands and by the Track's view object);
nothing here touches the C++ core at import time.
"""

import os

_PACKAGE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def resources_dir():
    """The workbench's Resources folder: beside the package in an installed or staged Mod
    folder (<Mod>/Tracer/Resources next to <Mod>/Tracer/Tracer), or at the repository root when
    run from a source checkout (<repo>/Resources next to <repo>/Mod/Tracer)."""
    for candidate in (os.path.join(os.path.dirname(_PACKAGE), "Resources"),
                      os.path.join(os.path.dirname(os.path.dirname(_PACKAGE)), "Resources")):
        if os.path.isdir(candidate):
            return candidate
    return os.path.join(os.path.dirname(_PACKAGE), "Resources")


def icon(name):
    """Path of an icon of Resources/icons (name without '.svg')."""
    return os.path.join(resources_dir(), "icons", name + ".svg")


def ui_file(name):
    """Path of a Qt Designer file of Resources/ui (name without '.ui')."""
    return os.path.join(resources_dir(), "ui", name + ".ui")


def alive(widget):
    """True if the Qt widget exists and its C++ side was not deleted (a closed dock, say)."""
    try:
        import shiboken2

        return widget is not None and shiboken2.isValid(widget)
    except ImportError:
        return widget is not None


TRACK_PROPERTIES = ("FaceA", "FaceB", "T0", "T1", "Time", "FrameCount")


def is_track(obj):
    """True for a Tracer Track (a Part::FeaturePython with the Track's properties)."""
    try:
        if obj.TypeId != "Part::FeaturePython":
            return False
        props = obj.PropertiesList
    except Exception:  # a deleted object, or not a document object
        return False
    return all(p in props for p in TRACK_PROPERTIES)


def is_clash_study(obj):
    """True for a Tracer Clash study (Tracer.features.clash)."""
    try:
        return obj.TypeId == "Part::FeaturePython" and getattr(obj, "TracerKind", "") == "ClashStudy"
    except Exception:
        return False


def is_timed(obj):
    """True for what the time slider moves: a Track or a Clash study (T0, T1, FrameCount, Time)."""
    return is_track(obj) or is_clash_study(obj)


def tracks(doc, kind=is_track):
    """The Track objects of a document (none for no document); with kind=is_timed, the Clash
    studies too."""
    if doc is None:
        return []
    return [o for o in doc.Objects if kind(o)]


def selected_tracks(kind=is_track):
    """Selected Track objects, in selection order; a selected child of a Track (a frame, a
    curve, the event sheet) stands for its Track. kind=is_timed: Clash studies too."""
    import FreeCADGui

    found = []
    for obj in FreeCADGui.Selection.getSelection():
        candidates = [obj] if kind(obj) else [o for o in obj.InList if kind(o)]
        for c in candidates:
            if c not in found:
                found.append(c)
    return found


def face_label(obj, sub):
    """'Label: Face1 (Toroid)' for a face of a Part object; tolerant of missing pieces."""
    if obj is None:
        return "(no face)"
    text = f"{obj.Label}: {sub}" if sub else obj.Label
    try:
        if not sub and len(obj.Shape.Faces) > 1:
            return text + f" (whole object, {len(obj.Shape.Faces)} faces)"
        face = obj.Shape.getElement(sub) if sub else obj.Shape.Faces[0]
        text += f" ({type(face.Surface).__name__})"
    except Exception:
        pass
    return text


def selected_faces():
    """Faces selected in the 3D view or the tree, in selection order, as (object, 'FaceN'):
    each selected face sub-element, and each whole object whose shape is a single face; a whole
    object of more than one face (a solid, a body) as (object, ''): all its faces."""
    import FreeCADGui

    faces = []
    for sel in FreeCADGui.Selection.getSelectionEx():
        obj = sel.Object
        subs = list(sel.SubElementNames)
        if subs:
            faces += [(obj, s) for s in subs if s.startswith("Face")]
        elif not is_track(obj):
            shape = getattr(obj, "Shape", None)
            try:
                if shape is not None and len(shape.Faces) == 1:
                    faces.append((obj, "Face1"))
                elif shape is not None and len(shape.Faces) > 1:
                    faces.append((obj, ""))
            except Exception:
                pass
    return faces
