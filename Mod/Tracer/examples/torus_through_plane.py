"""Example macro: a torus moving down through a plane, tracked by Tracer.

Run it from FreeCAD's macro menu or headless:
    TRACER_RUN=Mod/Tracer/examples/torus_through_plane.py freecadcmd scripts/fcrun.py
It writes TracerDemo.FCStd (the scenario and the curves of every frame), TracerDemo.json and
TracerDemo_timeline.png into $TRACER_DEMO_OUT, or ~/TracerDemo.
"""
import os

import Tracer.demo

out = os.environ.get("TRACER_DEMO_OUT") or os.path.join(os.path.expanduser("~"), "TracerDemo")
Tracer.demo.run(out)
