"""Scenario families: a scenario (face A, tool B, fields, times) from (family, seed, profile).

Conventions:
- `make_scenario(family, seed, profile)` is deterministic: everything is drawn from
  random.Random(f"{family}:{seed}") in a fixed order, so (family, seed, profile) reproduces a
  scenario exactly (the profile only sets frame counts and grid sizes, not the geometry).
- Face A is the face under test. It is static, except in the 'move_a' time variant, where A
  is translated by -v and the tool is static at its t = 0 place (the same relative motion).
- Face B is the tool (tools.py): an analytic face with an exact signed distance f(P, t).
- Times: `times` are the frame times, from t0 towards t1 (t0 > t1 runs backwards);
  `event_times` are exactly computable event times of the scenario (empty when unknown);
  `event_frames` the frame times that are exactly event times.
- Profiles: 'full' (41 frames, the issue's reference) and 'ci' (21 frames, coarser grids).
"""

import math
import random

import numpy as np

from . import faces
from . import tools
from .tools import unit

PROFILES = {
    "full": {"frames": 41, "grid_nodes": 40000},
    "ci": {"frames": 21, "grid_nodes": 16000},
}
TOLERANCE = 1e-7
# Every family is tracked at this tolerance. (The growing sphere was tracked at 1e-5 while its
# NormalOffset field was a fit; it is exact on spheres, cylinders and planes now.)


class Scenario:
    """One differential test case; see the module docstring for the conventions."""

    def __init__(self, family, seed, profile):
        self.family = family
        self.seed = seed
        self.profile = profile
        self.face_a = None
        self.face_info = {}
        self.tool = None
        self.tool_frozen = False  # 'move_a': the tool stays at its t = 0 place
        self.a_velocity = np.zeros(3)
        self.t0, self.t1 = 0.0, 1.0
        self.times = []
        self.event_times = []
        self.event_frames = []
        self.variant = "forward"
        self.tolerance = TOLERANCE
        self.grid_nodes = PROFILES[profile]["grid_nodes"]
        self.options = {}

    @property
    def name(self):
        """Readable, identifier-safe: family, tool kind, motion and time variant, seed."""
        parts = [self.family, self.tool.kind]
        if self.tool.motion in ("normal_offset", "morph", "rotation", "screw"):
            parts.append({"normal_offset": "grow", "morph": "morph", "rotation": "turn", "screw": "screw"}[self.tool.motion])
        if self.variant != "forward":
            parts.append(self.variant)
        return "_".join(parts) + f"_seed{self.seed}"

    def fields(self):
        """(fieldA, fieldB) for Tracer.Tracker."""
        import FreeCAD
        import Tracer

        if self.tool_frozen:
            a = Tracer.Translation(FreeCAD.Vector(*self.a_velocity))
            return a, Tracer.Static()
        return Tracer.Static(), self.tool.field

    def tool_f(self, P, t):
        """The tool's signed distance at time t (at its t = 0 place when frozen)."""
        return self.tool.f(P, 0.0 if self.tool_frozen else t)

    def a_offset(self, t):
        """Face A's translation at time t (zero unless A moves)."""
        return t * self.a_velocity

    def describe(self):
        return {"family": self.family, "seed": self.seed, "profile": self.profile, "name": self.name,
                "variant": self.variant, "t0": self.t0, "t1": self.t1, "frames": len(self.times),
                "tolerance": self.tolerance, "face": self.face_info, "tool": self.tool.describe(),
                "a_velocity": self.a_velocity.tolist(), "event_times": self.event_times,
                "event_frames": self.event_frames}


def box_of(face):
    bb = face.BoundBox
    return np.array([bb.Center.x, bb.Center.y, bb.Center.z]), bb.DiagonalLength


def _even(t0, t1, n):
    return [t0 + (t1 - t0) * k / (n - 1) for k in range(n)]


def _time_variant(sc, rng, frames, allow=("forward", "reverse", "window", "move_a")):
    """Sets t0, t1, times and the variant: forward [0, 1]; reverse [1, 0]; window (a random
    sub-interval with curves at its start, so seeding has work); move_a (A moves by -v, the
    tool stays: translation tools only)."""
    weights = {"forward": 0.55, "reverse": 0.15, "window": 0.18, "move_a": 0.12}
    if sc.tool.motion != "translation":
        allow = tuple(a for a in allow if a != "move_a")
    choices = [a for a in allow]
    w = [weights[a] for a in choices]
    variant = rng.choices(choices, w)[0]
    sc.variant = variant
    if variant == "reverse":
        sc.t0, sc.t1 = 1.0, 0.0
    elif variant == "window":
        sc.t0, sc.t1 = rng.uniform(0.25, 0.45), rng.uniform(0.55, 0.75)
        if rng.random() < 0.3:
            sc.t0, sc.t1 = sc.t1, sc.t0
    elif variant == "move_a":
        sc.tool_frozen = True
        sc.a_velocity = -np.asarray(sc.tool.v, float)
        sc.tool.field = None
    sc.times = _even(sc.t0, sc.t1, frames)


# ---------------------------------------------------------------- face families


def _sheet(kind):
    return lambda rng: faces.bspline_sheet(rng, kind)


def _analytic(kind):
    return lambda rng: faces.analytic(rng, kind)


def _solid(kind):
    return lambda rng: faces.solid_face(rng, kind)


def _box_face(rng):
    import Part

    box = Part.makeBox(rng.uniform(2, 5), rng.uniform(2, 4), rng.uniform(1, 3))
    i = rng.randrange(6)
    return faces._place(box.Faces[i].copy(), rng), {"box_face": i}


FACE_FAMILIES = {
    "bicubic_sheet": _sheet("bicubic"),
    "bspline_sheet": _sheet("bspline"),
    "rational_sheet": _sheet("rational"),
    "bumpy_torus": faces.bumpy_torus,
    "sphere_poles": _analytic("sphere_poles"),
    "cylinder_seam": _analytic("cylinder_seam"),
    "torus_seams": _analytic("torus_seams"),
    "cone_apex": _analytic("cone_apex"),
    "fillet_face": _solid("fillet"),
    "chamfer_face": _solid("chamfer"),
    "loft_face": _solid("loft"),
    "revolution_face": _solid("revolution"),
    "sweep_face": _solid("sweep"),
    "drilled_box_face": _solid("drilled_box"),
    "body_face": _solid("body"),
}
TRAP_FAMILIES = ("sphere_poles", "cylinder_seam", "torus_seams", "cone_apex")

# Faces for the motion families (growing, morphing, reversed tools).
POOL = {
    "bspline_sheet": _sheet("bspline"),
    "rational_sheet": _sheet("rational"),
    "fillet_face": _solid("fillet"),
    "box_face": _box_face,
    "revolution_face": _solid("revolution"),
    "drilled_box_face": _solid("drilled_box"),
    "sphere": lambda rng: faces.analytic(rng, "sphere_poles"),
}


def _face_family(family, seed, profile):
    rng = random.Random(f"{family}:{seed}")
    sc = Scenario(family, seed, profile)
    sc.face_a, sc.face_info = FACE_FAMILIES[family](rng)
    c, L = box_of(sc.face_a)
    kind = tools.TOOL_KINDS[seed % 4] if rng.random() < 0.5 else rng.choice(tools.TOOL_KINDS)
    if family in TRAP_FAMILIES:
        # The tool sweeps over the trap point (a pole, a seam point, the apex).
        q = np.array(sc.face_info["trap"])
        reach = max(np.linalg.norm(q - c) + 0.5 * L, 0.5 * L)
        sc.tool = tools.sweeping_tool(kind, rng, q, L, reach=reach, offset_scale=0.5)
    else:
        reference = seed % 8 == 0 and kind == "sphere"
        sc.tool = tools.sweeping_tool(kind, rng, c, L, reference=reference)
    _time_variant(sc, rng, PROFILES[profile]["frames"])
    return sc


def _motion_family(family, seed, profile):
    rng = random.Random(f"{family}:{seed}")
    sc = Scenario(family, seed, profile)
    pool = sorted(POOL)
    which = pool[seed % len(pool)] if rng.random() < 0.5 else rng.choice(pool)
    sc.face_a, sc.face_info = POOL[which](rng)
    sc.face_info = dict(sc.face_info, pool=which)
    c, L = box_of(sc.face_a)
    frames = PROFILES[profile]["frames"]
    if family == "growing_sphere":
        sc.tool = tools.growing_sphere(rng, sc.face_a, L)
        _time_variant(sc, rng, frames, allow=("forward", "reverse", "window"))
    elif family == "morph_tool":
        sc.tool = tools.morphing_tool(rng, c, L)
        _time_variant(sc, rng, frames, allow=("forward", "reverse", "window"))
    elif family == "rigid_tool":
        sc.tool, reach = tools.rigid_tool(rng, c, L)
        _time_variant(sc, rng, frames, allow=("forward", "reverse", "window"))
        sc.tool.set_run(sc.t0, sc.t1, reach)
    elif family == "reverse_time":
        sc.tool = tools.sweeping_tool(rng.choice(tools.TOOL_KINDS), rng, c, L)
        sc.variant = "reverse"
        sc.t0, sc.t1 = 1.0, 0.0
        sc.times = _even(1.0, 0.0, frames)
    else:
        raise ValueError(family)
    return sc


# ---------------------------------------------------------------- exact events


class _Frame:
    """A random rigid placement: maps local points and directions to the model."""

    def __init__(self, rng):
        self.R = _rotation(unit([rng.uniform(-1, 1) for _ in range(3)]), rng.uniform(0, 2 * math.pi))
        self.o = np.array([rng.uniform(-2, 2) for _ in range(3)])

    def p(self, x):
        return self.R @ np.asarray(x, float) + self.o

    def d(self, x):
        return self.R @ np.asarray(x, float)


def _rotation(axis, angle):
    x, y, z = axis
    c, s = math.cos(angle), math.sin(angle)
    C = 1 - c
    return np.array([[c + x * x * C, x * y * C - z * s, x * z * C + y * s],
                     [y * x * C + z * s, c + y * y * C, y * z * C - x * s],
                     [z * x * C - y * s, z * y * C + x * s, c + z * z * C]])


def _exact_setup(rng):
    """An analytic pair with exactly known event times on [0, 1]: (face A, info, tool,
    [(time, kind)]). Setups: two spheres (external and internal tangencies), a tilted torus
    and a plane moving along z (the torus's four critical heights), a rectangle and a sphere
    sliding across it (the circle of section meets the edges)."""
    import Part

    fr = _Frame(rng)
    setup = rng.choice(["spheres", "torus_plane", "rectangle_sphere"])
    if setup == "spheres":
        R = rng.uniform(1.0, 2.5)
        r = rng.uniform(0.3, 0.8) * R
        axis = unit([rng.uniform(-1, 1) for _ in range(3)])
        face = Part.makeSphere(R, tools.vec(fr.p((0, 0, 0))), tools.vec(fr.d(axis))).Faces[0]
        w = unit([rng.uniform(-1, 1) for _ in range(3)])
        a = tools.perpendicular(w, rng) * rng.uniform(0.0, 0.9) * (R + r)
        speed = 2.4 * (R + r)
        # centre c(t) = a + (t - 0.5) speed w (local): |c - 0| = rho at t = 0.5 +- sqrt(rho^2 - |a|^2) / speed
        events = []
        for rho, first, second in ((R + r, "create", "annihilate"), (R - r, "annihilate", "create")):
            h2 = rho * rho - float(np.dot(a, a))
            if h2 > 0:
                h = math.sqrt(h2) / speed
                events += [(0.5 - h, first), (0.5 + h, second)]
        tool = tools.Sphere(fr.p(a - 0.5 * speed * w), r, fr.d(unit([rng.uniform(-1, 1) for _ in range(3)])),
                            velocity=fr.d(speed * w))
        info = {"setup": setup, "R": R, "r": r, "offset": float(np.linalg.norm(a))}
    elif setup == "torus_plane":
        R = rng.uniform(1.5, 3.0)
        r = rng.uniform(0.2, 0.45) * R
        # tilt so that R sin(theta) > r + 0.1 (four distinct critical heights)
        smin = min(0.95, (r + 0.1) / R)
        st = rng.uniform(smin, 0.97)
        theta = math.asin(st)
        axis = np.array([0.0, -math.sin(theta), math.cos(theta)])
        face = Part.makeTorus(R, r, tools.vec(fr.p((0, 0, 0))), tools.vec(fr.d(axis))).Faces[0]
        H = R * st + r + 0.2
        # plane z = H - 2 H t (local): it meets height h at t = (H - h) / (2 H)
        heights = [(R * st + r, "create"), (R * st - r, "split"), (-(R * st - r), "merge"), (-(R * st + r), "annihilate")]
        events = [((H - h) / (2 * H), k) for h, k in heights]
        tool = tools.Plane(fr.p((0, 0, H)), fr.d((0, 0, 1)), 6 * (R + r), velocity=fr.d((0, 0, -2 * H)))
        info = {"setup": setup, "R": R, "r": r, "sin_tilt": st}
    else:
        wx, wy = rng.uniform(3, 5), rng.uniform(2, 4)
        r = rng.uniform(0.3, 0.45) * min(wx, wy)
        h = rng.uniform(-0.7, 0.7) * r
        rho = math.sqrt(r * r - h * h)
        y = rng.uniform(rho + 0.1 * wy, wy - rho - 0.1 * wy) if wy - 2 * rho > 0.2 * wy else 0.5 * wy
        plate = Part.makePlane(wx, wy)
        plate.Placement = _placement(fr)
        face = plate
        x0, x1 = -rho - 0.5, wx + rho + 0.5
        # centre x(t) = x0 + t (x1 - x0)
        xs = [(-rho, "boundary_create"), (rho, "segment_closes"), (wx - rho, "loop_opens"), (wx + rho, "boundary_annihilate")]
        if 2 * rho >= wx or 2 * rho >= wy or abs(y - 0.5 * wy) + rho >= 0.5 * wy:
            xs = []
        events = [((x - x0) / (x1 - x0), k) for x, k in xs]
        tool = tools.Sphere(fr.p((x0, y, h)), r, fr.d(unit([rng.uniform(-1, 1) for _ in range(3)])),
                            velocity=fr.d((x1 - x0, 0, 0)))
        info = {"setup": setup, "wx": wx, "wy": wy, "r": r, "h": h, "y": y}
    events = [(t, k) for t, k in events if 1e-3 < t < 1 - 1e-3]
    return face, info, tool, sorted(events)


def _placement(fr):
    import FreeCAD

    R = fr.R
    m = FreeCAD.Matrix(R[0, 0], R[0, 1], R[0, 2], fr.o[0], R[1, 0], R[1, 1], R[1, 2], fr.o[1],
                       R[2, 0], R[2, 1], R[2, 2], fr.o[2], 0, 0, 0, 1)
    return FreeCAD.Placement(m)


def _exact_family(family, seed, profile):
    rng = random.Random(f"{family}:{seed}")
    sc = Scenario(family, seed, profile)
    for _ in range(20):
        face, info, tool, events = _exact_setup(rng)
        if events:
            break
    sc.face_a, sc.face_info, sc.tool = face, info, tool
    frames = PROFILES[profile]["frames"]
    if family == "event_frame":
        backwards = rng.random() < 0.3
        sc.t0, sc.t1 = (1.0, 0.0) if backwards else (0.0, 1.0)
        sc.variant = "reverse" if backwards else "forward"
        ts = set(_even(0.0, 1.0, frames)) | {t for t, _ in events}
        sc.times = sorted(ts, reverse=backwards)
        sc.event_times = [t for t, _ in events]
        sc.event_frames = list(sc.event_times)
    elif family == "tangent_t0":
        te, kind = rng.choice(events)
        # Start exactly at the tangency, going the way the contact opens up curves when
        # possible (forward from a creation, backwards from an annihilation).
        backwards = kind in ("annihilate", "boundary_annihilate", "merge") if rng.random() < 0.8 else rng.random() < 0.5
        span = 0.3
        sc.t0, sc.t1 = (te, max(0.0, te - span)) if backwards else (te, min(1.0, te + span))
        sc.variant = "reverse" if backwards else "forward"
        sc.times = _even(sc.t0, sc.t1, frames)
        sc.event_times = [t for t, _ in events if min(sc.t0, sc.t1) <= t <= max(sc.t0, sc.t1)]
        sc.event_frames = [sc.t0]
    else:
        raise ValueError(family)
    sc.face_info = dict(sc.face_info, events=[[t, k] for t, k in events])
    return sc


def _pole_plane_family(family, seed, profile):
    """A sphere (Part.makeSphere) or a revolved face closed on its axis (a B-spline profile
    meeting the axis at right angles: a tangent plane at both poles), in FreeCAD's default
    orientation (axis z; one in five turned, with the plane turned alike), against a plane
    normal to the axis moving along it (with some slide): the plane touches the poles at exact
    times, which are frames of the run."""
    import FreeCAD
    import Part

    rng = random.Random(f"{family}:{seed}")
    sc = Scenario(family, seed, profile)
    axis = np.array([0.0, 0.0, 1.0]) if rng.random() < 0.8 else unit([rng.uniform(-1, 1) for _ in range(3)])
    centre = np.array([rng.uniform(-2, 2) for _ in range(3)])
    rot = FreeCAD.Rotation(FreeCAD.Vector(0, 0, 1), tools.vec(axis))
    if rng.random() < 0.5:
        R = rng.uniform(0.8, 2.5)
        face = Part.makeSphere(R, tools.vec(centre), tools.vec(axis)).Faces[0]
        poles = [-R, R]
        sc.face_info = {"kind": "sphere", "R": R}
    else:
        n = rng.randint(2, 4)
        z0, z1 = -rng.uniform(0.8, 2.0), rng.uniform(0.8, 2.0)
        pts = [FreeCAD.Vector(rng.uniform(0.6, 1.8), 0, z0 + (z1 - z0) * (k + 1) / (n + 1)) for k in range(n)]
        curve = Part.BSplineCurve()
        curve.interpolate([FreeCAD.Vector(0, 0, z0)] + pts + [FreeCAD.Vector(0, 0, z1)],
                          InitialTangent=FreeCAD.Vector(1, 0, 0), FinalTangent=FreeCAD.Vector(-1, 0, 0))
        face = Part.Edge(curve).revolve(FreeCAD.Vector(0, 0, 0), FreeCAD.Vector(0, 0, 1), 360).Faces[0]
        face.Placement = FreeCAD.Placement(tools.vec(centre), rot)
        poles = [z0, z1]
        sc.face_info = {"kind": "revolution", "profile": [[p.x, p.z] for p in pts], "z": [z0, z1]}
    sc.face_info["axis"] = axis.tolist()
    lo, hi = min(poles), max(poles)
    margin = rng.uniform(0.2, 0.6)
    down = rng.random() < 0.5
    h0, h1 = (hi + margin, lo - margin) if down else (lo - margin, hi + margin)
    if rng.random() < 0.3:  # only past one pole
        h1 = 0.5 * (lo + hi) + rng.uniform(-0.2, 0.2) * (hi - lo)
    slide = tools.perpendicular(axis, rng) * rng.uniform(0, 0.5) * (hi - lo)
    size = 6 * (hi - lo) + 8
    v = (h1 - h0) * axis + slide
    sc.tool = tools.Plane(centre + h0 * axis, axis, size, velocity=v)
    frames = PROFILES[profile]["frames"]
    backwards = rng.random() < 0.3
    sc.t0, sc.t1 = (1.0, 0.0) if backwards else (0.0, 1.0)
    sc.variant = "reverse" if backwards else "forward"
    events = [(p - h0) / (h1 - h0) for p in poles]
    events = sorted(t for t in events if 1e-3 < t < 1 - 1e-3)
    sc.times = sorted(set(_even(0.0, 1.0, frames)) | set(events), reverse=backwards)
    sc.event_times = list(events)
    sc.event_frames = list(events)
    sc.face_a = face
    sc.face_info["events"] = [[t, "pole"] for t in events]
    return sc


FAMILIES = list(FACE_FAMILIES) + ["growing_sphere", "morph_tool", "rigid_tool", "reverse_time", "event_frame",
                                  "tangent_t0", "pole_plane"]


def make_scenario(family, seed, profile="full"):
    """The scenario (family, seed) at the given profile ('full' or 'ci')."""
    if profile not in PROFILES:
        raise ValueError(f"unknown profile {profile!r}; known: {', '.join(PROFILES)}")
    if family in FACE_FAMILIES:
        return _face_family(family, seed, profile)
    if family in ("growing_sphere", "morph_tool", "rigid_tool", "reverse_time"):
        return _motion_family(family, seed, profile)
    if family in ("event_frame", "tangent_t0"):
        return _exact_family(family, seed, profile)
    if family == "pole_plane":
        return _pole_plane_family(family, seed, profile)
    raise ValueError(f"unknown family {family!r}; known: {', '.join(FAMILIES)}")
