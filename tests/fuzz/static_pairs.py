"""The static family of the harness: `Tracer.curves.intersect(faceA, tool)` on two faces that do
not move, against the same independent grid truth, and the isolated contact points against
exact points and against refined local minima of the distance.

A scenario is drawn from random.Random(f"static_pair:{seed}"); its kind cycles with the seed:

- 'crossing': a sphere centred near a random point of A, cutting it;
- 'tangent': a sphere tangent to A at a random interior point p (centre p + s r n, radius at
  most 0.4 / the largest principal curvature there, so that the sphere bends away faster than
  A and touches it at p only, locally): the contact point p is known exactly;
- 'small_loops': a plane just below the highest bumps of A along a random direction, cutting a
  few small caps (A a bumpy sheet or torus): several small loops;
- 'near_trap': a sphere whose intersection with an analytic face passes within a few grid cells
  of its trap (a sphere's pole, a cone's apex, a torus's or a cylinder's seam).

The truth (nothing here uses Tracer):
- curve counts (closed, open) of the tool's exact signed distance on A's (u, v) grid
  (truth.FaceGrid), trusted when the counts at the levels -delta, 0 and +delta agree (at 0 and
  +delta for 'tangent', where -delta makes the loop around the contact on purpose);
- contact points: the exact p of 'tangent'; and, for every kind, the grid nodes where |f| has a
  local minimum of one sign below three cells, refined by SciPy's bounded minimiser on A's
  (u, v): a minimum of |f| below 1e-10 there is a point where the faces touch.

Checked: the count, every curve sample on both surfaces within the tolerance, every true contact
point reported within 1e-9 (missed points), every reported point on both surfaces within 1e-9
and not on a reported curve (spurious points).
"""

import math
import random
import time

import numpy as np

from . import faces, tools
from .truth import FaceGrid

FAMILY = "static_pair"
KINDS = ("crossing", "tangent", "small_loops", "near_trap")
TOLERANCE = 1e-7
POINT_TOLERANCE = 1e-9
SLACK = 1e-9


class StaticScenario:
    def __init__(self, seed, profile):
        self.seed = seed
        self.profile = profile
        self.kind = KINDS[seed % len(KINDS)]
        self.name = f"{FAMILY}_{self.kind}_seed{seed}"
        self.grid_nodes = 16000 if profile == "ci" else 40000
        self.contacts = []  # exact contact points (3-tuples)
        self.info = {}

    def describe(self):
        return {"kind": self.kind, "tool": self.tool.describe(), **self.info}


def _interior_point(rng, face):
    """A random (u, v) well inside face's domain, its point, unit normal and largest |curvature|."""
    u0, u1, v0, v1 = face.ParameterRange
    for _ in range(200):
        u = u0 + (u1 - u0) * rng.uniform(0.15, 0.85)
        v = v0 + (v1 - v0) * rng.uniform(0.15, 0.85)
        if not face.isPartOfDomain(u, v):
            continue
        n = face.normalAt(u, v)
        if n.Length < 0.5:
            continue
        k = max(abs(c) for c in face.curvatureAt(u, v))
        return (u, v), np.array(tuple(face.valueAt(u, v))), np.array(tuple(n)) / n.Length, k
    raise RuntimeError("no interior point with a normal")


def _face_for(rng, kind):
    if kind == "small_loops":
        return faces.bspline_sheet(rng, "bicubic") if rng.random() < 0.5 else faces.bumpy_torus(rng)
    if kind == "near_trap":
        return faces.analytic(rng, rng.choice(["sphere_poles", "cone_apex", "torus_seams", "cylinder_seam"]))
    pick = rng.random()
    if pick < 0.35:
        return faces.bspline_sheet(rng, rng.choice(["bicubic", "bspline", "rational"]))
    if pick < 0.5:
        return faces.bumpy_torus(rng)
    if pick < 0.7:
        return faces.analytic(rng, rng.choice(["sphere_poles", "cone_apex", "torus_seams", "cylinder_seam"]))
    return faces.solid_face(rng, rng.choice(["fillet", "loft", "revolution", "sweep", "body"]))


def make_scenario(seed, profile="ci"):
    rng = random.Random(f"{FAMILY}:{seed}")
    sc = StaticScenario(seed, profile)
    sc.face_a, sc.face_info = _face_for(rng, sc.kind)
    bb = sc.face_a.BoundBox
    diag = bb.DiagonalLength
    if sc.kind == "tangent":
        uv, p, n, k = _interior_point(rng, sc.face_a)
        r = min(0.25 * diag, 0.4 / max(k, 1e-9))
        side = rng.choice([-1.0, 1.0])
        sc.tool = tools.Sphere(p + side * r * n, r)
        sc.contacts = [tuple(p)]
        sc.info = {"contact_uv": list(uv), "radius": r, "side": side}
    elif sc.kind == "crossing":
        _, p, n, _ = _interior_point(rng, sc.face_a)
        r = rng.uniform(0.1, 0.35) * diag
        sc.tool = tools.Sphere(p + rng.uniform(-0.6, 0.6) * r * n, r)
    elif sc.kind == "small_loops":
        d = tools.unit(np.array([rng.gauss(0, 1) for _ in range(3)]))
        grid = FaceGrid(sc.face_a, sc.grid_nodes)
        g = grid.P @ d
        peaks = _local_maxima(grid, g)
        top = sorted(peaks, reverse=True)
        # The plane halfway across the first clear gap (over 8 cells) below the second-highest
        # bump, so the caps of the bumps above it are cut and none is grazed.
        gap = 8 * grid.h
        k = next((k for k in range(rng.randint(2, 3), min(len(top), 8)) if top[k - 1] - top[k] > gap), None)
        if k is None:
            k = len(top)
            level = top[-1] - gap
        else:
            level = 0.5 * (top[k - 1] + top[k])
        centre = np.array(tuple(bb.Center))
        centre = centre + (level - centre @ d) * d
        sc.tool = tools.Plane(centre, d, 3 * diag)
        sc.info = {"direction": d.tolist(), "peaks": [float(x) for x in top[:6]], "level": float(level)}
    else:  # near_trap
        trap = np.array(sc.face_info["trap"])
        r = rng.uniform(0.2, 0.4) * diag
        d = tools.unit(np.array([rng.gauss(0, 1) for _ in range(3)]))
        grid_h = diag / math.sqrt(sc.grid_nodes)
        miss = rng.uniform(2, 10) * grid_h * rng.choice([-1, 1])
        sc.tool = tools.Sphere(trap + (r + miss) * d, r)
        sc.info = {"miss": miss, "radius": r}
    return sc


def _neighbours(grid):
    """Index arrays of the 8 neighbours of every node (wrapping where the grid wraps; -1 where
    there is none)."""
    nu, nv = grid.nu_nodes, grid.nv_nodes
    I, J = np.meshgrid(np.arange(nu), np.arange(nv), indexing="ij")
    out = []
    for di in (-1, 0, 1):
        for dj in (-1, 0, 1):
            if di == dj == 0:
                continue
            i, j = I + di, J + dj
            i = i % nu if grid.wrap_u else np.where((i < 0) | (i >= nu), -1, i)
            j = j % nv if grid.wrap_v else np.where((j < 0) | (j >= nv), -1, j)
            out.append((i, j))
    return out


def _local_minima_mask(grid, a):
    """Nodes inside the domain where a is not above any neighbour inside the domain."""
    mask = grid.inside.copy()
    for i, j in _neighbours(grid):
        ok = (i >= 0) & (j >= 0)
        ii, jj = np.where(ok, i, 0), np.where(ok, j, 0)
        other = np.where(ok & grid.inside[ii, jj], a[ii, jj], np.inf)
        mask &= a <= other
    return mask


def _local_maxima(grid, g):
    m = _local_minima_mask(grid, -g)
    return [float(x) for x in g[m]]


def _tangent(sc, face, uv):
    """True if the tool's level set is tangent to A at A(uv): A's normal along the gradient of
    the tool's f (central differences). A minimum of |f| that slid onto a crossing curve is not."""
    n = face.normalAt(float(uv[0]), float(uv[1]))
    if n.Length == 0:
        return True  # a pole or apex: no normal to compare, keep the point
    p = np.array(tuple(face.valueAt(float(uv[0]), float(uv[1]))))
    h = 1e-6 * max(1.0, float(np.abs(p).max()))
    grad = np.array([(sc.tool.f((p + h * e)[None, :], 0.0)[0] - sc.tool.f((p - h * e)[None, :], 0.0)[0]) / (2 * h)
                     for e in np.eye(3)])
    n = np.array(tuple(n)) / n.Length
    return float(np.linalg.norm(np.cross(n, grad / np.linalg.norm(grad)))) < 1e-5


def contact_truth(sc, grid, f_nodes):
    """Contact points by refining the grid's local minima of |f| of one sign (see the module
    docstring): a list of 3-tuples, and how many candidates were refined."""
    from scipy.optimize import minimize

    a = np.abs(f_nodes)
    cand = _local_minima_mask(grid, a) & (a < 3 * grid.h)
    # A minimum next to a sign change is a curve, not a point.
    s = f_nodes > 0
    for i, j in _neighbours(grid):
        ok = (i >= 0) & (j >= 0)
        ii, jj = np.where(ok, i, 0), np.where(ok, j, 0)
        cand &= ~(ok & (s[ii, jj] != s))
    face = sc.face_a
    u0, u1, v0, v1 = face.ParameterRange
    found = []
    nodes = np.argwhere(cand)
    for i, j in nodes[:40]:
        u, v = grid.us[i], grid.vs[j]

        def fun(x):
            p = np.array(tuple(face.valueAt(float(x[0]), float(x[1]))))
            return float(sc.tool.f(p[None, :], 0.0)[0]) ** 2

        best = minimize(fun, [u, v], method="L-BFGS-B", bounds=[(u0, u1), (v0, v1)],
                        options={"ftol": 1e-30, "gtol": 1e-20, "maxiter": 400})
        best = minimize(fun, best.x, method="Nelder-Mead",
                        options={"xatol": 1e-14, "fatol": 1e-32, "maxiter": 2000})
        if math.sqrt(best.fun) < 1e-10 and face.isPartOfDomain(*best.x) and _tangent(sc, face, best.x):
            p = tuple(face.valueAt(*best.x))
            if all(math.dist(p, q) > 1e-6 for q in found):
                found.append(p)
    return found, len(nodes)


def run(seed, profile="ci"):
    """Builds and checks one static scenario: a JSON-able dict like checker.check_scenario's."""
    import Tracer

    out = {"name": f"{FAMILY}_seed{seed}", "family": FAMILY, "seed": seed, "profile": profile,
           "exception": None, "frames": 1, "checked_frames": 0, "wrong_frames": [], "n_wrong": 0,
           "unverified_frames": 0, "flagged_frames": [], "worst_dev": 0.0, "cpu_tracker": 0.0,
           "cpu_truth": 0.0, "fallbacks": None, "missed_points": [], "spurious_points": [],
           "contacts_expected": 0, "contacts_reported": 0, "complete": None}
    try:
        sc = make_scenario(seed, profile)
    except Exception as e:  # noqa: BLE001
        out["exception"] = {"type": "ScenarioError", "message": f"{type(e).__name__}: {e}"}
        out["passed"] = False
        return out
    out["name"] = sc.name
    out["scenario"] = {"face": sc.face_info, **sc.describe()}
    c0 = time.process_time()
    try:
        import warnings

        with warnings.catch_warnings(record=True):
            warnings.simplefilter("always")
            res = Tracer.curves.intersect(sc.face_a, sc.tool.face, tolerance=TOLERANCE)
    except Exception as e:  # noqa: BLE001 - every failure is a finding
        out["cpu_tracker"] = time.process_time() - c0
        out["exception"] = {"type": type(e).__name__, "message": str(e)[:2000]}
        out["passed"] = False
        return out
    out["cpu_tracker"] = time.process_time() - c0
    out["complete"] = bool(getattr(res, "complete", True))
    c1 = time.process_time()
    face = sc.face_a
    grid = FaceGrid(face, sc.grid_nodes)
    g = sc.tool.f(grid.P, 0.0)
    delta = 3.0 * grid.h
    # count(g - level): a tangent sphere touches A from outside (g >= 0 near the contact), so
    # only the level that lifts the sphere off (-delta) keeps the count; +delta cuts a small loop.
    levels = (0.0, -delta) if sc.kind == "tangent" else (0.0, -delta, delta)
    counts = [grid.count(g - lv) for lv in levels]
    closed = sum(1 for c in res if c.closed)
    got = (closed, len(res) - closed)
    if not any(c[2] for c in counts) and all(c[:2] == counts[0][:2] for c in counts):
        out["checked_frames"] = 1
        if tuple(counts[0][:2]) != got:
            out["wrong_frames"].append({"time": 0.0, "truth": list(counts[0][:2]), "tracker": list(got)})
    # every sample on both surfaces
    dev = 0.0
    for c in res:
        P = np.array([tuple(p) for p in c.points])
        if len(P):
            dev = max(dev, float(np.abs(sc.tool.f(P, 0.0)).max()))
        for (u, v), p in zip(c.uv, c.points):
            dev = max(dev, (face.valueAt(u, v) - p).Length)
    # contact points
    truth_points, candidates = contact_truth(sc, grid, g)
    expected = list(sc.contacts)
    for q in truth_points:
        if all(math.dist(q, e) > 1e-6 for e in expected):
            expected.append(q)
    reported = [tuple(pt.point) for pt in res.points]
    out["contacts_expected"], out["contacts_reported"] = len(expected), len(reported)
    for e in expected:
        err = min((math.dist(e, q) for q in reported), default=math.inf)
        if err > POINT_TOLERANCE:
            out["missed_points"].append({"point": list(e), "error": err if math.isfinite(err) else None})
    curve_pts = np.array([tuple(p) for c in res for p in c.points]) if len(res) else np.zeros((0, 3))
    for pt in res.points:
        q = np.array(tuple(pt.point))
        on_a = (face.valueAt(*pt.uv) - pt.point).Length
        on_b = abs(float(sc.tool.f(q[None, :], 0.0)[0]))
        near_curve = len(curve_pts) and float(np.linalg.norm(curve_pts - q, axis=1).min()) < 10 * TOLERANCE
        if max(on_a, on_b) > POINT_TOLERANCE or near_curve:
            out["spurious_points"].append({"point": q.tolist(), "on_a": on_a, "on_b": on_b})
    out["worst_dev"] = dev
    out["contact_candidates"] = candidates
    out["n_wrong"] = len(out["wrong_frames"]) + len(out["missed_points"]) + len(out["spurious_points"])
    out["cpu_truth"] = time.process_time() - c1
    out["passed"] = out["n_wrong"] == 0 and dev <= TOLERANCE + SLACK
    return out
