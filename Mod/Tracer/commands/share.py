"""Workbench commands that hand a Track's results on: its curves to STEP, its events to CSV,
its animation to a GIF (or MP4). Each acts on the selected Track (or the document's only one)
and asks for the file; the Track's context menu has the same actions (Tracer.gui.share_menu)."""

import FreeCAD
import FreeCADGui

from ..gui import icon, selected_tracks, tracks


def _track():
    """The selected Track, else the document's only Track, else None."""
    chosen = selected_tracks()
    if chosen:
        return chosen[0]
    found = tracks(FreeCAD.ActiveDocument)
    return found[0] if len(found) == 1 else None


class _ShareCommand:
    PIXMAP, TEXT, TIP, FUNCTION = "", "", "", ""

    def GetResources(self):
        return {"Pixmap": icon(self.PIXMAP), "MenuText": self.TEXT, "ToolTip": self.TIP}

    def IsActive(self):
        return FreeCAD.ActiveDocument is not None and _track() is not None

    def Activated(self):
        from ..gui import share_menu

        track = _track()
        if track is None:
            FreeCAD.Console.PrintError("Tracer: select a Track first\n")
            return
        getattr(share_menu, self.FUNCTION)(track)


class ExportStepCommand(_ShareCommand):
    PIXMAP, TEXT, FUNCTION = "Tracer_Frame", "Export curves to STEP...", "export_step_dialog"
    TIP = ("Write the curves of every frame of the selected Track to a STEP file: one compound per "
           "frame, named by its time")


class ExportCsvCommand(_ShareCommand):
    PIXMAP, TEXT, FUNCTION = "Tracer_Timeline", "Export events to CSV...", "export_csv_dialog"
    TIP = "Write the events of the selected Track (kind, time, point, parameters) to a CSV file"


class ExportAnimationCommand(_ShareCommand):
    PIXMAP, TEXT, FUNCTION = "Tracer_TimeSlider", "Export animation...", "export_animation_dialog"
    TIP = ("Render the 3D view at every frame of the selected Track (the part and the curves at "
           "that time, with the time and curve count written on each image) into an animated GIF, "
           "or an MP4 where ffmpeg is installed. Escape in the progress bar cancels")


FreeCADGui.addCommand("Tracer_ExportStep", ExportStepCommand())
FreeCADGui.addCommand("Tracer_ExportCsv", ExportCsvCommand())
FreeCADGui.addCommand("Tracer_ExportAnimation", ExportAnimationCommand())

MENU = ["Tracer_ExportStep", "Tracer_ExportCsv", "Tracer_ExportAnimation"]
