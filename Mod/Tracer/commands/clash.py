"""Workbench command of the Clash study. Registered when Tracer.commands is imported (lazily, by
InitGui.Initialize); the task panel and the C++ core are imported only when it runs."""

import FreeCAD
import FreeCADGui

from ..gui import icon, is_track


def selected_parts():
    """The selected objects with a solid or shell shape (not Tracer's own features), in
    selection order."""
    out = []
    for obj in FreeCADGui.Selection.getSelection():
        shape = getattr(obj, "Shape", None)
        if shape is None or is_track(obj) or getattr(obj, "TracerKind", "") or obj in out:
            continue
        try:
            if shape.isNull() or not shape.Faces:
                continue
        except Exception:
            continue
        out.append(obj)
    return out


def selected_assembly():
    """(assembly, joint) of a selected FreeCAD 1.0 Assembly, or of a selected joint of one (the
    joint then None for the assembly alone); (None, None) when none is selected."""
    for obj in FreeCADGui.Selection.getSelection():
        if obj.isDerivedFrom("Assembly::AssemblyObject"):
            return obj, None
        if hasattr(obj, "JointType") and hasattr(obj, "Reference1"):
            for parent in obj.InListRecursive:
                if parent.isDerivedFrom("Assembly::AssemblyObject"):
                    return parent, obj
    return None, None


class ClashCommand:
    """Opens the task panel that makes a Clash study of the selected parts."""

    def GetResources(self):
        return {
            "Pixmap": icon("Tracer_Clash"),
            "MenuText": "Clash study",
            "ToolTip": "Which parts of a mechanism touch while it moves, from when to when, and where.\n"
                       "Select two or more parts (in the tree), then set each part's motion in the task "
                       "panel (static, translation, rotation, screw, keyframed placements).\nOr select "
                       "an Assembly (FreeCAD 1.0) or one of its joints: its solver moves the parts, the joint "
                       "going from a start to an end value.\nMakes a "
                       "Clash study: a spreadsheet of the clashes (one row per pair and interval) with "
                       "exact contact times, and the contact curves of every frame.",
        }

    def IsActive(self):
        if FreeCAD.ActiveDocument is None or FreeCADGui.Control.activeDialog():
            return False
        return selected_assembly()[0] is not None or len(selected_parts()) >= 2

    def Activated(self):
        from ..gui.task_clash import TaskClash

        assembly, joint = selected_assembly()
        if assembly is not None:
            FreeCADGui.Control.showDialog(TaskClash(assembly=assembly, joint=joint))
            return
        parts = selected_parts()
        if len(parts) < 2:
            FreeCAD.Console.PrintError(f"Tracer: select two or more parts, not {len(parts)}\n")
            return
        FreeCADGui.Control.showDialog(TaskClash(parts=parts))


FreeCADGui.addCommand("Tracer_Clash", ClashCommand())

TOOLBAR = ["Tracer_Clash"]
MENU = list(TOOLBAR)
