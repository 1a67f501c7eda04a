"""The cases of issue 13's table (and issue 12's real faces), as (face A, tool) pairs for the
Python API benchmarks (bench/faces_vs_intss.py) and for profiling one case at a time.

Every case: face A static, the tool translating by a constant velocity over t in [0, 1] (the
demo's torus/plane: the torus moves and the plane stays). Built from Part constructions only
(no Tracer), deterministic (fixed seeds). The sphere of the real-face cases follows issue 12's
construction (tests/fuzz/tools.sweeping_tool, reference=True): radius 0.25 L of face A's box
diagonal L, from c + (L + r) d, d = (-1, -0.3, 0.2) normalised, moving by 2 (c - start).
"""

import math
import os
import random
import sys

import FreeCAD
import Part

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests"))
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests", "freecad"))

from fuzz import tools  # noqa: E402
from fuzz.families import box_of  # noqa: E402

import test_issue_cases as issue12  # noqa: E402  (the issue's real faces, built as its tests build them)

V = FreeCAD.Vector


class Case:
    """face_a static; the tool face moves by `velocity` (absolute time) unless `moving_a`, when
    face A moves by it and the tool stays (the demo)."""

    def __init__(self, name, face_a, tool_face, velocity, moving_a=False, describe=""):
        self.name = name
        self.face_a = face_a
        self.tool_face = tool_face
        self.velocity = velocity
        self.moving_a = moving_a
        self.describe = describe

    def fields(self):
        import Tracer

        if self.moving_a:
            return Tracer.Translation(self.velocity), Tracer.Static()
        return Tracer.Static(), Tracer.Translation(self.velocity)

    def frame_faces(self, t):
        """(face A, tool face) at time t, as frozen faces for face.section."""
        if self.moving_a:
            return self.face_a.translated(self.velocity * t), self.tool_face
        return self.face_a, self.tool_face.translated(self.velocity * t)

    def frame_surfaces(self, t):
        """(surface A, tool surface) at time t, for Surface.intersectSS (GeomAPI_IntSS)."""
        a, b = self.face_a.Surface.copy(), self.tool_face.Surface.copy()
        if self.moving_a:
            a.translate(self.velocity * t)
        else:
            b.translate(self.velocity * t)
        return a, b


def bumpy_torus(poles, seed=13):
    """A doubly periodic bicubic B-spline torus (R 2, r 0.8), poles x poles, each pole's tube
    radius bumped by up to 10%."""
    rng = random.Random(seed)
    R, r = 2.0, 0.8
    rows = []
    for i in range(poles):
        a = 2 * math.pi * i / poles
        row = []
        for j in range(poles):
            b = 2 * math.pi * j / poles
            rr = r * (1 + rng.uniform(-0.1, 0.1))
            row.append(V((R + rr * math.cos(b)) * math.cos(a), (R + rr * math.cos(b)) * math.sin(a), rr * math.sin(b)))
        rows.append(row)
    knots = [float(k) for k in range(poles + 1)]
    s = Part.BSplineSurface()
    s.buildFromPolesMultsKnots(rows, [1] * (poles + 1), [1] * (poles + 1), knots, knots, True, True, 3, 3)
    return s.toShape()


def bumpy_torus_case(poles):
    """The sphere (r 0.7) passes through the torus's tube twice: from (-4.5, 0.3, 0.15) to
    (4.5, 0.3, 0.15) over [0, 1]."""
    sphere = Part.makeSphere(0.7, V(-4.5, 0.3, 0.15)).Faces[0]
    return Case(f"bumpy torus {poles}x{poles}", bumpy_torus(poles), sphere, V(9, 0, 0),
                describe=f"bicubic periodic torus {poles}x{poles} poles, sphere r 0.7 through it")


def demo_case():
    torus = Part.makeTorus(2, 0.7, V(0, 0, 2), V(0, -0.5, math.sqrt(3) / 2)).Faces[0]
    plane = Part.makePlane(8, 8, V(-4, -4, 0)).Faces[0]
    return Case("demo torus/plane", torus, plane, V(0, 0, -4), moving_a=True,
                describe="the demo: torus moved by (0, 0, -4) through the plane z = 0")


def sphere_through(face, name, describe, seed=None):
    c, L = box_of(face)
    tool = tools.sweeping_tool("sphere", random.Random(seed or name), c, L, reference=True)
    return Case(name, face, tool.face, V(*tool.v), describe=describe)


def random_sheet(n, m, seed, height=0.7):
    """A random open uniform bicubic sheet on the grid (i, j), heights in [-height, height]."""
    rng = random.Random(seed)
    poles = [[V(i, j, rng.uniform(-height, height)) for j in range(m)] for i in range(n)]
    s = Part.BSplineSurface()
    s.buildFromPolesMultsKnots(poles, [4] + [1] * (n - 4) + [4], [4] + [1] * (m - 4) + [4],
                               list(range(n - 2)), list(range(m - 2)), False, False, 3, 3)
    return s.toShape().Faces[0]


def offset_face():
    """makeOffsetShape(0.15) of a B-spline face interpolating 6 x 6 points."""
    rng = random.Random(6)
    pts = [[V(i, j, 0.5 * math.sin(0.9 * i) * math.cos(0.7 * j) + rng.uniform(-0.1, 0.1)) for j in range(6)]
           for i in range(6)]
    s = Part.BSplineSurface()
    s.interpolate(pts)
    return s.toShape().makeOffsetShape(0.15, 1e-7).Faces[0]


def fillet_face():
    """The first quarter-cylinder fillet face of issue 12's filleted box."""
    return issue12.fillet_faces()[0]


def cone_apex_case():
    cone = Part.makeCone(0, 1, 2).Faces[0]
    c, L = box_of(cone)
    # The sphere passes over the apex (0, 0, 0) itself (issue 12's case).
    tool = tools.sweeping_tool("sphere", random.Random("apex"), (0, 0, 0), L, reference=True)
    return Case("cone with apex", cone, tool.face, V(*tool.v), describe="Part.makeCone(0, 1, 2), sphere over the apex")


def sheet_plane_case(seed):
    """Issue 12's random open bicubic sheets (5-8 poles a side) with a large tilted plane."""
    face = issue12.random_sheet(seed)
    n, m = face.Surface.NbUPoles, face.Surface.NbVPoles
    c, L = box_of(face)
    plane = tools.sweeping_tool("plane", random.Random(f"sheet{seed}"), c, L)
    return Case(f"sheet {seed} ({n}x{m}) / plane", face, plane.face, V(*plane.v),
                describe=f"issue 12's random sheet {seed}, {n}x{m} poles, a tilted plane sweeping it")


def all_cases():
    """(name, builder) in the table's order; builders are called lazily."""
    cases = [(f"bumpy torus {n}x{n}", lambda n=n: bumpy_torus_case(n)) for n in (8, 16, 32)]
    cases += [
        ("demo torus/plane", demo_case),
        ("sheet 7x7 / sphere", lambda: sphere_through(random_sheet(7, 7, 7), "sheet 7x7 / sphere",
                                                       "random open bicubic sheet 7x7 poles")),
        ("offset 6x6 / sphere", lambda: sphere_through(offset_face(), "offset 6x6 / sphere",
                                                        "makeOffsetShape(0.15) of an interpolated 6x6 B-spline")),
        ("loft tube / sphere", lambda: sphere_through(issue12.loft_tube(), "loft tube / sphere",
                                                       "makeLoft of 3 sections")),
        ("revolution / sphere", lambda: sphere_through(issue12.revolved_profile(), "revolution / sphere",
                                                        "B-spline profile revolved 360 deg")),
        ("pipe shell / sphere", lambda: sphere_through(issue12.swept_circle(), "pipe shell / sphere",
                                                        "circle swept along a B-spline (MakePipeShell)")),
        ("fillet face / sphere", lambda: sphere_through(fillet_face(), "fillet face / sphere",
                                                         "quarter cylinder of makeBox(4,3,2).makeFillet(0.6)")),
        ("cone with apex / sphere", cone_apex_case),
    ]
    cases += [(f"sheet {s} / plane", lambda s=s: sheet_plane_case(s)) for s in range(7)]
    return cases


def export(directory):
    """Writes every case's faces as BREP files (for bench/profile_case) and a list of the
    command lines."""
    os.makedirs(directory, exist_ok=True)
    lines = []
    for name, build in all_cases():
        c = build()
        stem = os.path.join(directory, "".join(ch if ch.isalnum() else "_" for ch in name))
        c.face_a.exportBrep(stem + "_a.brep")
        c.tool_face.exportBrep(stem + "_b.brep")
        v = c.velocity
        lines.append(f"{name}\t{stem}_a.brep {stem}_b.brep {v.x!r} {v.y!r} {v.z!r} {int(c.moving_a)}")
    with open(os.path.join(directory, "cases.txt"), "w") as f:
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__" and os.environ.get("TRACER_BENCH_EXPORT"):
    export(os.environ["TRACER_BENCH_EXPORT"])
