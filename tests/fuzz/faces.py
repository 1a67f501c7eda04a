"""Faces under test (face A of a scenario), each drawn from a random.Random.

Every builder takes the Random and returns (face, info): a Part.Face and a JSON-able dict of
what was drawn, so a failure can be read without rerunning. Builders only use Part's own
constructions (no Tracer), and retry with fresh draws when OCCT refuses one (a fillet that
does not fit, say), so the same seed always gives the same face.

Families of faces:
- 'bicubic_sheet': open uniform bicubic B-spline sheets, 5-8 poles a side, random heights;
- 'bspline_sheet': open B-spline sheets of degree 2-5 in each direction with random knot
  layouts, multiple interior knots included (multiplicity up to the degree: a C0 crease);
- 'rational_sheet': the same with random weights in [0.4, 2.5];
- 'bumpy_torus': a doubly periodic B-spline surface (poles on a torus with random radial bumps);
- 'sphere_poles', 'cylinder_seam', 'torus_seams', 'cone_apex': analytic faces whose
  parametrisation has a trap where the tool passes (a pole, a seam, the apex);
- 'fillet', 'chamfer', 'loft', 'revolution', 'sweep', 'drilled_box', 'body': faces of real
  solids (Part.makeBox(4, 3, 2).makeFillet(0.6, edges), ...).
"""

import math


def V(x, y, z):
    import FreeCAD

    return FreeCAD.Vector(float(x), float(y), float(z))


def _place(shape, rng):
    """Turns and moves a shape by a random placement (so faces are not axis-aligned)."""
    import FreeCAD

    axis = V(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1))
    if axis.Length < 1e-3:
        axis = V(0, 0, 1)
    rot = FreeCAD.Rotation(axis, rng.uniform(0, 360))
    shape.Placement = FreeCAD.Placement(V(rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-3, 3)), rot)
    return shape


def _clamped_knots(rng, poles, degree, max_mult, span):
    """Distinct knots and multiplicities of a clamped knot vector on [0, span] with `poles`
    poles; interior knots at random places, some multiple (up to max_mult)."""
    interior = poles - degree - 1
    mults = []
    while sum(mults) < interior:
        mults.append(min(rng.randint(1, max_mult), interior - sum(mults)))
    k = len(mults)
    if k:
        # Random increasing values in (0, 1), kept apart by at least 0.3 / (k + 1).
        gaps = [rng.uniform(0.3, 1.0) for _ in range(k + 1)]
        total = sum(gaps)
        values, acc = [], 0.0
        for g in gaps[:-1]:
            acc += g / total
            values.append(acc)
    else:
        values = []
    knots = [0.0] + [span * x for x in values] + [span]
    return knots, [degree + 1] + mults + [degree + 1]


def bspline_sheet(rng, kind="bspline"):
    """kind 'bicubic': uniform bicubic; 'bspline': random degrees and knots; 'rational': the
    same with weights."""
    import Part

    nu, nv = rng.randint(5, 8), rng.randint(5, 8)
    lx, ly = rng.uniform(3, 6), rng.uniform(3, 6)
    amp = rng.uniform(0.15, 0.45) * min(lx, ly)
    if kind == "bicubic":
        du = dv = 3
        uk, um = _clamped_knots(rng, nu, 3, 1, 1.0)
        vk, vm = _clamped_knots(rng, nv, 3, 1, 1.0)
        # uniform interior knots
        uk = [i / (len(uk) - 1) for i in range(len(uk))]
        vk = [i / (len(vk) - 1) for i in range(len(vk))]
    else:
        du, dv = rng.randint(2, min(5, nu - 1)), rng.randint(2, min(5, nv - 1))
        span_u, span_v = rng.choice([1.0, rng.uniform(0.3, 8.0)]), rng.choice([1.0, rng.uniform(0.3, 8.0)])
        uk, um = _clamped_knots(rng, nu, du, du, span_u)
        vk, vm = _clamped_knots(rng, nv, dv, dv, span_v)
        shift_u, shift_v = rng.uniform(-2, 2), rng.uniform(-2, 2)
        uk = [k + shift_u for k in uk]
        vk = [k + shift_v for k in vk]
    poles = [[V(lx * i / (nu - 1) + rng.uniform(-0.1, 0.1) * lx / nu,
                ly * j / (nv - 1) + rng.uniform(-0.1, 0.1) * ly / nv,
                rng.uniform(-amp, amp)) for j in range(nv)] for i in range(nu)]
    weights = None
    if kind == "rational":
        weights = [[rng.uniform(0.4, 2.5) for _ in range(nv)] for _ in range(nu)]
    s = Part.BSplineSurface()
    if weights is None:
        s.buildFromPolesMultsKnots(poles, um, vm, uk, vk, False, False, du, dv)
    else:
        s.buildFromPolesMultsKnots(poles, um, vm, uk, vk, False, False, du, dv, weights)
    face = _place(s.toShape(), rng)
    info = {"poles": [nu, nv], "degrees": [du, dv], "uknots": uk, "umults": um, "vknots": vk, "vmults": vm,
            "amplitude": amp, "rational": weights is not None}
    return face, info


def bumpy_torus(rng):
    """Poles on a torus (R, r) with radial bumps; periodic in both directions, degree 2-4."""
    import Part

    nu, nv = rng.randint(7, 11), rng.randint(6, 9)
    du, dv = rng.randint(2, 4), rng.randint(2, 4)
    R = rng.uniform(2.0, 3.5)
    r = rng.uniform(0.5, 0.9) * R * 0.5
    bump = rng.uniform(0.05, 0.25)
    poles = []
    for i in range(nu):
        a = 2 * math.pi * i / nu
        row = []
        for j in range(nv):
            b = 2 * math.pi * j / nv
            rr = r * (1 + rng.uniform(-bump, bump))
            row.append(V((R + rr * math.cos(b)) * math.cos(a), (R + rr * math.cos(b)) * math.sin(a), rr * math.sin(b)))
        poles.append(row)
    uk = [float(i) for i in range(nu + 1)]
    vk = [float(j) for j in range(nv + 1)]
    s = Part.BSplineSurface()
    s.buildFromPolesMultsKnots(poles, [1] * (nu + 1), [1] * (nv + 1), uk, vk, True, True, du, dv)
    face = _place(s.toShape(), rng)
    return face, {"poles": [nu, nv], "degrees": [du, dv], "R": R, "r": r, "bump": bump}


def analytic(rng, kind):
    """A full sphere, a cylinder's lateral face, a full torus or a cone with its apex
    (Part.makeCone(0, r, h)), randomly placed; info holds the trap point (a pole, a point of
    the seam, the point where the torus's two seams meet, the apex) for the tool to pass."""
    import Part

    if kind == "sphere_poles":
        R = rng.uniform(1.0, 3.0)
        solid = Part.makeSphere(R)
        face = solid.Faces[0]
        trap = (0.0, 0.0, R)  # the north pole
        info = {"R": R}
    elif kind == "cylinder_seam":
        R, h = rng.uniform(0.8, 2.5), rng.uniform(2.0, 6.0)
        solid = Part.makeCylinder(R, h)
        face = [f for f in solid.Faces if isinstance(f.Surface, Part.Cylinder)][0]
        trap = tuple(face.valueAt(0.0, h * rng.uniform(0.3, 0.7)))
        info = {"R": R, "h": h}
    elif kind == "torus_seams":
        R = rng.uniform(1.5, 3.0)
        r = rng.uniform(0.3, 0.7) * R
        solid = Part.makeTorus(R, r)
        face = solid.Faces[0]
        trap = tuple(face.valueAt(0.0, 0.0))
        info = {"R": R, "r": r}
    elif kind == "cone_apex":
        R, h = rng.uniform(0.8, 2.5), rng.uniform(1.5, 4.0)
        solid = Part.makeCone(0, R, h)
        face = [f for f in solid.Faces if isinstance(f.Surface, Part.Cone)][0]
        trap = (0.0, 0.0, 0.0)  # the apex
        info = {"R": R, "h": h}
    else:
        raise ValueError(kind)
    import FreeCAD

    placed = _place(face, rng)
    info["trap"] = list(placed.Placement.multVec(FreeCAD.Vector(*trap)))
    return placed, info


def _choose_face(rng, shape, prefer_curved=0.7):
    import Part

    faces = list(shape.Faces)
    curved = [i for i, f in enumerate(faces) if not isinstance(f.Surface, Part.Plane)]
    if curved and rng.random() < prefer_curved:
        i = rng.choice(curved)
    else:
        i = rng.randrange(len(faces))
    return faces[i], i


def _box_edges(rng, box, most):
    k = rng.randint(1, most)
    return sorted(rng.sample(range(len(box.Edges)), k))


def solid_face(rng, kind):
    """A face of a real solid: 'fillet', 'chamfer', 'loft', 'revolution', 'sweep',
    'drilled_box', 'body'. Retries (with further draws of the same Random) when OCCT fails."""
    import Part

    for attempt in range(12):
        try:
            shape, info = _solid(rng, kind)
            if shape is None or shape.isNull() or not shape.Faces:
                continue
            face, index = _choose_face(rng, shape, 0.3 if kind == "chamfer" else 0.75)
            if face.Area < 1e-3:
                continue
            info.update({"face": index, "surface": type(face.Surface).__name__, "attempt": attempt})
            return _place(face.copy(), rng), info
        except Part.OCCError:
            continue
    raise RuntimeError(f"{kind}: no valid solid in 12 attempts")


def _solid(rng, kind):
    import Part

    if kind == "fillet":
        box = Part.makeBox(4, 3, 2)
        edges = _box_edges(rng, box, 4)
        radius = 0.6 if rng.random() < 0.5 else rng.uniform(0.2, 0.9)
        return box.makeFillet(radius, [box.Edges[i] for i in edges]), {"edges": edges, "radius": radius}
    if kind == "chamfer":
        box = Part.makeBox(4, 3, 2)
        edges = _box_edges(rng, box, 4)
        size = rng.uniform(0.3, 0.9)
        return box.makeChamfer(size, [box.Edges[i] for i in edges]), {"edges": edges, "size": size}
    if kind == "loft":
        n = rng.randint(2, 4)
        wires = []
        sections = []
        for k in range(n):
            z = 1.5 * k
            if rng.random() < 0.5:
                r = rng.uniform(0.6, 1.6)
                c = Part.Circle(V(rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3), z), V(0, 0, 1), r)
                sections.append(["circle", r])
            else:
                a = rng.uniform(0.8, 1.8)
                b = rng.uniform(0.4, 0.95) * a
                c = Part.Ellipse(V(0, 0, z), a, b)
                sections.append(["ellipse", a, b])
            wires.append(Part.Wire(Part.Edge(c)))
        return Part.makeLoft(wires, True, False), {"sections": sections}
    if kind == "revolution":
        n = rng.randint(4, 7)
        pts = [V(rng.uniform(0.5, 2.0), 0, 3.0 * k / (n - 1)) for k in range(n)]
        curve = Part.BSplineCurve()
        curve.interpolate(pts)
        angle = 360.0 if rng.random() < 0.6 else rng.uniform(90, 300)
        face = Part.Edge(curve).revolve(V(0, 0, 0), V(0, 0, 1), angle)
        return face, {"profile": [list(p) for p in pts], "angle": angle}
    if kind == "sweep":
        n = rng.randint(3, 5)
        pts = [V(3.0 * k / (n - 1) * 2, rng.uniform(-1, 1), rng.uniform(-1, 1)) for k in range(n)]
        path = Part.BSplineCurve()
        path.interpolate(pts)
        edge = Part.Edge(path)
        t = edge.tangentAt(edge.FirstParameter)
        r = rng.uniform(0.3, 0.7)
        circle = Part.Wire(Part.makeCircle(r, pts[0], t))
        sweep = Part.Wire(edge).makePipeShell([circle], True, True)
        return sweep, {"path": [list(p) for p in pts], "radius": r}
    if kind == "drilled_box":
        box = Part.makeBox(4, 3, 2)
        r = rng.uniform(0.3, 0.8)
        axis = rng.choice([(0, 0, 1), (1, 0, 0), (0, 1, 0)])
        if axis == (0, 0, 1):
            base = V(rng.uniform(1, 3), rng.uniform(1, 2), -1)
        elif axis == (1, 0, 0):
            base = V(-1, rng.uniform(1, 2), rng.uniform(0.8, 1.2))
            r = min(r, 0.7)
        else:
            base = V(rng.uniform(1, 3), -1, rng.uniform(0.8, 1.2))
            r = min(r, 0.7)
        hole = Part.makeCylinder(r, 6, base, V(*axis))
        return box.cut(hole), {"radius": r, "axis": list(axis), "base": list(base)}
    if kind == "body":
        box = Part.makeBox(4, 3, 2)
        op = rng.choice(["fuse_cylinder", "cut_sphere", "common_sphere", "fuse_cut"])
        cyl = Part.makeCylinder(rng.uniform(0.6, 1.2), 3, V(rng.uniform(1, 3), rng.uniform(1, 2), 1), V(0, 0, 1))
        sph = Part.makeSphere(rng.uniform(1.0, 1.8), V(rng.uniform(0, 4), rng.uniform(0, 3), rng.uniform(1.5, 2.5)))
        if op == "fuse_cylinder":
            shape = box.fuse(cyl)
        elif op == "cut_sphere":
            shape = box.cut(sph)
        elif op == "common_sphere":
            shape = box.common(Part.makeSphere(2.3, V(2, 1.5, 1)))
        else:
            shape = box.fuse(cyl).cut(sph)
        return shape.removeSplitter(), {"op": op}
    raise ValueError(kind)
