"""Workbench commands of the Track: track, time slider, timeline, demo. Registered when
Tracer.commands is imported (lazily, by InitGui.Initialize); the GUI modules and the C++ core
are imported only when a command runs."""

import os

import FreeCAD
import FreeCADGui

from ..gui import icon, is_timed, selected_faces, selected_tracks, tracks

ICONS = os.path.dirname(icon("Tracer"))


class TrackCommand:
    """Opens the task panel that tracks the intersection of the two (or three) selected faces."""

    def GetResources(self):
        return {
            "Pixmap": icon("Tracer_Track"),
            "MenuText": "Track intersection",
            "ToolTip": "Track the intersection curves of two deforming faces through time.\n"
                       "Select two faces (in the 3D view, or two single-face objects), then "
                       "choose how each face moves.\nWith three faces selected (Ctrl-click), "
                       "track the curves of each pair and the triple points where all three meet.\n"
                       "Select two whole objects (solids, bodies: in the tree) to track their "
                       "intersection as wires across their faces and when they first touch.",
        }

    def IsActive(self):
        if FreeCAD.ActiveDocument is None or FreeCADGui.Control.activeDialog():
            return False
        return len(selected_faces()) in (2, 3)

    def Activated(self):
        from ..gui.task_track import TaskTrack

        faces = selected_faces()
        if len(faces) not in (2, 3):
            FreeCAD.Console.PrintError(f"Tracer: select two or three faces, not {len(faces)}\n")
            return
        FreeCADGui.Control.showDialog(TaskTrack(faces=faces))


class TimeSliderCommand:
    """Shows the dock that moves a Track through time."""

    def GetResources(self):
        return {
            "Pixmap": icon("Tracer_TimeSlider"),
            "MenuText": "Time slider",
            "ToolTip": "Show a slider that moves the selected Track (or the document's first "
                       "Track) through its time range",
        }

    def IsActive(self):
        if FreeCAD.ActiveDocument is None:
            return False
        return bool(selected_tracks(is_timed)) or bool(tracks(FreeCAD.ActiveDocument, is_timed))

    def Activated(self):
        from ..gui import time_slider

        chosen = selected_tracks(is_timed)
        time_slider.show(chosen[0] if chosen else None)


class TimelineCommand:
    """Shows the timeline plot of the selected Track (or of the document's first Track)."""

    def GetResources(self):
        return {
            "Pixmap": icon("Tracer_Timeline"),
            "MenuText": "Timeline plot",
            "ToolTip": "Show the loop count over time, with the events marked, of the selected "
                       "Track (or the document's first Track); the plot is the PNG saved beside "
                       "the document",
        }

    def IsActive(self):
        if FreeCAD.ActiveDocument is None:
            return False
        return bool(selected_tracks()) or bool(tracks(FreeCAD.ActiveDocument))

    def Activated(self):
        from ..gui import timeline_view

        chosen = selected_tracks() or tracks(FreeCAD.ActiveDocument)
        timeline_view.show(chosen[0])


class DemoCommand:
    """Builds and tracks the torus-through-plane demo in a new document."""

    def GetResources(self):
        return {
            "Pixmap": icon("Tracer"),
            "MenuText": "Torus-through-plane demo",
            "ToolTip": "Track the intersection of a moving torus with a plane and add the curves "
                       "of every frame to a new document",
        }

    def IsActive(self):
        return True

    def Activated(self):
        from .. import demo
        import tempfile

        out = os.path.join(tempfile.gettempdir(), "TracerDemo")
        try:
            demo.run(out, log=lambda s: FreeCAD.Console.PrintMessage(s + "\n"))
        except Exception as e:  # shown to the user, never a crash
            FreeCAD.Console.PrintError(f"Tracer demo failed: {e}\n")
            from PySide import QtGui

            QtGui.QMessageBox.critical(None, "Tracer", str(e))


FreeCADGui.addCommand("Tracer_Track", TrackCommand())
FreeCADGui.addCommand("Tracer_TimeSlider", TimeSliderCommand())
FreeCADGui.addCommand("Tracer_Timeline", TimelineCommand())
FreeCADGui.addCommand("Tracer_Demo", DemoCommand())

TOOLBAR = ["Tracer_Track", "Tracer_TimeSlider", "Tracer_Timeline"]
MENU = list(TOOLBAR)
