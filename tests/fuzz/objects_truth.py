"""The truth of the object families (objects.py) and their checker; nothing here uses Tracer's
results to decide what is true, nor `shape.section` (which loses pieces on lofts and
revolutions).

Everything is computed in A's own frame (A as given): at time t, B's points are carried there
by the scenario's relative motion (ObjectScenario.relative), so one Part shape of A serves
every frame; Tracer's samples (model coordinates) are carried there by A's motion.

- Every curve is found (BGrid): a grid on each face of B (nodes at about diag(B) / grid_div
  in 3D, in the face's domain by isPartOfDomain), its nodes classified by A.isInside at the
  frame's time (nodes outside A's box are outside). A grid edge whose two ends are classified
  differently is crossed by the true curve: a Tracer sample (or contact point) must lie within
  the edge's length plus half the local sample spacing of the segment. An edge without one is
  confirmed before it counts as missed: the iso-arc of B's face between its ends (a polyline of
  17 points of the face) must come within 1e-6 of A's shell (distToShape); isInside misjudges
  some points inside revolved B-spline solids, and such edges are only counted
  ('inside_misjudged').
- Every sample lies within the tolerance (+1e-9) of both shapes: |face(uv) - p| on the piece's
  own faces (A's face at uv_a, B's at uv_b), where uv is in the face's domain; otherwise (uv
  outside the domain, or the point farther than the tolerance from face(uv)) the distance to
  the shape's shell by distToShape decides. A wire's points that are no piece's sample are
  measured by distToShape too.
- First contact: the distance D(t) between the two shells (BRepExtrema through distToShape),
  from t0 towards t1 by safe steps D / vmax (vmax bounds the relative speed of B's points: the
  relative motion's speed at the corners of B's box), then bisected to 1e-13 of the run
  between the last time with D > 1e-10 and the first with D <= 1e-10. The bisection is called
  precise when D is resolved at 1e-8 of the run before the contact (D(tc - 1e-8) > 0.3 *
  rate * 1e-8, the rate measured at 1e-6): there Tracer's first contact must be within 1e-7.
- Wires: A and B are closed solids, so every curve of their intersection is closed: an open
  wire is wrong; a piece or wire with fewer than two distinct points is degenerate; two wires
  lying on each other (80 % of one's samples within 1e-5 of the other's polyline) are a
  duplicate; res.shape(i) must succeed at every frame.
"""

import math
import time

import numpy as np
from scipy.spatial import cKDTree

from .checker import timed_track
from .objects import _placement_matrix

SLACK = 1e-9
CONTACT_EPS = 1e-10
CONFIRM = 1e-6


def _vertex(p):
    import Part

    from .tools import vec

    return Part.Vertex(vec(p))


class BGrid:
    """Grid nodes on every face of B (B as given): `P` (N, 3), `edges` (E, 2) node indices, and
    per edge the face and parameters of its iso-arc (`arc`: face index, fixed-u flag, fixed
    parameter, from, to)."""

    def __init__(self, shape_b, div):
        bb = shape_b.BoundBox
        self.h = bb.DiagonalLength / div
        nodes, edges, arcs = [], [], []
        base = 0
        for k, face in enumerate(shape_b.Faces):
            u0, u1, v0, v1 = face.ParameterRange
            cu, cv = np.linspace(u0, u1, 7), np.linspace(v0, v1, 7)
            C = np.array([[tuple(face.valueAt(u, v)) for v in cv] for u in cu])
            lu = np.linalg.norm(np.diff(C, axis=0), axis=2).sum(axis=0).max()
            lv = np.linalg.norm(np.diff(C, axis=1), axis=2).sum(axis=1).max()
            nu = int(min(max(math.ceil(lu / self.h), 3), 160))
            nv = int(min(max(math.ceil(lv / self.h), 3), 160))
            us, vs = np.linspace(u0, u1, nu + 1), np.linspace(v0, v1, nv + 1)
            iu, iv = (u1 - u0) * 1e-9, (v1 - v0) * 1e-9
            P = np.array([[tuple(face.valueAt(u, v)) for v in vs] for u in us])
            inside = np.array([[face.isPartOfDomain(min(max(u, u0 + iu), u1 - iu), min(max(v, v0 + iv), v1 - iv))
                                for v in vs] for u in us])
            idx = base + np.arange((nu + 1) * (nv + 1)).reshape(nu + 1, nv + 1)
            for i in range(nu + 1):
                for j in range(nv + 1):
                    if i < nu and inside[i, j] and inside[i + 1, j]:
                        edges.append((idx[i, j], idx[i + 1, j]))
                        arcs.append((k, False, vs[j], us[i], us[i + 1]))
                    if j < nv and inside[i, j] and inside[i, j + 1]:
                        edges.append((idx[i, j], idx[i, j + 1]))
                        arcs.append((k, True, us[i], vs[j], vs[j + 1]))
            nodes.append(P.reshape(-1, 3))
            base += P.shape[0] * P.shape[1]
        self.P = np.concatenate(nodes)
        self.edges = np.array(edges, int).reshape(-1, 2)
        self.arcs = arcs
        self.length = np.linalg.norm(self.P[self.edges[:, 0]] - self.P[self.edges[:, 1]], axis=1)

    def arc_polyline(self, shape_b, e, n=16):
        """The iso-arc of edge e on B's face (B as given): (points (n+1, 3), sagitta bound)."""
        k, fixed_u, c, a, b = self.arcs[e]
        face = shape_b.Faces[k]
        ps = np.linspace(a, b, 2 * n + 1)
        pts = np.array([tuple(face.valueAt(c, s) if fixed_u else face.valueAt(s, c)) for s in ps])
        mids = pts[1::2]
        chord = 0.5 * (pts[0:-1:2] + pts[2::2])
        return pts[0::2], float(np.linalg.norm(mids - chord, axis=1).max())


def _in_polygon(x, y, poly, chunk=256):
    """Points (x, y) inside the closed polygon poly (M, 2): crossing number, vectorised."""
    px, py = poly[:, 0], poly[:, 1]
    qx, qy = np.roll(px, -1), np.roll(py, -1)
    out = np.zeros(len(x), bool)
    for k in range(0, len(x), chunk):
        X, Y = x[k:k + chunk, None], y[k:k + chunk, None]
        straddle = (py <= Y) != (qy <= Y)
        with np.errstate(divide="ignore", invalid="ignore"):
            xc = px + (Y - py) * (qx - px) / (qy - py)
        out[k:k + chunk] = (np.count_nonzero(straddle & (X < xc), axis=1) % 2) == 1
    return out


def _apply(R, o, P):
    return P @ R.T + o


def _to_local(R, o, P):
    return (P - o) @ R


class ObjectTruth:
    """Truth of one object scenario (see the module docstring)."""

    def __init__(self, sc):
        self.sc = sc
        self.a = sc.shape_a
        self.a_shell = sc.shape_a.Shells[0] if sc.shape_a.Shells else sc.shape_a
        self.b_shell = sc.shape_b.Shells[0] if sc.shape_b.Shells else sc.shape_b
        bb = sc.shape_a.BoundBox
        self.size = max(bb.DiagonalLength, sc.shape_b.BoundBox.DiagonalLength)
        self.a_lo = np.array([bb.XMin, bb.YMin, bb.ZMin]) - 1e-6
        self.a_hi = np.array([bb.XMax, bb.YMax, bb.ZMax]) + 1e-6
        self.grid = BGrid(sc.shape_b, sc.grid_div)
        self.vmax = self._vmax()
        import Part

        kinds = (Part.Plane, Part.Cylinder, Part.Sphere, Part.Cone, Part.Toroid)
        self.analytic = all(isinstance(f.Surface, kinds) for f in list(sc.shape_a.Faces) + list(sc.shape_b.Faces))
        # A ball (one spherical face, whole): its shell's distance from A's is the distance of
        # its centre from A's shell less its radius, a point-to-shape distance, which
        # BRepExtrema gets right where its shell-to-shell one does not (it called a ball and a
        # plane face 1.5e-4 apart where they were 1e-15 apart: obj_plate_sphere_poles:25).
        self.ball = None
        faces_b = sc.shape_b.Faces
        if len(faces_b) == 1 and isinstance(faces_b[0].Surface, Part.Sphere) and faces_b[0].Area > (
                1 - 1e-9) * 4 * math.pi * faces_b[0].Surface.Radius ** 2:
            c = faces_b[0].Surface.Center
            self.ball = (np.array([c.x, c.y, c.z]), faces_b[0].Surface.Radius)
        self.d_evals = 0
        self.common_evals = 0

    # ------------------------------------------------------------ motion

    def _vmax(self):
        bb = self.sc.shape_b.BoundBox
        corners = np.array([[x, y, z] for x in (bb.XMin, bb.XMax) for y in (bb.YMin, bb.YMax) for z in (bb.ZMin, bb.ZMax)])
        n = 800
        ts = np.linspace(self.sc.t0, self.sc.t1, n + 1)
        pos = np.array([_apply(*self.sc.relative(t), corners) for t in ts])
        dt = abs(self.sc.t1 - self.sc.t0) / n
        return 1.1 * float(np.linalg.norm(np.diff(pos, axis=0), axis=2).max()) / dt + 1e-12

    def b_at(self, t):
        """B's shell carried into A's frame at time t."""
        b = self.b_shell.copy()
        b.Placement = _placement_matrix(*self.sc.relative(t)).multiply(b.Placement)
        return b

    def distance(self, t):
        self.d_evals += 1
        if self.ball is not None:
            c = _apply(*self.sc.relative(t), self.ball[0][None, :])[0]
            return max(0.0, self.a_shell.distToShape(_vertex(c))[0] - self.ball[1])
        return self.a_shell.distToShape(self.b_at(t))[0]

    def overlap(self, t):
        """The volume A and B share at t (a boolean common: a witness of contact where
        BRepExtrema, on B-spline faces, reports overlapping shells as apart)."""
        self.common_evals += 1
        b = self.sc.shape_b.copy()
        b.Placement = _placement_matrix(*self.sc.relative(t)).multiply(b.Placement)
        try:
            return self.a.common(b).Volume
        except Exception:  # noqa: BLE001 - a failed boolean is no witness
            return 0.0

    def touching(self, t, d=None):
        """A and B meet at t: D <= 1e-10, or (D below 1e-3 of the size, where BRepExtrema can
        be wrong on B-spline faces) a common volume."""
        d = self.distance(t) if d is None else d
        if d <= CONTACT_EPS:
            return True
        return not self.analytic and d < 1e-3 * self.size and self.overlap(t) > 1e-13 * self.size ** 3

    # ------------------------------------------------------------ first contact

    def first_contact(self):
        """{'time', 'bracket', 'precise', 'rate', 'from_start', 'safe', 'evals'}; time None:
        no contact over the run."""
        sc = self.sc
        t0, t1 = sc.t0, sc.t1
        direction = 1.0 if t1 > t0 else -1.0
        span = abs(t1 - t0)
        out = {"time": None, "bracket": None, "precise": False, "rate": None, "from_start": False, "safe": True}
        d = self.distance(t0)
        if self.touching(t0, d):
            out.update(time=t0, from_start=True, precise=True, bracket=[t0, t0])
            return out
        t = t0
        hmin = 2e-4 * span
        hit = None
        for _ in range(600):
            step = d / self.vmax
            if step < hmin:
                step, out["safe"] = hmin, False
            tn = t + direction * step
            if (tn - t1) * direction >= 0:
                tn = t1
            dn = self.distance(tn)
            if self.touching(tn, dn):
                hit = (t, tn)
                break
            if tn == t1:
                break
            t, d = tn, dn
        else:
            out["safe"] = False
        if hit is None:
            return out
        lo, hi = hit
        for _ in range(60):
            if abs(hi - lo) < 1e-13 * max(1.0, span):
                break
            mid = 0.5 * (lo + hi)
            if self.touching(mid):
                hi = mid
            else:
                lo = mid
        out["time"], out["bracket"] = hi, [lo, hi]
        # BRepExtrema reports shells that overlap by less than about 1e-8 as apart, so the
        # bisection's hi can be late by that over the approach rate; D is smooth before the
        # contact: secant steps on D from there, towards D = 0, find the time where D is
        # resolved to 1e-9 or better.
        pts = []
        for f in (1e-3, 1e-4):
            tb = hi - direction * f * span
            if (tb - t0) * direction <= 0:
                return out
            pts.append((tb, self.distance(tb)))
        est, rate = None, None
        for _ in range(12):
            (ta, da), (tb, db) = pts[-2], pts[-1]
            if db == da:
                break
            rate = abs((db - da) / (tb - ta))
            if db <= 1e-7:
                # linear from here: the quadratic term is below (1e-7 / rate)^2 times D''
                est = tb + direction * db / rate
                break
            ts = tb - db * (tb - ta) / (db - da)
            if (ts - hi) * direction > 0:
                ts = hi  # never past the bisection's contact, where D can be wrong
            ds = self.distance(ts)
            if ds <= CONTACT_EPS:
                # at (or just past) the contact: a point just before it, where D is resolved
                for back in (1e-8, 1e-7, 1e-6):
                    tt = ts - direction * back / rate
                    dt_ = self.distance(tt)
                    if dt_ > CONTACT_EPS:
                        ts, ds = tt, dt_
                        break
            k = 0
            while ds <= CONTACT_EPS and k < 10:  # past the contact: back towards tb
                ts = tb + 0.5 * (ts - tb)
                ds = self.distance(ts)
                k += 1
            if ds <= CONTACT_EPS:
                break
            pts.append((ts, ds))
        out["rate"] = rate
        out["secant"] = est
        # BRepExtrema's distances are exact to rounding on analytic faces; on B-spline faces
        # (lofts, revolved profiles, fillets of them) they can be 1e-7 off, and the bisection's
        # lo with them (a loft's contact seen 1.5e-5 late): the secant's time is trusted to
        # d_err / rate, and hi stays an upper bound (D <= 1e-10 there: they touch).
        d_err = 1e-12 if self.analytic else 1e-7
        out["d_err"] = d_err
        if est is not None and rate and (hi - est) * direction >= -(CONTACT_EPS / rate + 1e-12 * span):
            out["time"] = est
            out["resolution"] = d_err / rate
            out["precise"] = bool(d_err / rate <= 5e-8)
        return out

    # ------------------------------------------------------------ classification

    def classify(self, t):
        """(nodes in A's frame at t, inside flags)."""
        Q = _apply(*self.sc.relative(t), self.grid.P)
        inside = np.zeros(len(Q), bool)
        near = np.nonzero(((Q >= self.a_lo) & (Q <= self.a_hi)).all(axis=1))[0]
        if self.sc.a_region is not None:
            # a solid of revolution about z: inside its profile region in (r, z), exactly
            # (vectorised crossing number; the confirmation by distance below stays)
            X = Q[near]
            inside[near] = _in_polygon(np.hypot(X[:, 0], X[:, 1]), X[:, 2], self.sc.a_region)
            return Q, inside
        a = self.a
        from .tools import vec

        for i in near:
            inside[i] = a.isInside(vec(Q[i]), 1e-9, True)
        return Q, inside

    def confirm(self, t, e):
        """(distance from edge e's iso-arc on B to A's shell at t, the nearest point, sagitta)."""
        import Part

        from .tools import vec

        pts, sag = self.grid.arc_polyline(self.sc.shape_b, e)
        Q = _apply(*self.sc.relative(t), pts)
        poly = Part.makePolygon([vec(q) for q in Q])
        d, pairs, _ = poly.distToShape(self.a_shell)
        x = np.array(tuple(pairs[0][0])) if pairs else 0.5 * (Q[0] + Q[-1])
        return d, x, sag


    def missed_crossings(self, t, S, spacing, budget=12):
        """The crossing grid edges at time t without a sample of S (points in A's frame, with
        their local spacings) within the edge's length plus half the spacing: (missed: one
        dict per confirmed edge, None past the budget of confirmations; touches: points of
        edges with an end within 10 tolerances of A's shell; edges that isInside misjudged;
        crossing edges)."""
        grid = self.grid
        Q, inside = self.classify(t)
        E = grid.edges
        cross = np.nonzero(inside[E[:, 0]] != inside[E[:, 1]])[0]
        stree = cKDTree(S) if len(S) else None
        smax = float(spacing.max()) if len(spacing) else 0.0
        missed, touches, misjudged = [], [], 0
        for e in cross:
            a_, b_ = Q[E[e, 0]], Q[E[e, 1]]
            L = float(grid.length[e])
            if stree is not None:
                idx = stree.query_ball_point(0.5 * (a_ + b_), 1.5 * L + 0.5 * smax + 1e-12)
                if idx:
                    idx = np.array(idx)
                    if np.any(_point_segment(S[idx], a_, b_) <= L + 0.5 * spacing[idx] + 1e-12):
                        continue
            if len(missed) >= budget:
                missed.append(None)  # counted, not confirmed (budget)
                continue
            dist, x, sag = self.confirm(t, e)
            if dist > CONFIRM + sag:
                misjudged += 1
                continue
            # An end within 10 tolerances of A's shell: a touch within the tolerance (a tangency
            # at this very time), not a curve across the edge: counted apart.
            ends = [self.a_shell.distToShape(_vertex(p))[0] for p in (a_, b_)]
            if min(ends) <= 10 * self.sc.tolerance:
                touches.append(x)
                continue
            near = float(stree.query(x)[0]) if stree is not None else math.inf
            missed.append({"b_face": grid.arcs[e][0], "point": x.tolist(), "edge_length": L, "nearest_sample": near,
                           "arc_distance": dist})
        return missed, touches, misjudged, int(len(cross))


# ------------------------------------------------------------ checker


def _spacing(P, closed):
    """Local sample spacing at each sample: the longer of its two neighbouring chords."""
    n = len(P)
    if n < 2:
        return np.zeros(n)
    seg = np.linalg.norm(np.diff(P, axis=0), axis=1)
    if closed:
        seg = np.append(seg, np.linalg.norm(P[0] - P[-1]))
        prev = np.roll(seg, 1)
        return np.maximum(seg, prev)
    s = np.zeros(n)
    s[:-1] = seg
    s[1:] = np.maximum(s[1:], seg)
    return s


def _point_segment(X, a, b):
    ab = b - a
    L2 = float(ab @ ab)
    if L2 == 0:
        return np.linalg.norm(X - a, axis=1)
    s = np.clip((X - a) @ ab / L2, 0, 1)
    return np.linalg.norm(X - (a + s[:, None] * ab), axis=1)


def _contact_points(frame):
    out = []
    for p in getattr(frame, "points", None) or []:
        q = getattr(p, "point", p)
        try:
            out.append((float(q.x), float(q.y), float(q.z)))
        except AttributeError:
            pass
    return out


class _SurfaceCheck:
    """Deviation of samples from one shape (in its own frame): per piece face, then the shell."""

    def __init__(self, shape, tol):
        self.shape = shape
        self.shell = shape.Shells[0] if shape.Shells else shape
        self.tol = tol
        self.dist_calls = 0

    def deviation(self, face_index, uv, P, budget=40):
        """Largest distance (an upper bound where it is within tol) of the points P (own frame)
        from the shape, and how many exceeded tol."""
        face = self.shape.Faces[face_index]
        u0, u1, v0, v1 = face.ParameterRange
        du, dv = (u1 - u0) * 1e-9, (v1 - v0) * 1e-9
        F = np.array([tuple(face.valueAt(u, v)) if np.isfinite(u) and np.isfinite(v) else (np.inf,) * 3
                      for u, v in uv])
        d = np.linalg.norm(F - P, axis=1)
        d[~np.isfinite(d)] = np.inf
        periodic_u, periodic_v = face.Surface.isUPeriodic(), face.Surface.isVPeriodic()
        for k, (u, v) in enumerate(uv):
            if d[k] > self.tol:
                continue
            out = (not periodic_u and not u0 - du <= u <= u1 + du) or (not periodic_v and not v0 - dv <= v <= v1 + dv)
            if not out and not face.isPartOfDomain(u, v):
                out = True
            if out:
                d[k] = np.inf  # decided by the shell below
        bad = np.nonzero(d > self.tol)[0]
        for k in bad[:budget]:
            self.dist_calls += 1
            d[k] = self.shell.distToShape(_vertex(P[k]))[0]
        if len(bad) > budget:
            d[bad[budget:]] = np.nan  # not measured: counted as over
        n_over = int(np.count_nonzero(~(d <= self.tol)))
        finite = d[np.isfinite(d)]
        return (float(finite.max()) if len(finite) else 0.0), n_over

    def point_distance(self, P):
        self.dist_calls += len(P)
        return np.array([self.shell.distToShape(_vertex(p))[0] for p in P])


def check_object_scenario(sc):
    """Tracks the object scenario and checks it; a JSON-able dict (see the module docstring;
    the keys are explained in summary_objects_table)."""
    import Tracer

    tol = sc.tolerance + SLACK
    out = {"name": sc.name, "family": sc.family, "seed": sc.seed, "profile": sc.profile, "objects": True,
           "variant": sc.variant, "tool": sc.b_kind, "solid": sc.a_kind, "motion": sc.motion_kind,
           "tolerance": sc.tolerance, "exception": None, "frames": len(sc.times), "checked_frames": 0,
           "wrong_frames": [], "flagged_frames": [], "n_wrong": 0, "unverified_frames": 0,
           "missed_frames": 0, "off_surface_frames": 0, "open_wire_frames": 0, "degenerate_frames": 0,
           "duplicate_frames": 0, "shape_errors": 0, "inside_misjudged": 0, "worst_dev": 0.0,
           "samples": 0, "first_contact": None, "cpu_tracker": 0.0, "cpu_truth": 0.0, "stats": None,
           "fallbacks": None, "scenario": sc.describe()}
    c_truth = time.process_time()
    truth = ObjectTruth(sc)
    fc = truth.first_contact()
    times = list(sc.times)
    if sc.first_contact_frame and fc["time"] is not None and not fc["from_start"] and fc["time"] not in times:
        times = sorted(set(times) | {fc["time"]}, reverse=sc.t0 > sc.t1)
        sc.event_frames = sorted(set(sc.event_frames) | {fc["time"]})
        out["frames"] = len(times)
    out["times"] = times
    out["cpu_truth"] += time.process_time() - c_truth

    def track():
        fa, fb = sc.fields()
        a, b = sc.shape_a, sc.shape_b  # (solids of one face too take the object form)
        tr = Tracer.Tracker(a, b, fieldA=fa, fieldB=fb, t0=sc.t0, t1=sc.t1, tolerance=sc.tolerance)
        return tr.run(times=times)

    res = timed_track(out, track)
    if res is None:
        return out

    c1 = time.process_time()
    # first contact
    tracer_fc = res.first_contact
    fcr = dict(fc, tracer=tracer_fc, error=None, ok=None)
    if fc["time"] is None and tracer_fc is None:
        fcr["ok"] = True
    elif fc["time"] is None or tracer_fc is None:
        # one says contact, the other not: decided by D at the claimed time
        if tracer_fc is not None:
            fcr["d_at_tracer"] = truth.distance(tracer_fc)
            fcr["ok"] = not fc["safe"] and fcr["d_at_tracer"] <= 1e-7
        else:
            fcr["ok"] = False
    else:
        fcr["error"] = abs(tracer_fc - fc["time"])
        if fc["precise"]:
            fcr["ok"] = fcr["error"] <= 1e-7 + fc.get("resolution", 0.0)
        else:
            # not resolved at 1e-7: the truth's bracket widened by what D resolves
            fcr["ok"] = fcr["error"] <= 1e-5
        if not fcr["ok"] and (tracer_fc - fc["time"]) * (sc.t1 - sc.t0) < 0:
            # Tracer's contact comes first: the truth's scan may have stepped over it (a short
            # contact, or BRepExtrema calling overlapping B-spline shells apart). A witness:
            # they meet just after Tracer's time and not just before it.
            delta = 2e-7 * abs(sc.t1 - sc.t0)
            step = delta if sc.t1 > sc.t0 else -delta
            fcr["d_at_tracer"] = truth.distance(tracer_fc)
            after, before = truth.touching(tracer_fc + step), truth.touching(tracer_fc - step)
            fcr["witness"] = [before, after]
            if after and not before:
                fcr["ok"] = True
                fcr["note"] = "the truth's scan stepped over this contact (witnessed at Tracer's time +- 2e-7)"
            elif res.first_contact_point is not None:
                # A touch leaves no common volume to witness it: Tracer's contact point lies on
                # both shells at Tracer's time (point-to-shape distances, which BRepExtrema gets
                # right where its shell-to-shell distance of B-spline faces is off by 1e-5).
                Ra, oa = sc.motion_a.rigid(tracer_fc)  # into A's frame, where b_at puts B
                q = res.first_contact_point
                v = _vertex(_to_local(Ra, oa, np.array([[q.x, q.y, q.z]]))[0])
                da = truth.a_shell.distToShape(v)[0]
                db = truth.b_at(tracer_fc).distToShape(v)[0]
                fcr["point_witness"] = [da, db]
                if max(da, db) <= tol:
                    fcr["ok"] = True
                    fcr["note"] = "Tracer's contact point lies on both shells at its time (the truth's distance was off)"
    out["first_contact"] = fcr

    check_a = _SurfaceCheck(sc.shape_a, tol)
    check_b = _SurfaceCheck(sc.shape_b, tol)
    grid = truth.grid
    for i, frame in enumerate(res.frames):
        t = frame.time
        Ra, oa = sc.motion_a.rigid(t)
        Rb, ob = sc.motion_b.rigid(t)
        problems = {}
        detail = {}
        verified = bool(getattr(frame, "verified", True))
        if not verified:
            out["unverified_frames"] += 1
        loops = frame.loops
        wires = frame.wires
        # -- samples on both shapes
        dev = 0.0
        over = 0
        piece_pts = []
        degenerate = 0
        for lp in loops:
            P = np.asarray(lp.array, float).reshape(-1, 3)
            if len(P) == 0:
                degenerate += 1
                continue
            piece_pts.append(P)
            if len(P) < 2 or np.linalg.norm(P - P[0], axis=1).max() <= 1e-12:
                degenerate += 1
            ia, ib = lp.faces
            da, na = check_a.deviation(ia, np.asarray(lp.uv_a_array, float), _to_local(Ra, oa, P))
            db, nb = check_b.deviation(ib, np.asarray(lp.uv_b_array, float), _to_local(Rb, ob, P))
            dev = max(dev, da, db)
            over += na + nb
            out["samples"] += len(P)
        all_pts = np.concatenate(piece_pts) if piece_pts else np.zeros((0, 3))
        tree = cKDTree(all_pts) if len(all_pts) else None
        wire_pts = []
        open_wires = 0
        for w in wires:
            W = np.asarray(w.array, float).reshape(-1, 3)
            wire_pts.append((W, bool(w.closed)))
            if not w.closed:
                open_wires += 1
            if len(W) < 2 or np.linalg.norm(W - W[0], axis=1).max() <= 1e-12:
                degenerate += 1
            if len(W) and tree is not None:
                dd, _ = tree.query(W)
                extra = W[dd > 1e-12]
            else:
                extra = W
            if len(extra):
                ex = extra[:20]
                da = check_a.point_distance(_to_local(Ra, oa, ex))
                db = check_b.point_distance(_to_local(Rb, ob, ex))
                dev = max(dev, float(da.max()), float(db.max()))
                over += int(np.count_nonzero((da > tol) | (db > tol)))
        out["worst_dev"] = max(out["worst_dev"], dev)
        if over:
            problems["off_surface"] = over
            detail["deviation"] = dev
        if open_wires:
            problems["open_wires"] = open_wires
        if degenerate:
            problems["degenerate_pieces"] = degenerate
        # -- duplicates: a wire lying on another
        dup = 0
        for j in range(len(wire_pts)):
            for k in range(len(wire_pts)):
                Wj, Wk = wire_pts[j][0], wire_pts[k][0]
                if j == k or len(Wj) < 3 or len(Wk) < 2:
                    continue
                if np.linalg.norm(Wj.mean(axis=0) - Wk.mean(axis=0)) > 0.5 * truth.size:
                    continue
                tk = cKDTree(Wk)
                _, m = tk.query(Wj)
                d1 = np.linalg.norm(Wj - Wk[m], axis=1)
                for s in (-1, 1):
                    nb = np.clip(m + s, 0, len(Wk) - 1)
                    a_, b_ = Wk[m], Wk[nb]
                    ab = b_ - a_
                    L2 = np.maximum((ab * ab).sum(axis=1), 1e-300)
                    u = np.clip(((Wj - a_) * ab).sum(axis=1) / L2, 0, 1)
                    d1 = np.minimum(d1, np.linalg.norm(Wj - (a_ + u[:, None] * ab), axis=1))
                if np.mean(d1 <= 1e-5) > 0.8 and (len(Wj) < len(Wk) or (len(Wj) == len(Wk) and j > k)):
                    dup += 1
        if dup:
            problems["duplicate_wires"] = dup
        # -- shape
        try:
            res.shape(i)
        except Exception as e:  # noqa: BLE001
            out["shape_errors"] += 1
            problems["shape_error"] = f"{type(e).__name__}: {str(e)[:200]}"
        # -- every curve found
        samples = all_pts
        spacing = np.concatenate([_spacing(np.asarray(lp.array, float).reshape(-1, 3), lp.closed) for lp in loops]) \
            if loops else np.zeros(0)
        cps = _contact_points(frame)
        if cps:
            samples = np.concatenate([samples, np.array(cps)])
            spacing = np.concatenate([spacing, np.zeros(len(cps))])
        S = _to_local(Ra, oa, samples) if len(samples) else samples  # in A's frame
        missed, touches, misjudged, n_cross = truth.missed_crossings(t, S, spacing)
        out["inside_misjudged"] += misjudged
        if missed:
            # distinct places: misses within 3 grid spacings are one
            places = []
            for m in missed:
                if m and all(np.linalg.norm(np.array(m["point"]) - q) > 3 * grid.h for q in places):
                    places.append(np.array(m["point"]))
            problems["missed"] = max(1, len(places))
            detail["missed"] = [m for m in missed if m][:3]
            detail["missed_edges"] = len(missed)
        if touches:
            # not a wrong frame: the frame's contact point (frame.points) is expected there
            out["touch_frames"] = out.get("touch_frames", 0) + (0 if cps else 1)
            if not cps:
                out.setdefault("touches_unreported", []).append({"time": t, "point": touches[0].tolist()})
        out["checked_frames"] += 1
        if problems:
            for key, flag in (("missed", "missed_frames"), ("off_surface", "off_surface_frames"),
                              ("open_wires", "open_wire_frames"), ("degenerate_pieces", "degenerate_frames"),
                              ("duplicate_wires", "duplicate_frames")):
                if key in problems:
                    out[flag] += 1
            rec = {"time": t, "verified": verified, "problems": problems, "detail": detail,
                   "event_frame": t in sc.event_frames, "wires": len(wires), "closed": sum(1 for w in wires if w.closed),
                   "crossing_edges": n_cross}
            (out["wrong_frames"] if verified else out["flagged_frames"]).append(rec)
    out["n_wrong"] = len(out["wrong_frames"])
    out["cpu_truth"] += time.process_time() - c1
    out["distance_evals"] = truth.d_evals
    out["common_evals"] = truth.common_evals
    out["passed"] = (out["n_wrong"] == 0 and out["off_surface_frames"] == 0 and out["shape_errors"] == 0
                     and fcr["ok"] is not False)
    return out


def summary_objects_table(results, title=None):
    """Markdown, one row per object family: scenarios, passed, exceptions (timeouts apart),
    frames (checked), frames verified but wrong (the tracker says they are right), frames with
    a missed curve, with samples off a surface, with an open wire, with a degenerate piece,
    with a duplicate wire, res.shape(i) failures, unverified frames (wrong among them), first
    contacts wrong (of those checked precisely), worst deviation, CPU, fallbacks."""
    head = ("| family | scenarios | passed | exceptions | timeouts | frames | verified but wrong | missed | "
            "off surface | open wires | degenerate pieces | duplicates | shape() raised | unverified (wrong) | "
            "first contact wrong / precise | touch points not reported | worst deviation | CPU tracker mean (s) | "
            "CPU truth mean (s) | fallbacks |")
    lines = [f"# {title}", ""] if title else []
    lines += [head, "|" + "---|" * 20]
    rows = {}
    for r in results:
        rows.setdefault(r["family"], []).append(r)

    def row(name, rs):
        exc = sum(1 for r in rs if r.get("exception") and r["exception"]["type"] not in ("Timeout",))
        tmo = sum(1 for r in rs if r.get("exception") and r["exception"]["type"] == "Timeout")
        s = lambda k: sum(r.get(k, 0) or 0 for r in rs)  # noqa: E731
        flagged = sum(len(r.get("flagged_frames", [])) for r in rs)
        fcs = [r["first_contact"] for r in rs if r.get("first_contact")]
        fc_bad = sum(1 for f in fcs if f.get("ok") is False)
        fc_precise = sum(1 for f in fcs if f.get("precise"))
        dev = max((r.get("worst_dev", 0.0) for r in rs), default=0.0)
        cpu = [r.get("cpu_tracker", 0.0) for r in rs]
        cput = [r.get("cpu_truth", 0.0) for r in rs]
        fb = [r["fallbacks"] for r in rs if r.get("fallbacks") is not None]
        return (f"| {name} | {len(rs)} | {sum(1 for r in rs if r.get('passed'))} | {exc} | {tmo} | "
                f"{s('checked_frames')} | {s('n_wrong')} | {s('missed_frames')} | {s('off_surface_frames')} | "
                f"{s('open_wire_frames')} | {s('degenerate_frames')} | {s('duplicate_frames')} | {s('shape_errors')} | "
                f"{s('unverified_frames')} ({flagged}) | {fc_bad} / {fc_precise} | {s('touch_frames')} | {dev:.2g} | "
                f"{sum(cpu) / max(1, len(cpu)):.2f} | {sum(cput) / max(1, len(cput)):.2f} | {sum(fb) if fb else 0} |")

    for fam in rows:
        lines.append(row(fam, rows[fam]))
    lines.append(row("**all**", list(results)))
    return "\n".join(lines) + "\n"


def object_failure_classes(results):
    """Failed object scenarios grouped by their first problem's kind."""
    groups = {}
    for r in results:
        if r.get("passed"):
            continue
        if r.get("exception"):
            key = f"{r['exception']['type']}: {r['exception']['message'].splitlines()[0][:100]}"
        else:
            keys = []
            for w in r.get("wrong_frames", []) + r.get("flagged_frames", []):
                tag = "verified" if w["verified"] else "unverified"
                keys += [f"{k} ({tag})" for k in w["problems"]]
            if r.get("first_contact") and r["first_contact"].get("ok") is False:
                keys.append("first contact wrong")
            key = ", ".join(sorted(set(keys))) or "other"
        groups.setdefault(key, []).append(r["name"])
    return groups
