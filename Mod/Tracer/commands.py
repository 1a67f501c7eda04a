"""Workbench commands. Imported lazily by InitGui.Initialize."""

import os

import FreeCAD
import FreeCADGui

ICONS = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "Resources", "icons")


class DemoCommand:
    """Builds and tracks the torus-through-plane demo in a new document."""

    def GetResources(self):
        return {
            "Pixmap": os.path.join(ICONS, "Tracer.svg"),
            "MenuText": "Torus-through-plane demo",
            "ToolTip": "Track the intersection of a moving torus with a plane and add the curves "
                       "of every frame to a new document",
        }

    def IsActive(self):
        return True

    def Activated(self):
        from . import demo
        import tempfile

        out = os.path.join(tempfile.gettempdir(), "TracerDemo")
        try:
            demo.run(out, log=lambda s: FreeCAD.Console.PrintMessage(s + "\n"))
        except Exception as e:  # shown to the user, never a crash
            FreeCAD.Console.PrintError(f"Tracer demo failed: {e}\n")
            from PySide import QtGui

            QtGui.QMessageBox.critical(None, "Tracer", str(e))


FreeCADGui.addCommand("Tracer_Demo", DemoCommand())
TOOLBAR = ["Tracer_Demo"]
MENU = ["Tracer_Demo"]
