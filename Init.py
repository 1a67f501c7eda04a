# FreeCAD runs this file at start-up, in the GUI and in freecadcmd. Tracer needs nothing
# here: its package is imported on demand (`import Tracer`).
