"""Moving tools (face B of a scenario): an analytic face and its exact implicit function.

Conventions:
- A tool is an analytic surface (sphere, plane, cylinder, torus) whose position at time t is
  known in closed form for the Tracer field it moves by: X(s, t) = x(s) + t U(s), with the
  *absolute* time t (not t - t0), as Tracer defines its fields.
- `Tool.f(P, t)` is the signed distance of the points P (an (..., 3) NumPy array) to the tool's
  complete surface at time t, so |grad f| = 1 and |f| is the distance in model units. It is
  written here from the construction parameters only (never from Tracer's results).
- `Tool.speed` bounds the normal speed of the tool's points (model units per unit time); the
  truth uses it to turn a level offset into a time offset.
- The tool's face is bounded (plane, cylinder) or closed (sphere, torus); bounded tools are
  built several times larger than face A's box and its whole motion, so their boundary never
  meets face A and the complete surface's intersection is the face's.

FreeCAD and Part are imported inside the functions that build faces, so this module imports
in plain Python too (the implicit functions need NumPy only).
"""

import math

import numpy as np


def unit(v):
    v = np.asarray(v, dtype=float)
    return v / np.linalg.norm(v)


def perpendicular(d, rng):
    """A random unit vector perpendicular to the unit vector d."""
    while True:
        w = np.array([rng.uniform(-1, 1) for _ in range(3)])
        w = w - np.dot(w, d) * d
        if np.linalg.norm(w) > 0.2:
            return unit(w)


def vec(p):
    import FreeCAD

    return FreeCAD.Vector(float(p[0]), float(p[1]), float(p[2]))


class Tool:
    """Base class: `face` (Part.Face at its construction), `field` (the Tracer field it moves
    by), `kind`, `motion` ('translation', 'normal_offset', 'morph', 'static'), `speed`."""

    kind = "tool"
    face = None
    field = None

    def __init__(self, motion, speed):
        self.motion = motion
        self.speed = float(speed)

    def f(self, P, t):
        raise NotImplementedError

    def describe(self):
        raise NotImplementedError


def _field_translation(v):
    import Tracer

    return Tracer.Translation(vec(v))


class Sphere(Tool):
    """Centre c(t) = c0 + t v (translation), radius r(t) = r0 + t dr (normal offset; the field
    is NormalOffset(dr * sigma) with sigma the sign of Su x Sv against the outward normal),
    or a morph into the sphere (c1, r1) with the same axis: c(t) = (1-t) c0 + t c1,
    r(t) = (1-t) r0 + t r1."""

    kind = "sphere"

    def __init__(self, centre, radius, axis=(0, 0, 1), velocity=None, growth=None, morph_to=None):
        import Part
        import Tracer

        self.c0 = np.asarray(centre, float)
        self.r0 = float(radius)
        self.axis = unit(axis)
        self.v = np.zeros(3) if velocity is None else np.asarray(velocity, float)
        self.dr = 0.0 if growth is None else float(growth)
        self.c1 = self.r1 = None
        if morph_to is not None:
            self.c1 = np.asarray(morph_to[0], float)
            self.r1 = float(morph_to[1])
        motion = "morph" if morph_to is not None else "normal_offset" if growth else "translation" if velocity is not None else "static"
        speed = (np.linalg.norm(self.v) + abs(self.dr)) if self.c1 is None else (
            np.linalg.norm(self.c1 - self.c0) + abs(self.r1 - self.r0))
        super().__init__(motion, speed)
        self.face = Part.makeSphere(self.r0, vec(self.c0), vec(self.axis)).Faces[0]
        if motion == "translation":
            self.field = _field_translation(self.v)
        elif motion == "normal_offset":
            s = self.face.Surface
            p = s.value(0.3, 0.2)
            n = s.normal(0.3, 0.2)
            sigma = 1.0 if (p - vec(self.c0)).dot(n) > 0 else -1.0
            self.field = Tracer.NormalOffset(self.dr * sigma)
        elif motion == "morph":
            self.target = Part.makeSphere(self.r1, vec(self.c1), vec(self.axis)).Faces[0]
            self.field = Tracer.Morph(self.target)
        else:
            self.field = Tracer.Static()

    def centre_radius(self, t):
        if self.c1 is not None:
            return (1 - t) * self.c0 + t * self.c1, (1 - t) * self.r0 + t * self.r1
        return self.c0 + t * self.v, self.r0 + t * self.dr

    def f(self, P, t):
        c, r = self.centre_radius(t)
        return np.linalg.norm(P - c, axis=-1) - r

    def describe(self):
        d = {"kind": "sphere", "motion": self.motion, "centre": self.c0.tolist(), "radius": self.r0,
             "axis": self.axis.tolist()}
        if self.motion == "translation":
            d["velocity"] = self.v.tolist()
        if self.motion == "normal_offset":
            d["growth"] = self.dr
        if self.motion == "morph":
            d["morph_to"] = [self.c1.tolist(), self.r1]
        return d


class Plane(Tool):
    """A square of side `size` centred at `centre` with unit normal n, translated by v
    (X = x + t v); or a morph into another square of the same size (the two squares'
    parametrisations p + u X + v Y are blended: p(t), X(t), Y(t) linear in t, so the plane at t
    has the normal X(t) x Y(t))."""

    kind = "plane"

    def __init__(self, centre, normal, size, velocity=None, morph_to=None):
        self.n = unit(normal)
        self.size = float(size)
        self.v = np.zeros(3) if velocity is None else np.asarray(velocity, float)
        self.face = self._square(centre, self.n)
        self.frame0 = self._frame(self.face)
        self.frame1 = None
        if morph_to is not None:
            import Tracer

            # The target: the same square turned by `angle` (radians) about `axis` through its
            # centre, then moved to `centre1`, so the two frames differ smoothly.
            centre1, axis, angle = morph_to[:3]
            self.morph = (np.asarray(centre1, float).tolist(), unit(axis).tolist(), float(angle))
            self.target = self.face.copy()
            self.target.rotate(self.face.CenterOfMass, vec(unit(axis)), math.degrees(angle))
            self.target.translate(vec(centre1) - self.target.CenterOfMass)
            self.frame1 = self._frame(self.target)
            self.field = Tracer.Morph(self.target)
            reach = float(morph_to[3]) if len(morph_to) > 3 else self.size
            speed = np.linalg.norm(np.asarray(centre1, float) - np.array(self.face.CenterOfMass)) + abs(angle) * reach
            super().__init__("morph", speed)
        elif velocity is None:  # a static plane (the static family)
            import Tracer

            self.field = Tracer.Static()
            super().__init__("static", 0.0)
        else:
            self.field = _field_translation(self.v)
            super().__init__("translation", abs(np.dot(self.v, self.n)))

    def _square(self, centre, n):
        import Part

        face = Part.makePlane(self.size, self.size, vec((0, 0, 0)), vec(n))
        face.translate(vec(centre) - face.CenterOfMass)
        return face

    @staticmethod
    def _frame(face):
        u0, u1, v0, v1 = face.ParameterRange
        p = np.array(face.valueAt(u0, v0))
        x = np.array(face.valueAt(u0 + 1, v0)) - p
        y = np.array(face.valueAt(u0, v0 + 1)) - p
        return p, x, y

    def f(self, P, t):
        if self.frame1 is None:
            p = self.frame0[0] + t * self.v
            n = self.n
        else:
            p = (1 - t) * self.frame0[0] + t * self.frame1[0]
            x = (1 - t) * self.frame0[1] + t * self.frame1[1]
            y = (1 - t) * self.frame0[2] + t * self.frame1[2]
            n = unit(np.cross(x, y))
        return (P - p) @ n

    def describe(self):
        d = {"kind": "plane", "motion": self.motion, "centre": list(self.face.CenterOfMass),
             "normal": self.n.tolist(), "size": self.size}
        if self.motion == "translation":
            d["velocity"] = self.v.tolist()
        elif self.motion == "morph":
            d["morph_to"] = list(self.morph)
        return d


class Cylinder(Tool):
    """Lateral face of a cylinder (radius r, axis through `point` along d, length `length`
    centred at `point`), translated by v."""

    kind = "cylinder"

    def __init__(self, point, axis, radius, length, velocity):
        import Part

        self.a0 = np.asarray(point, float)
        self.d = unit(axis)
        self.r = float(radius)
        self.length = float(length)
        self.v = np.asarray(velocity, float)
        vn = self.v - np.dot(self.v, self.d) * self.d
        super().__init__("translation", np.linalg.norm(vn))
        base = self.a0 - 0.5 * self.length * self.d
        solid = Part.makeCylinder(self.r, self.length, vec(base), vec(self.d))
        self.face = [f for f in solid.Faces if isinstance(f.Surface, Part.Cylinder)][0]
        self.field = _field_translation(self.v)

    def f(self, P, t):
        q = P - (self.a0 + t * self.v)
        radial = q - (q @ self.d)[..., None] * self.d
        return np.linalg.norm(radial, axis=-1) - self.r

    def describe(self):
        return {"kind": "cylinder", "motion": self.motion, "point": self.a0.tolist(), "axis": self.d.tolist(),
                "radius": self.r, "length": self.length, "velocity": self.v.tolist()}


class Torus(Tool):
    """A torus (major R, minor r, centre c, axis d), translated by v."""

    kind = "torus"

    def __init__(self, centre, axis, major, minor, velocity):
        import Part

        self.c0 = np.asarray(centre, float)
        self.d = unit(axis)
        self.R, self.rr = float(major), float(minor)
        self.v = np.asarray(velocity, float)
        super().__init__("translation", np.linalg.norm(self.v))
        self.face = Part.makeTorus(self.R, self.rr, vec(self.c0), vec(self.d)).Faces[0]
        self.field = _field_translation(self.v)

    def f(self, P, t):
        q = P - (self.c0 + t * self.v)
        z = q @ self.d
        rho = np.linalg.norm(q - z[..., None] * self.d, axis=-1)
        return np.hypot(rho - self.R, z) - self.rr

    def describe(self):
        return {"kind": "torus", "motion": self.motion, "centre": self.c0.tolist(), "axis": self.d.tolist(),
                "major": self.R, "minor": self.rr, "velocity": self.v.tolist()}


TOOL_KINDS = ("sphere", "plane", "cylinder", "torus")


def sweeping_tool(kind, rng, centre, diag, reference=False, reach=None, offset_scale=0.25):
    """A tool of `kind` that starts clear of a face lying within `reach` (default diag/2) of
    `centre`, sweeps through the centre over t in [0, 1] (passing it at a random offset of at
    most offset_scale * diag, or of offset_scale times the tool's size for the sphere) and ends
    clear on the other side. `diag` (the face box's diagonal L) scales the tool.

    The sphere follows the issue's construction: radius 0.25 L, start c + (L + r) d with
    d = (-1, -0.3, 0.2) normalised (exactly, when `reference`; else d is perturbed and the
    radius drawn from [0.12, 0.35] L), moving by 2 (c - start)."""
    c = np.asarray(centre, float)
    L = float(diag)
    reach = 0.5 * L if reach is None else float(reach)
    d = unit((-1.0, -0.3, 0.2))
    if not reference:
        d = unit(d + np.array([rng.uniform(-0.6, 0.6) for _ in range(3)]))
    side = perpendicular(d, rng)
    if kind == "sphere":
        r = 0.25 * L if reference else rng.uniform(0.12, 0.35) * L
        offset = np.zeros(3) if reference else side * rng.uniform(0.0, offset_scale) * (r if reach > 0.5 * L else L)
        start = c + offset + (max(L, 1.05 * reach) + r) * d
        axis = (0, 0, 1) if reference else unit([rng.uniform(-1, 1) for _ in range(3)])
        return Sphere(start, r, axis, velocity=2 * (c + offset - start))
    if kind == "plane":
        s = max(0.6 * L, 1.05 * reach)
        v = -2 * s * d
        n = d
        if rng.random() < 0.5:  # oblique motion: a tangential part too
            v = v + perpendicular(d, rng) * rng.uniform(0, 0.5) * L
        return Plane(c + s * d - 0.5 * (v - np.dot(v, n) * n), n, 4.5 * max(L, 2 * reach), velocity=v)
    offset = side * rng.uniform(0.0, offset_scale) * L
    if kind == "cylinder":
        r = rng.uniform(0.1, 0.3) * L
        axis = perpendicular(d, rng)
        start = c + offset + (max(0.55 * L, 1.05 * reach) + r) * d
        return Cylinder(start, axis, r, 4.0 * max(L, 2 * reach), velocity=2 * (c + offset - start))
    if kind == "torus":
        R = rng.uniform(0.15, 0.3) * L
        r = rng.uniform(0.3, 0.6) * R
        axis = unit([rng.uniform(-1, 1) for _ in range(3)])
        start = c + offset + (max(0.55 * L, 1.05 * reach) + R + r) * d
        return Torus(start, axis, R, r, velocity=2 * (c + offset - start))
    raise ValueError(f"unknown tool kind {kind!r}")


def growing_sphere(rng, face, diag):
    """A sphere (radius 0.1-0.3 L) that grows or shrinks by NormalOffset by 0.15-0.3 L over
    [0, 1] (radius r0 + t dr), placed off a random point p of the face along its normal so
    that it reaches p at a random time in [0.2, 0.8] (growing from outside, or shrinking from
    around p)."""
    L = float(diag)
    u0, u1, v0, v1 = face.ParameterRange
    u, v = rng.uniform(u0, u1), rng.uniform(v0, v1)
    p = np.array(face.valueAt(u, v))
    try:
        n = unit(np.array(face.normalAt(u, v)))
    except Exception:  # noqa: BLE001 - a singular point: any direction
        n = unit([rng.uniform(-1, 1) for _ in range(3)])
    r0 = rng.uniform(0.1, 0.3) * L
    dr = rng.uniform(0.15, 0.3) * L
    tau = rng.uniform(0.2, 0.8)
    axis = unit([rng.uniform(-1, 1) for _ in range(3)])
    if rng.random() < 0.7:  # growing: the distance from the centre to p is r0 + tau dr
        return Sphere(p + n * (r0 + tau * dr) * rng.choice([1, -1]), r0, axis, growth=dr)
    r0 = max(r0, 1.2 * dr)  # shrinking: p is inside at first, on the sphere at tau
    return Sphere(p + n * (r0 - tau * dr) * rng.choice([1, -1]), r0, axis, growth=-dr)


def morphing_tool(rng, centre, diag):
    """A sphere morphing into another (centre and radius blended linearly) across the box, or
    a square plane through the box morphing into a tilted one (a turning plane)."""
    c = np.asarray(centre, float)
    L = float(diag)
    if rng.random() < 0.6:
        d = unit([rng.uniform(-1, 1) for _ in range(3)])
        r0, r1 = rng.uniform(0.1, 0.25) * L, rng.uniform(0.2, 0.4) * L
        start, end = c + (L / 2 + r0 + 0.05 * L) * d, c - (L / 2 + r1 + 0.05 * L) * d
        axis = unit([rng.uniform(-1, 1) for _ in range(3)])
        return Sphere(start, r0, axis, morph_to=(end, r1))
    n0 = unit([rng.uniform(-1, 1) for _ in range(3)])
    axis = perpendicular(n0, rng)
    angle = rng.uniform(0.2, 0.6) * (1 if rng.random() < 0.5 else -1)
    p0 = c + n0 * rng.uniform(-0.2, 0.2) * L
    p1 = c + n0 * rng.uniform(-0.2, 0.2) * L
    return Plane(p0, n0, 4.5 * L, morph_to=(p1, axis, angle, L))


def _axis_rotation(k, angle):
    """Rotation matrix by `angle` (radians, right hand) about the unit axis k (Rodrigues)."""
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + math.sin(angle) * K + (1 - math.cos(angle)) * (K @ K)


class RigidTool(Tool):
    """A static tool (its face and exact f at its t = 0 place) carried by a screw motion: it turns
    by angle (t - t0) / (t1 - t0) about the axis k through c and slides by advance times the
    same fraction along k, as Tracer.Rotation and Tracer.Screw define it (set_run gives t0, t1).
    f_t(P) = f_0(g(t)^-1 P), g(t) x = c + R(theta) (x - c) + a k."""

    def __init__(self, base, centre, axis, angle, advance=0.0):
        self.base = base
        self.kind = base.kind
        self.face = base.face
        self.c = np.asarray(centre, float)
        self.k = unit(axis)
        self.angle = float(angle)  # radians
        self.advance = float(advance)
        self.t0, self.t1 = 0.0, 1.0
        super().__init__("screw" if advance else "rotation", 0.0)

    def set_run(self, t0, t1, reach):
        """The run's times (the motion is spread over them) and the largest distance of a point
        of interest from the axis (for the speed)."""
        import Tracer

        self.t0, self.t1 = float(t0), float(t1)
        span = abs(self.t1 - self.t0)
        self.speed = (abs(self.angle) * reach + abs(self.advance)) / span
        deg = math.degrees(self.angle)
        if self.advance:
            self.field = Tracer.Screw(vec(self.c), vec(self.k), deg, self.advance)
        else:
            self.field = Tracer.Rotation(vec(self.c), vec(self.k), deg)

    def _fraction(self, t):
        return (t - self.t0) / (self.t1 - self.t0)

    def f(self, P, t):
        s = self._fraction(t)
        R = _axis_rotation(self.k, self.angle * s)
        # g^-1 P = c + R^T (P - c - a k); for row vectors, (P - ...) @ R applies R^T.
        back = self.c + (np.asarray(P, float) - self.c - s * self.advance * self.k) @ R
        return self.base.f(back, 0.0)

    def describe(self):
        return {"kind": self.kind, "motion": self.motion, "base": self.base.describe(), "centre": self.c.tolist(),
                "axis": self.k.tolist(), "angle_deg": math.degrees(self.angle), "advance": self.advance}


def rigid_tool(rng, centre, diag):
    """A sphere swung round an axis near face A (its circle passing over the face), or a plane
    turning about an axis lying in it (a hinge), by 90 to 300 degrees, with a screw advance half
    the time. Returns the tool and the reach (largest distance from the axis that matters)."""
    k = unit([rng.gauss(0, 1) for _ in range(3)])
    c = np.asarray(centre, float) + diag * np.array([rng.uniform(-0.2, 0.2) for _ in range(3)])
    angle = math.radians(rng.uniform(90, 300)) * rng.choice([-1, 1])
    advance = rng.uniform(-0.4, 0.4) * diag if rng.random() < 0.5 else 0.0
    e = perpendicular(k, rng)
    if rng.random() < 0.6:
        rho = rng.uniform(0.25, 0.6) * diag
        base = Sphere(c + rho * e - 0.5 * advance * k, rng.uniform(0.15, 0.35) * diag)
        reach = rho + base.r0
    else:
        # The plane through the axis (normal e, perpendicular to k), started a quarter turn off.
        base = Plane(c - 0.5 * advance * k, e, 4.5 * diag)
        reach = 2.5 * diag
    return RigidTool(base, c, k, angle, advance), reach
