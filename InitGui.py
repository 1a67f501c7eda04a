# FreeCAD runs this file when the GUI starts: it registers the Tracer workbench. Everything
# heavy (the C++ core, the commands) is imported lazily, in Initialize.
import os

import FreeCAD
import FreeCADGui


class TracerWorkbench(FreeCADGui.Workbench):
    MenuText = "Tracer"
    ToolTip = "Track intersection curves of deforming surfaces, and trace curves on surfaces"

    def __init__(self):
        import Tracer  # noqa: F401  (the package sits in this Mod folder)

        here = os.path.dirname(os.path.dirname(os.path.abspath(Tracer.__file__)))
        self.__class__.Icon = os.path.join(here, "Resources", "icons", "Tracer.svg")

    def Initialize(self):
        from Tracer import commands

        self.appendToolbar("Tracer", commands.TOOLBAR)
        self.appendMenu("Tracer", commands.MENU)

    def Activated(self):
        pass

    def Deactivated(self):
        pass

    def GetClassName(self):
        return "Gui::PythonWorkbench"


FreeCADGui.addWorkbench(TracerWorkbench())


def _add_preferences_page():
    """Edit -> Preferences -> Tracer, available before the workbench is first activated."""
    try:
        from Tracer.gui import preferences_page

        preferences_page.register()
    except Exception as e:  # never break FreeCAD's start-up
        FreeCAD.Console.PrintWarning(f"Tracer: no preferences page: {e}\n")


_add_preferences_page()
