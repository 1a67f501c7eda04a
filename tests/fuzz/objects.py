"""Object families of the fuzz harness: two solids, each scenario from (family, seed, profile).

Conventions:
- `make_object_scenario(family, seed, profile)` is deterministic: everything is drawn from
  random.Random(f"{family}:{seed}") in a fixed order (the profile sets frame counts and grid
  spacing only, never the geometry).
- Solid A is built by Part operations (builders A_BUILDERS: filleted or chamfered boxes, drilled
  plates, fused blocks with removeSplitter, revolved profiles closed on their axis, lofts,
  pads with fillets); tool B is a sphere (default orientation or turned), a pin (a cylinder
  with its end discs), a torus, a rounded box or a cone (B_BUILDERS). FreeCAD primitives are
  often left in their default orientation: that is what users do (a sphere's poles on z, a
  plate's faces horizontal).
- Each shape moves by a rigid Motion (below): Static, Translation (X = x + t v, absolute time),
  Rotation and Screw (uniform over [t0, t1], the shape as given at t0) about axes beside A,
  keyframed Placements (the screw between keyframes: FreeCAD's Placement.sclerp; the shape as
  given at placements[0]). `Motion.rigid(t)` is (R, o): the shape as given maps to R x + o at
  time t; written from the construction parameters only, never from Tracer.
- Times: `times` from t0 towards t1 (t0 > t1 runs backwards); `event_times` are exactly
  computable tangencies (a translated sphere touching a plane face of A inside the face);
  `event_frames` the frame times that are such events, or the truth's bisected first contact.
"""

import math
import random

import numpy as np

from .families import _rotation
from .tools import unit, vec


def _rot(axis, angle):
    return _rotation(unit(axis), angle)

OBJECT_PROFILES = {
    "full": {"frames": 31, "grid_div": 36},
    "ci": {"frames": 21, "grid_div": 26},
}
TOLERANCE = 1e-7


def V(x, y, z):
    import FreeCAD

    return FreeCAD.Vector(float(x), float(y), float(z))


def _random_unit(rng):
    while True:
        w = np.array([rng.uniform(-1, 1) for _ in range(3)])
        n = np.linalg.norm(w)
        if 0.2 < n <= 1:
            return w / n


def _perp(d, rng):
    while True:
        w = _random_unit(rng)
        w = w - np.dot(w, d) * d
        if np.linalg.norm(w) > 0.3:
            return unit(w)


def _placement_matrix(R, o):
    import FreeCAD

    return FreeCAD.Placement(FreeCAD.Matrix(R[0, 0], R[0, 1], R[0, 2], o[0], R[1, 0], R[1, 1], R[1, 2], o[1],
                                            R[2, 0], R[2, 1], R[2, 2], o[2], 0, 0, 0, 1))


def _rigid_of(pl):
    m = pl.toMatrix()
    R = np.array([[m.A11, m.A12, m.A13], [m.A21, m.A22, m.A23], [m.A31, m.A32, m.A33]])
    return R, np.array([m.A14, m.A24, m.A34])


# ---------------------------------------------------------------- motions


class Motion:
    """A rigid motion: `rigid(t)` -> (R, o), `field()` -> the Tracer field, `describe()`."""

    kind = "static"

    def rigid(self, t):
        return np.eye(3), np.zeros(3)

    def field(self):
        import Tracer

        return Tracer.Static()

    def describe(self):
        return {"kind": self.kind}


class Translation(Motion):
    kind = "translation"

    def __init__(self, v):
        self.v = np.asarray(v, float)

    def rigid(self, t):
        return np.eye(3), t * self.v

    def field(self):
        import Tracer

        return Tracer.Translation(vec(self.v))

    def describe(self):
        return {"kind": self.kind, "v": self.v.tolist()}


class Screw(Motion):
    """Rotation by `angle` degrees about the axis (centre c, unit k), uniform over [t0, t1],
    plus `advance` along k in proportion (advance 0: a Rotation)."""

    def __init__(self, c, k, angle, advance, t0, t1):
        self.c, self.k = np.asarray(c, float), unit(k)
        self.angle, self.advance, self.t0, self.t1 = float(angle), float(advance), float(t0), float(t1)
        self.kind = "rotation" if advance == 0 else "screw"

    def rigid(self, t):
        s = (t - self.t0) / (self.t1 - self.t0)
        R = _rot(self.k, math.radians(self.angle) * s)
        return R, self.c - R @ self.c + self.advance * s * self.k

    def field(self):
        import Tracer

        if self.advance == 0:
            return Tracer.Rotation(vec(self.c), vec(self.k), self.angle)
        return Tracer.Screw(vec(self.c), vec(self.k), self.angle, self.advance)

    def describe(self):
        return {"kind": self.kind, "center": self.c.tolist(), "axis": self.k.tolist(), "angle": self.angle,
                "advance": self.advance}


class Keyframes(Motion):
    """Tracer.Placements(times, placements): the shape as given is at placements[0]; between
    keyframes the screw from one placement to the next (Placement.sclerp, at most a half turn)."""

    kind = "placements"

    def __init__(self, times, rigids):
        self.times = [float(t) for t in times]
        self.rigids = [(np.asarray(R, float), np.asarray(o, float)) for R, o in rigids]
        self.pls = [_placement_matrix(R, o) for R, o in self.rigids]
        self.inv0 = self.pls[0].inverse()

    def rigid(self, t):
        ts = self.times
        j = 0
        while j < len(ts) - 2 and t > ts[j + 1]:
            j += 1
        s = (t - ts[j]) / (ts[j + 1] - ts[j])
        P = self.pls[j].sclerp(self.pls[j + 1], s, True)
        return _rigid_of(P.multiply(self.inv0))

    def field(self):
        import Tracer

        return Tracer.Placements(self.times, self.pls)

    def describe(self):
        return {"kind": self.kind, "times": self.times,
                "placements": [[R.tolist(), o.tolist()] for R, o in self.rigids]}


# ---------------------------------------------------------------- solid A


def _fillet_box(rng):
    w, d, h = rng.uniform(2, 4), rng.uniform(1.5, 3), rng.uniform(0.8, 2)
    import Part

    box = Part.makeBox(w, d, h, V(-w / 2, -d / 2, -h / 2))
    r = rng.uniform(0.08, 0.4) * min(w, d, h)
    return box.makeFillet(r, box.Edges), {"box": [w, d, h], "radius": r}


def _chamfer_box(rng):
    import Part

    w, d, h = rng.uniform(2, 4), rng.uniform(1.5, 3), rng.uniform(0.8, 2)
    box = Part.makeBox(w, d, h, V(-w / 2, -d / 2, -h / 2))
    s = rng.uniform(0.08, 0.35) * min(w, d, h)
    return box.makeChamfer(s, box.Edges), {"box": [w, d, h], "size": s}


def _drilled_plate(rng):
    import Part

    w, d, h = rng.uniform(2.5, 4), rng.uniform(1.8, 3), rng.uniform(0.3, 0.7)
    plate = Part.makeBox(w, d, h, V(-w / 2, -d / 2, -h / 2))
    holes = []
    for _ in range(rng.randint(1, 3)):
        for _try in range(20):
            r = rng.uniform(0.12, 0.4)
            x, y = rng.uniform(-w / 2 + r + 0.15, w / 2 - r - 0.15), rng.uniform(-d / 2 + r + 0.15, d / 2 - r - 0.15)
            if all(math.hypot(x - a, y - b) > r + c + 0.12 for a, b, c in holes):
                holes.append((x, y, r))
                break
    for x, y, r in holes:
        plate = plate.cut(Part.makeCylinder(r, 3 * h, V(x, y, -1.5 * h)))
    return plate, {"plate": [w, d, h], "holes": holes}


def _fused_block(rng):
    import Part

    w, d, h = rng.uniform(2, 3.5), rng.uniform(1.5, 2.5), rng.uniform(0.6, 1.2)
    base = Part.makeBox(w, d, h, V(-w / 2, -d / 2, -h / 2))
    kind = rng.choice(["step", "tee", "boss"])
    if kind == "step":  # a second block flush with one side: removeSplitter merges the coplanar faces
        w2 = rng.uniform(0.3, 0.6) * w
        other = Part.makeBox(w2, d, rng.uniform(0.5, 1.2), V(-w / 2, -d / 2, h / 2))
    elif kind == "tee":
        d2 = rng.uniform(0.3, 0.6) * d
        other = Part.makeBox(w, d2, rng.uniform(0.5, 1.0), V(-w / 2, -d2 / 2, h / 2))
    else:
        r = rng.uniform(0.25, 0.45) * min(w, d)
        other = Part.makeCylinder(r, rng.uniform(0.4, 1.0), V(rng.uniform(-0.2, 0.2) * w, 0, h / 2))
    return base.fuse(other).removeSplitter(), {"block": [w, d, h], "kind": kind}


def _revolved(rng):
    """A profile from a point of the z axis out and back to it, revolved a full turn: the
    solid's faces are closed on the axis (poles). Smooth B-spline profiles meet the axis at a
    right angle (a tangent plane at the pole), polylines at an angle (an apex), or flat (a
    disc)."""
    import Part

    n = rng.randint(2, 4)
    z0, z1 = -rng.uniform(0.6, 1.2), rng.uniform(0.6, 1.2)
    kind = rng.choice(["bspline", "bspline", "polyline"])
    pts = [V(rng.uniform(0.5, 1.3), 0, z0 + (z1 - z0) * (k + 1) / (n + 1)) for k in range(n)]
    if kind == "bspline":
        curve = Part.BSplineCurve()
        curve.interpolate([V(0, 0, z0)] + pts + [V(0, 0, z1)], InitialTangent=V(1, 0, 0), FinalTangent=V(-1, 0, 0))
        edges = [Part.Edge(curve)]
    else:
        poly = [V(0, 0, z0)] + pts + [V(0, 0, z1)]
        edges = [Part.LineSegment(poly[k], poly[k + 1]).toShape() for k in range(len(poly) - 1)]
    edges.append(Part.LineSegment(V(0, 0, z1), V(0, 0, z0)).toShape())
    face = Part.Face(Part.Wire(edges))
    solid = face.revolve(V(0, 0, 0), V(0, 0, 1), 360)
    if solid.ShapeType != "Solid":
        solid = Part.Solid(Part.Shell(solid.Faces))
    # The profile region in (r, z), for the truth's exact inside test of a solid of revolution
    # (the profile's chords within 1e-9; BRepClass3d is slow on a revolved B-spline face).
    polygon = [(0.0, z0)]
    for e in edges[:-1]:
        polygon += [(math.hypot(q.x, q.y), q.z) for q in e.discretize(Deflection=1e-9)[1:]]
    info = {"profile": kind, "points": [[p.x, p.z] for p in pts], "z": [z0, z1]}
    info["_region"] = np.array(polygon)
    return solid, info


def _loft(rng):
    import Part

    n = rng.randint(2, 4)
    wires, sections = [], []
    height = rng.uniform(1.5, 2.5)
    for k in range(n):
        z = -height / 2 + height * k / (n - 1)
        c = V(rng.uniform(-0.2, 0.2), rng.uniform(-0.2, 0.2), z)
        if rng.random() < 0.5:
            r = rng.uniform(0.5, 1.2)
            e = Part.Circle(c, V(0, 0, 1), r)
            sections.append(["circle", r])
        else:
            a = rng.uniform(0.6, 1.4)
            b = rng.uniform(0.45, 0.95) * a
            e = Part.Ellipse(c, a, b)
            sections.append(["ellipse", a, b])
        wires.append(Part.Wire(Part.Edge(e)))
    return Part.makeLoft(wires, True, False), {"sections": sections, "height": height}


def _pad(rng):
    """A PartDesign-like pad: a sketch polygon extruded along z, its vertical edges filleted
    (and, in some, its top edges too)."""
    import Part

    m = rng.randint(4, 6)
    R = rng.uniform(1.0, 1.6)
    # corners spread round the circle, at least 0.5 rad apart
    angles = [2 * math.pi * k / m + rng.uniform(-0.25, 0.25) for k in range(m)]
    pts = [V(R * rng.uniform(0.75, 1.0) * math.cos(a), R * rng.uniform(0.75, 1.0) * math.sin(a), 0) for a in angles]
    h = rng.uniform(0.5, 1.2)
    wire = Part.makePolygon(pts + [pts[0]])
    solid = Part.Face(wire).extrude(V(0, 0, h))
    solid.translate(V(0, 0, -h / 2))
    vertical = [e for e in solid.Edges if abs(e.Vertexes[0].Point.z - e.Vertexes[-1].Point.z) > 1e-9]
    r = rng.uniform(0.1, 0.25)
    solid = solid.makeFillet(r, vertical)
    top = rng.random() < 0.4
    if top:
        edges = [e for e in solid.Edges if abs(e.BoundBox.ZMin - h / 2) < 1e-9 and abs(e.BoundBox.ZMax - h / 2) < 1e-9]
        solid = solid.makeFillet(min(0.12, 0.4 * h), edges)
    return solid, {"corners": m, "R": R, "height": h, "radius": r, "top_fillet": top}


A_BUILDERS = {"fillet_box": _fillet_box, "chamfer_box": _chamfer_box, "drilled_plate": _drilled_plate,
              "fused_block": _fused_block, "revolved": _revolved, "loft": _loft, "pad": _pad}


def build_a(kind, rng):
    import Part

    for attempt in range(10):
        try:
            shape, info = A_BUILDERS[kind](rng)
            if shape.isNull() or not shape.isValid() or shape.Volume < 1e-3:
                continue
            info["attempt"] = attempt
            return shape, info
        except Part.OCCError:
            continue
    raise RuntimeError(f"{kind}: no valid solid in 10 attempts")


# ---------------------------------------------------------------- tool B (at the origin)


def _direction(rng, default_weight):
    """z (FreeCAD's default) with probability default_weight, else a random direction."""
    if rng.random() < default_weight:
        return np.array([0.0, 0.0, 1.0]), True
    return _random_unit(rng), False


def _sphere(rng):
    import Part

    r = rng.uniform(0.25, 0.55)
    d, default = _direction(rng, 0.6)
    return Part.makeSphere(r, V(0, 0, 0), vec(d)), {"radius": r, "axis": d.tolist(), "default": default}, r


def _pin(rng):
    import Part

    r, h = rng.uniform(0.1, 0.25), rng.uniform(1.0, 2.2)
    d, default = _direction(rng, 0.35)
    return (Part.makeCylinder(r, h, vec(-0.5 * h * d), vec(d)), {"radius": r, "length": h, "axis": d.tolist(),
                                                                   "default": default}, 0.5 * h)


def _torus(rng):
    import Part

    R = rng.uniform(0.35, 0.6)
    r = rng.uniform(0.25, 0.45) * R
    d, default = _direction(rng, 0.4)
    return Part.makeTorus(R, r, V(0, 0, 0), vec(d)), {"R": R, "r": r, "axis": d.tolist(), "default": default}, R + r


def _rounded_box(rng):
    import Part

    w, d, h = rng.uniform(0.4, 0.9), rng.uniform(0.3, 0.8), rng.uniform(0.3, 0.7)
    box = Part.makeBox(w, d, h, V(-w / 2, -d / 2, -h / 2))
    r = rng.uniform(0.1, 0.3) * min(w, d, h)
    solid = box.makeFillet(r, box.Edges)
    turned = rng.random() < 0.5
    info = {"box": [w, d, h], "radius": r, "turned": turned}
    if turned:
        axis, angle = _random_unit(rng), rng.uniform(10, 170)
        solid.rotate(V(0, 0, 0), vec(axis), angle)
        info["rotation"] = [axis.tolist(), angle]
    return solid, info, 0.5 * math.sqrt(w * w + d * d + h * h)


def _cone(rng):
    import Part

    r1, h = rng.uniform(0.25, 0.5), rng.uniform(0.5, 1.2)
    r2 = 0.0 if rng.random() < 0.5 else rng.uniform(0.05, 0.6) * r1
    d, default = _direction(rng, 0.4)
    return (Part.makeCone(r1, r2, h, vec(-0.5 * h * d), vec(d)), {"r1": r1, "r2": r2, "height": h, "axis": d.tolist(),
                                                                    "default": default}, math.hypot(0.5 * h, r1))


B_BUILDERS = {"sphere": _sphere, "pin": _pin, "torus": _torus, "rounded_box": _rounded_box, "cone": _cone}


# ---------------------------------------------------------------- families

# family -> (A kinds, B kinds, motions); a choice of each is drawn per seed. Motions:
# 'translate', 'translate_axis' (along a coordinate axis: onto horizontal faces, pole first),
# 'rotate', 'screw', 'keyframes', 'both' (both shapes move).
OBJECT_FAMILIES = {
    "obj_fillet_box_sphere": (["fillet_box"], ["sphere"], ["translate", "translate_axis"]),
    "obj_chamfer_box_pin": (["chamfer_box"], ["pin"], ["translate", "translate_axis"]),
    "obj_plate_sphere_poles": (["drilled_plate"], ["sphere"], ["translate_axis", "translate_axis", "translate"]),
    "obj_plate_pin_screw": (["drilled_plate"], ["pin"], ["screw"]),
    "obj_fused_block_torus": (["fused_block"], ["torus"], ["rotate", "translate"]),
    "obj_revolved_sphere": (["revolved"], ["sphere"], ["translate_axis", "translate"]),
    "obj_revolved_rounded_box": (["revolved"], ["rounded_box"], ["rotate", "keyframes"]),
    "obj_loft_cone": (["loft"], ["cone"], ["translate", "rotate"]),
    "obj_pad_sphere_keyframes": (["pad"], ["sphere"], ["keyframes"]),
    "obj_fillet_box_rounded_box": (["fillet_box"], ["rounded_box"], ["screw", "translate"]),
    "obj_plate_torus": (["drilled_plate"], ["torus"], ["translate", "rotate"]),
    "obj_chamfer_box_cone": (["chamfer_box"], ["cone"], ["rotate", "translate_axis"]),
    "obj_both_move": (sorted(A_BUILDERS), sorted(B_BUILDERS), ["both"]),
    "obj_reverse": (sorted(A_BUILDERS), sorted(B_BUILDERS), ["translate", "rotate", "keyframes", "translate_axis"]),
}
OBJECT_FAMILY_NAMES = list(OBJECT_FAMILIES)


class ObjectScenario:
    """Two solids and their motions; see the module docstring."""

    objects = True

    def __init__(self, family, seed, profile):
        self.family, self.seed, self.profile = family, seed, profile
        self.shape_a = self.shape_b = None
        self.a_region = None  # a solid of revolution about z: its profile region in (r, z)
        self.a_kind = self.b_kind = None
        self.a_info, self.b_info = {}, {}
        self.motion_a, self.motion_b = Motion(), Motion()
        self.motion_kind = None
        self.t0, self.t1 = 0.0, 1.0
        self.times = []
        self.event_times = []
        self.event_frames = []
        self.first_contact_frame = False  # add the truth's bisected first contact as a frame
        self.variant = "forward"
        self.tolerance = TOLERANCE
        self.grid_div = OBJECT_PROFILES[profile]["grid_div"]

    @property
    def name(self):
        parts = [self.family, self.a_kind, self.b_kind, self.motion_kind]
        if self.variant != "forward":
            parts.append(self.variant)
        return "_".join(parts) + f"_seed{self.seed}"

    def fields(self):
        return self.motion_a.field(), self.motion_b.field()

    def relative(self, t):
        """(R, o): B as given -> A's own frame (A as given) at time t."""
        Ra, oa = self.motion_a.rigid(t)
        Rb, ob = self.motion_b.rigid(t)
        return Ra.T @ Rb, Ra.T @ (ob - oa)

    def describe(self):
        return {"family": self.family, "seed": self.seed, "profile": self.profile, "name": self.name,
                "variant": self.variant, "t0": self.t0, "t1": self.t1, "frames": len(self.times),
                "tolerance": self.tolerance, "a": dict(self.a_info, kind=self.a_kind),
                "b": dict(self.b_info, kind=self.b_kind), "motion_a": self.motion_a.describe(),
                "motion_b": self.motion_b.describe(), "event_times": self.event_times,
                "event_frames": self.event_frames, "first_contact_frame": self.first_contact_frame}


def _box(shape):
    bb = shape.BoundBox
    return np.array([bb.XMin, bb.YMin, bb.ZMin]), np.array([bb.XMax, bb.YMax, bb.ZMax])


def _target(rng, shape):
    """A point of A's box, biased to its middle (the tool passes through there)."""
    lo, hi = _box(shape)
    return lo + (hi - lo) * np.array([rng.uniform(0.2, 0.8) for _ in range(3)])


def _sweep_translation(rng, shape_a, reach_b, axis_aligned):
    """(start of B's centre at t = 0, velocity): B crosses A's box through a target point at
    t of about 0.5."""
    lo, hi = _box(shape_a)
    diag = float(np.linalg.norm(hi - lo))
    q = _target(rng, shape_a)
    if axis_aligned:
        d = np.zeros(3)
        d[rng.choice([2, 2, 0, 1])] = rng.choice([-1.0, 1.0])
        # off the axis a little at times (a sphere's pole first, but not always at the centre)
    else:
        d = _random_unit(rng)
    span = (diag + 2 * reach_b) * rng.uniform(0.9, 1.3)
    v = d * span
    tm = rng.uniform(0.4, 0.6)
    return q - tm * v, v


def _screw_about_side(rng, shape_a, advance_share, k=None):
    """A rotation (or screw) axis beside A, B placed on it so that its arc passes through A:
    (centre, axis, angle in degrees, advance, B's place at the start of the turn)."""
    lo, hi = _box(shape_a)
    size = hi - lo
    diag = float(np.linalg.norm(size))
    q = _target(rng, shape_a)
    if k is None:
        k = np.array([0.0, 0.0, 1.0]) if rng.random() < 0.4 else _random_unit(rng)
    w = _perp(k, rng)
    R = diag * rng.uniform(0.6, 1.2)
    c = q + R * w  # the axis passes beside A, at a distance R from the target
    arc = (diag + 1.0) * rng.uniform(1.0, 1.5)
    angle = math.degrees(arc / R) * rng.choice([-1, 1])
    angle = max(-300.0, min(300.0, angle))
    advance = advance_share * diag * rng.uniform(-1, 1)
    return c, k, angle, advance, q


def _frames(sc, rng, n):
    lo, hi = sc.t0, sc.t1
    ts = [lo + (hi - lo) * k / (n - 1) for k in range(n - 1)]
    return ts + [hi]  # exactly t1 (lo + (hi - lo) can be an ulp past it)


def _sphere_plane_events(sc):
    """Exact tangencies of a translated sphere B with A's plane faces: n.(c(t) - p0) = +-r at a
    point inside the face (at least 2 % of the sphere's radius from its edges). Only when
    both motions are translations (the relative motion is one)."""
    import Part

    if sc.b_kind != "sphere" or not all(m.kind in ("static", "translation") for m in (sc.motion_a, sc.motion_b)):
        return []
    r = sc.b_info["radius"]
    c0 = np.array(sc.b_info["centre0"])
    va = sc.motion_a.v if sc.motion_a.kind == "translation" else np.zeros(3)
    v = sc.motion_b.v - va
    out = []
    for k, face in enumerate(sc.shape_a.Faces):
        if not isinstance(face.Surface, Part.Plane):
            continue
        n = np.array(face.Surface.Axis)
        p0 = np.array(face.Surface.Position)
        nv = float(np.dot(n, v))
        if abs(nv) < 1e-9:
            continue
        for s in (1.0, -1.0):
            t = (s * r - float(np.dot(n, c0 - p0))) / nv
            if not min(sc.t0, sc.t1) < t < max(sc.t0, sc.t1):
                continue
            x = c0 + t * v - s * r * n
            vx = Part.Vertex(vec(x))
            if face.distToShape(vx)[0] > 1e-9:
                continue
            if min(e.distToShape(vx)[0] for e in face.Edges) < 0.02 * r:
                continue
            out.append(t)
    return sorted(set(out))


def make_object_scenario(family, seed, profile="full"):
    """The object scenario (family, seed) at the given profile ('full' or 'ci')."""
    if profile not in OBJECT_PROFILES:
        raise ValueError(f"unknown profile {profile!r}")
    if family not in OBJECT_FAMILIES:
        raise ValueError(f"unknown object family {family!r}")
    rng = random.Random(f"{family}:{seed}")
    sc = ObjectScenario(family, seed, profile)
    a_kinds, b_kinds, motions = OBJECT_FAMILIES[family]
    sc.a_kind = a_kinds[seed % len(a_kinds)] if rng.random() < 0.5 else rng.choice(a_kinds)
    sc.b_kind = b_kinds[seed % len(b_kinds)] if rng.random() < 0.5 else rng.choice(b_kinds)
    sc.motion_kind = rng.choice(motions)
    sc.shape_a, sc.a_info = build_a(sc.a_kind, rng)
    sc.a_region = sc.a_info.pop("_region", None)
    shape_b, sc.b_info, reach = B_BUILDERS[sc.b_kind](rng)
    # time range: forwards, backwards (the obj_reverse family always), or a window
    if family == "obj_reverse" or rng.random() < 0.15:
        sc.t0, sc.t1, sc.variant = 1.0, 0.0, "reverse"
    elif rng.random() < 0.1:
        sc.t0, sc.t1, sc.variant = rng.uniform(0.1, 0.3), rng.uniform(0.7, 0.9), "window"
    mk = sc.motion_kind
    if mk in ("translate", "translate_axis", "both"):
        start, v = _sweep_translation(rng, sc.shape_a, reach, mk == "translate_axis" or (mk == "both" and rng.random() < 0.4))
        if mk == "both" and rng.random() < 0.5:
            # A turns about an axis beside it while B slides: the relative path is a curve
            c, k, angle, advance, _ = _screw_about_side(rng, sc.shape_a, 0.0)
            sc.motion_a = Screw(c, k, 0.25 * angle, 0.0, sc.t0, sc.t1)
            sc.motion_b = Translation(v)
            sc.motion_kind = "both_turn_slide"
        elif mk == "both":
            w = _random_unit(rng) * rng.uniform(0.2, 0.8) * np.linalg.norm(v)
            sc.motion_a = Translation(w)
            sc.motion_b = Translation(v + w)
            sc.motion_kind = "both_slide"
        else:
            sc.motion_b = Translation(v)
        shape_b.translate(vec(start))
        sc.b_info["centre0"] = start.tolist()
    elif mk in ("rotate", "screw"):
        k = np.array([0.0, 0.0, 1.0]) if (mk == "screw" and rng.random() < 0.6) else None
        c, k, angle, advance, q = _screw_about_side(rng, sc.shape_a, 0.3 if mk == "screw" else 0.0, k)
        # B's place at t0: q turned back by half the angle (and the advance)
        R = _rot(k, -0.5 * math.radians(angle))
        p = c + R @ (q - c) - 0.5 * advance * k
        if not sc.b_info.get("default", False) and rng.random() < 0.3:
            axis, angle = _random_unit(rng), rng.uniform(0, 180)
            shape_b.rotate(V(0, 0, 0), vec(axis), angle)
            sc.b_info["turned_by"] = [axis.tolist(), angle]
        shape_b.translate(vec(p))
        sc.motion_b = Screw(c, k, angle, advance, sc.t0, sc.t1)
        sc.b_info["centre0"] = p.tolist()
    elif mk == "keyframes":
        # 3 or 4 keyframes over [0, 1] on a path through A's box, each turned a little
        m = rng.randint(3, 4)
        ts = [0.0] + sorted(rng.uniform(0.2, 0.8) for _ in range(m - 2)) + [1.0]
        start, v = _sweep_translation(rng, sc.shape_a, reach, False)
        rigids = []
        Racc = np.eye(3)
        for j, t in enumerate(ts):
            p = start + t * v + (0 if j in (0, m - 1) else 0.3) * _random_unit(rng) * rng.uniform(0, 1)
            if j:
                Racc = _rot(_random_unit(rng), math.radians(rng.uniform(10, 120))) @ Racc
            rigids.append((Racc, p))
        # The shape as given is at placements[0]: B built at the origin, placed by the first.
        shape_b.Placement = _placement_matrix(*rigids[0]).multiply(shape_b.Placement)
        sc.motion_b = Keyframes(ts, rigids)
        sc.b_info["centre0"] = rigids[0][1].tolist()
    else:
        raise ValueError(mk)
    sc.shape_b = shape_b
    n = OBJECT_PROFILES[profile]["frames"]
    sc.times = _frames(sc, rng, n)
    sc.event_times = _sphere_plane_events(sc)
    extra = [t for t in sc.event_times if rng.random() < 0.7][:3]
    sc.first_contact_frame = rng.random() < 0.5
    if extra:
        ts = set(sc.times) | set(extra)
        sc.times = sorted(ts, reverse=sc.t0 > sc.t1)
        sc.event_frames = extra
    return sc
