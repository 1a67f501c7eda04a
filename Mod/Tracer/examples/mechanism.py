"""Example mechanism: a crank-slider with a guard, 14 parts built by script, for the clash study.

A crank (shaft, filleted arm, filleted counterweight, crank pin and a knob at the arm's end,
all turned by one Rotation about z, one turn over [0, 1]) drives a slider through a
connecting rod (Placements: keyframes of the exact crank-slider kinematics every 5 degrees,
joined by screw motions); the slider (Placements, a translation along x) runs between two
guide rails and strikes a ball bumper at the end of its stroke; a guard post stands just
outside the knob's circle, so that the knob grazes it for 3 degrees of the turn: a contact of
t in [0.3408, 0.3492], shorter than the spacing of 101 frames and between two of them. The
pins sit in the rod's holes with a clearance; the shaft turns in its bearing (coincident
cylinders), the slider slides on its rails (coincident planes) and the crank's pieces move
together: those are permanent contacts, reported once.

    parts = mechanism.build()                  # [(shape, motion, name)], 14 parts
    parts = mechanism.build(copies=10)         # side by side, 10 apart along y
    study = Tracer.ClashStudy(parts); res = study.run(frames=101)
    mechanism.placement(motion, t)             # FreeCAD.Matrix of a motion at time t (checks)

Run it headless (prints the clash table):
    TRACER_RUN=Mod/Tracer/examples/mechanism.py freecadcmd scripts/fcrun.py
"""
import math

import FreeCAD
import Part

import Tracer
from Tracer.api.fields import placement_of

V = FreeCAD.Vector

R = 3.0           # crank radius
L = 9.0           # rod length (pin to pin)
START = 90.0      # crank angle at t = 0 (degrees); one turn over [0, 1]
KEYFRAMES = 72    # keyframes of the rod and the slider (every 5 degrees)
KNOB_RADIUS, KNOB_AT = 0.25, 3.75  # the knob: a ball at the arm's end
GRAZE_HALF = 1.5  # degrees: the knob meets the guard while within 1.5 degrees of its direction
GRAZE_TIME = 0.345
# The graze's exact interval (a ball on an exact rotation against a plane).
GRAZE = (GRAZE_TIME - GRAZE_HALF / 360, GRAZE_TIME + GRAZE_HALF / 360)
SPACING = 10.0    # copies side by side along y


def crank_angle(t):
    return START + 360.0 * t


def slider_x(theta_deg):
    th = math.radians(theta_deg)
    return R * math.cos(th) + math.sqrt(L * L - (R * math.sin(th)) ** 2)


def rod_pose(theta_deg):
    """(crank pin point, rod angle in degrees) at crank angle theta."""
    th = math.radians(theta_deg)
    px, py = R * math.cos(th), R * math.sin(th)
    return V(px, py, 0), math.degrees(math.atan2(-py, slider_x(theta_deg) - px))


def filleted_box(dx, dy, dz, at, radius, edges=None):
    b = Part.makeBox(dx, dy, dz, at)
    chosen = b.Edges if edges is None else [e for e in b.Edges if edges(e)]
    return b.makeFillet(radius, chosen)


def vertical(e):
    d = e.Vertexes[1].Point - e.Vertexes[0].Point
    return abs(d.x) < 1e-9 and abs(d.y) < 1e-9


def _rod_local():
    """The rod along +x from the crank pin (origin) to the slider pin (L, 0), holes with a
    clearance of 0.1 round the pins of radius 0.3."""
    body = Part.makeBox(L, 0.7, 0.6, V(0, -0.35, 1.0))
    for x in (0.0, L):
        body = body.fuse(Part.makeCylinder(0.6, 0.6, V(x, 0, 1.0)))
    for x in (0.0, L):
        body = body.cut(Part.makeCylinder(0.4, 0.6, V(x, 0, 1.0)))
    return body.removeSplitter()


def _placed(shape, placement):
    s = shape.copy()
    s.Placement = placement.multiply(s.Placement)
    return s


def build(copies=1, spacing=SPACING, keyframes=KEYFRAMES):
    """The parts of `copies` mechanisms side by side along y: [(shape, motion, name)]."""
    out = []
    times = [j / keyframes for j in range(keyframes + 1)]
    for c in range(copies):
        off = V(0, c * spacing, 0)
        tag = "" if copies == 1 else f"{c + 1}."

        def add(name, shape, motion):
            shape = shape.copy()
            shape.translate(off)
            out.append((shape, motion, tag + name))

        turn = Tracer.Rotation(off, V(0, 0, 1), 360.0)
        rot = FreeCAD.Rotation(V(0, 0, 1), START)
        crank = lambda s: _placed(s, FreeCAD.Placement(V(), rot))  # noqa: E731  built at angle 0, set to START
        # Static frame: base plate, bearing, rails, guard post, bumper ball.
        add("Base", filleted_box(20, 9, 0.5, V(-5, -4.5, -2.5), 0.2, vertical), Tracer.Static())
        bearing = Part.makeBox(2.4, 2.4, 1.6, V(-1.2, -1.2, -2.0)).cut(Part.makeCylinder(0.5, 3, V(0, 0, -2.5)))
        add("Bearing", bearing, Tracer.Static())
        add("RailLeft", Part.makeBox(8.4, 0.4, 2.7, V(4.6, 0.6, -2.0)), Tracer.Static())
        add("RailRight", Part.makeBox(8.4, 0.4, 2.7, V(4.6, -1.0, -2.0)), Tracer.Static())
        ang = math.radians(crank_angle(GRAZE_TIME))
        d = KNOB_AT * math.cos(math.radians(GRAZE_HALF)) + KNOB_RADIUS  # the guard face's distance
        guard = filleted_box(0.4, 1.0, 2.6, V(d, -0.5, -2.0), 0.1, vertical)
        guard.rotate(V(0, 0, 0), V(0, 0, 1), math.degrees(ang))
        add("Guard", guard, Tracer.Static())
        add("Bumper", Part.makeSphere(0.4, V(R + L + 0.8 + 0.4 - 0.05, 0, 0.1)), Tracer.Static())
        # The crank: one rotation for all its pieces.
        add("Shaft", Part.makeCylinder(0.5, 2.0, V(0, 0, -2.0)), turn)
        add("Arm", crank(filleted_box(4.6, 1.2, 0.6, V(-1.0, -0.6, 0), 0.3, vertical)), turn)
        add("Counterweight", crank(filleted_box(1.4, 1.6, 0.6, V(-2.2, -0.8, 0), 0.2)), turn)
        add("CrankPin", crank(Part.makeCylinder(0.3, 1.4, V(R, 0, 0.6))), turn)
        add("Knob", crank(Part.makeSphere(KNOB_RADIUS, V(KNOB_AT, 0, 0.3))), turn)
        # The rod and the slider: keyframes of the exact kinematics (placements with the
        # copy's offset: the motion carries the shape as added).
        rod_keys, slider_keys = [], []
        for t in times:
            p, beta = rod_pose(crank_angle(t))
            rod_keys.append(FreeCAD.Placement(p + off, FreeCAD.Rotation(V(0, 0, 1), beta)))
            slider_keys.append(FreeCAD.Placement(V(slider_x(crank_angle(t)), 0, 0) + off, FreeCAD.Rotation()))
        rod = _placed(_rod_local(), rod_keys[0])
        out.append((rod, Tracer.Placements(times, rod_keys), tag + "Rod"))
        x0 = slider_x(crank_angle(0))
        # The slider: its top edges across the rails filleted (its sides stay on the rails).
        slider = filleted_box(1.6, 1.2, 1.2, V(-0.8, -0.6, -0.5), 0.15,
                              lambda e: all(abs(v.Point.z - 0.7) < 1e-9 for v in e.Vertexes)
                              and abs(e.Vertexes[0].Point.x - e.Vertexes[1].Point.x) < 1e-9)
        slider.translate(V(x0, 0, 0) + off)
        pin = Part.makeCylinder(0.3, 1.3, V(x0, 0, 0.7) + off)
        slide = Tracer.Placements(times, slider_keys)
        out.append((slider, slide, tag + "Slider"))
        out.append((pin, slide, tag + "SliderPin"))
    return out


def placement(motion, t, t0=0.0, t1=1.0):
    """The FreeCAD.Matrix that carries a part as given to its place at time t under `motion`
    (Static, Translation, Rotation, Screw, Placements): the core's own motion, for checks."""
    return placement_of(motion, t0, t1)(t).toMatrix()


def at(shape, motion, t):
    """A copy of `shape` placed at time t."""
    s = shape.copy()
    s.transformShape(placement(motion, t))
    return s


def sampled_check(parts, times, progress=None):
    """The sampled approach of digital mock-up tools: at each time, every pair of parts whose
    bounding boxes meet (Part's BoundBox at that time) checked by `shapeA.section(shapeB)`
    (their surfaces meet where the section has an edge or a vertex). Returns {(i, j): [times
    of contact]} over the pairs that touch at one of `times`, i < j."""
    hits = {}
    n = len(parts)
    for k, t in enumerate(times):
        placed = [at(s, m, t) for s, m, *_ in parts]
        boxes = [p.BoundBox for p in placed]
        for i in range(n):
            for j in range(i + 1, n):
                if not boxes[i].intersect(boxes[j]):
                    continue
                sec = placed[i].section(placed[j])
                if sec.Edges or sec.Vertexes:
                    hits.setdefault((i, j), []).append(t)
        if progress:
            progress(k + 1, len(times), t)
    return hits


def make_document(doc=None, copies=1):
    """The parts as Part::Feature objects of `doc` (a new document if None): [(object, motion)]."""
    doc = doc or FreeCAD.newDocument("Mechanism")
    out = []
    for shape, motion, name in build(copies):
        obj = doc.addObject("Part::Feature", name.replace(".", "_"))
        obj.Label = name
        obj.Shape = shape
        out.append((obj, motion))
    doc.recompute()
    return doc, out


if __name__ == "__main__":
    import time

    parts = build()
    t = time.time()
    res = Tracer.ClashStudy(parts).run(frames=101)
    print(f"{len(parts)} parts, {time.time() - t:.2f} s: {res}")
    for row in res.clashes:
        kind = f" permanent ({row.reason})" if row.permanent else ""
        iv = ", ".join(f"[{b:.6f}, {e:.6f}]" for b, e in row.intervals)
        print(f"{row.names[0]:>14} / {row.names[1]:<14} first {row.first_contact:.6f}: {iv}{kind}")
    print(res.stats)
