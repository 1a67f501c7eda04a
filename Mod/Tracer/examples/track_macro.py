"""Example macro: a parametric Track in a document, as the workbench's Track command makes it.

Builds a tilted torus and a plane, tracks their intersection as the torus sinks through the
plane, and prints the frames and events. Run it from FreeCAD's macro menu, or headless:
    TRACER_RUN=Mod/Tracer/examples/track_macro.py freecadcmd scripts/fcrun.py
"""
import FreeCAD
import Part

import Tracer

doc = FreeCAD.newDocument("TrackMacro")
torus = doc.addObject("Part::Feature", "Torus")
torus.Shape = Part.makeTorus(2, 0.7, FreeCAD.Vector(0, 0, 2), FreeCAD.Vector(0, -0.5, 0.8660254037844386))
plane = doc.addObject("Part::Feature", "Plane")
plane.Shape = Part.makePlane(8, 8, FreeCAD.Vector(-4, -4, 0))

track = Tracer.makeTrack(doc, faces=[(torus, "Face1"), (plane, "Face1")],
                         fields=[Tracer.Translation(FreeCAD.Vector(0, 0, -4)), Tracer.Static()],
                         t0=0.0, t1=1.0, frames=21, tolerance=1e-7)
for sketch in track.Frames:
    print(f"{sketch.Label}: {len(sketch.Geometry)} loops ({sketch.TracerSpace})")
for e in Tracer.events_of(track):
    print(f"{e['kind']:<11} t={e['time']:.9f} at {e['point']}")
track.Time = 0.5  # the curves at exactly t = 0.5, evolved on demand, become the Track's shape
print("at t=0.5:", len(track.Shape.Edges), "loops")
