"""The workbench's commands, registered with FreeCADGui on import (InitGui.Initialize imports
this lazily, with the GUI up). Commands read the selection and call Tracer.features; the task
panels and view providers they open live in Tracer.gui.

Imports go one way: commands -> gui -> features -> api -> _core.
"""

import FreeCADGui  # noqa: F401  (the commands below register with it)

from . import clash, curves, share, track

TOOLBAR = [*track.TOOLBAR, *clash.TOOLBAR, "Separator", *curves.TOOLBAR, "Separator", "Tracer_Demo"]
MENU = [*track.MENU, *clash.MENU, "Separator", *curves.MENU, "Separator", *share.MENU, "Separator", "Tracer_Demo"]
