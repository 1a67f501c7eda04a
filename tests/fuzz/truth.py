"""The independent truth: curve counts of g(u, v) = f(A(u, v) + a(t), t) = 0 on a (u, v) grid.

Nothing here uses Tracer. Face A is sampled once with Part (face.Surface.value, or
face.valueAt where the two disagree) on a uniform grid of its ParameterRange, with cells
about square in 3D. The tool's exact signed distance f (tools.py) is evaluated on the grid
points with NumPy at each time.

Grid conventions:
- nodes (i, j) at (u_i, v_j); a direction whose first and last node columns coincide in 3D
  wraps (the face is closed across its seam: a cylinder, a torus, a loft), and the last
  column is dropped;
- a grid line (side of the box) whose nodes all coincide is degenerate (a sphere's pole, a
  cone's apex): it is not a boundary, and curves pass over it;
- inside mask: for faces trimmed inside their UV box (holes, fillet-cut corners), the nodes
  inside the face's wires, by Part's face.isPartOfDomain on a coarse grid refined to the
  full grid in the coarse cells where the answer changes (and their neighbours); a cell is
  in the domain when its four nodes are.

Counting (marching squares): the curve crosses every grid edge whose end values differ in
sign (g > 0 against g <= 0); inside a cell the crossings are paired (a saddle cell, four
crossings, is paired by the sign of the corners' mean, and counted as ambiguous). The curves
are the connected components of crossing edges; a component is open when one of its edges is
on the domain's boundary (an edge with one domain cell only; wrapped and degenerate sides are
not boundaries).

Stability: the count at time t is trusted only when the counts of the levels g = -delta and
g = +delta (delta = 3 grid cells in 3D; |grad f| = 1, so a level offset moves the curve by at
least delta on A) and of level 0 at t -+ dt (dt = delta / the tool's speed) are the same, and
no cell is ambiguous (a saddle cell, or an open component lying only on cells next to a
trimming edge: the mask's staircase there can cut a sliver off a curve that crosses the edge at
a shallow angle). A curve about to be born or to die, two curves about to merge or a curve
about to touch the boundary within that margin make the frame unstable, so grid resolution
cannot make a false alarm.
"""

import numpy as np

try:
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components
except ImportError:  # pragma: no cover - scipy is installed by scripts/setup.sh
    coo_matrix = connected_components = None


def _eval_points(face, us, vs):
    """(len(us), len(vs), 3) points of the face at the grid's parameters."""
    S = face.Surface
    u0, u1, v0, v1 = face.ParameterRange
    value = S.value
    for (u, v) in ((u0, v0), (0.5 * (u0 + u1), 0.3 * v0 + 0.7 * v1), (u1, v1)):
        a, b = value(u, v), face.valueAt(u, v)
        if (a - b).Length > 1e-12 * (1 + a.Length):
            value = face.valueAt
            break
    P = np.empty((len(us), len(vs), 3))
    for i, u in enumerate(us):
        row = P[i]
        for j, v in enumerate(vs):
            p = value(u, v)
            row[j, 0] = p.x
            row[j, 1] = p.y
            row[j, 2] = p.z
    return P


class FaceGrid:
    """The sampled face A: points `P` (nodes), `inside` mask, wrap flags, cell size `h`."""

    def __init__(self, face, nodes=40000):
        self.face = face
        u0, u1, v0, v1 = face.ParameterRange
        self.box = (u0, u1, v0, v1)
        # Cell aspect: lengths of the iso-lines on a coarse grid.
        cu, cv = np.linspace(u0, u1, 9), np.linspace(v0, v1, 9)
        C = _eval_points(face, cu, cv)
        lu = np.linalg.norm(np.diff(C, axis=0), axis=2).sum(axis=0).mean()
        lv = np.linalg.norm(np.diff(C, axis=1), axis=2).sum(axis=1).mean()
        lu, lv = max(lu, 1e-9), max(lv, 1e-9)
        nu = int(round(np.sqrt(nodes * lu / lv)))
        nu = min(max(nu, 24), max(24, nodes // 24))
        nv = min(max(int(round(nodes / nu)), 24), max(24, nodes // 24))
        self.us, self.vs = np.linspace(u0, u1, nu + 1), np.linspace(v0, v1, nv + 1)
        P = _eval_points(face, self.us, self.vs)
        L = float(np.linalg.norm(P.reshape(-1, 3).max(axis=0) - P.reshape(-1, 3).min(axis=0)))
        self.diag = L
        eps = 1e-7 * L
        self.wrap_u = bool(np.abs(P[0] - P[-1]).max() < eps)
        self.wrap_v = bool(np.abs(P[:, 0] - P[:, -1]).max() < eps)
        # Degenerate sides (all nodes one point): u = u0, u = u1, v = v0, v = v1.
        self.degenerate = {
            "u0": bool(np.ptp(P[0], axis=0).max() < eps), "u1": bool(np.ptp(P[-1], axis=0).max() < eps),
            "v0": bool(np.ptp(P[:, 0], axis=0).max() < eps), "v1": bool(np.ptp(P[:, -1], axis=0).max() < eps)}
        for side, sl in (("u0", np.s_[0, :]), ("u1", np.s_[-1, :]), ("v0", np.s_[:, 0]), ("v1", np.s_[:, -1])):
            if self.degenerate[side]:
                P[sl] = P[sl].mean(axis=0)  # exactly one point: one value, never a crossing
        self.inside = self._mask(face, self.us, self.vs)
        if self.wrap_u:
            P, self.inside = P[:-1], self.inside[:-1]
        if self.wrap_v:
            P, self.inside = P[:, :-1], self.inside[:, :-1]
        self.P = P
        self.nu_nodes, self.nv_nodes = P.shape[:2]
        self.cu = nu  # cells in u (with wrap, the last connects to column 0)
        self.cv = nv
        du = np.linalg.norm(np.diff(P, axis=0), axis=2)
        dv = np.linalg.norm(np.diff(P, axis=1), axis=2)
        self.h = float(max(du.max(initial=0), dv.max(initial=0)))
        self._prepare()

    # ------------------------------------------------------------ mask

    def _mask(self, face, us, vs):
        """Node mask of the face's domain (all True for a face whose wires are its UV box)."""
        n_u, n_v = len(us), len(vs)
        u0, u1, v0, v1 = self.box
        iu, iv = (u1 - u0) * 1e-9, (v1 - v0) * 1e-9

        def inside(i, j):
            u = min(max(us[i], u0 + iu), u1 - iu)
            v = min(max(vs[j], v0 + iv), v1 - iv)
            return face.isPartOfDomain(u, v)

        k = 6
        ci = list(range(0, n_u, k)) + ([n_u - 1] if (n_u - 1) % k else [])
        cj = list(range(0, n_v, k)) + ([n_v - 1] if (n_v - 1) % k else [])
        coarse = np.array([[inside(i, j) for j in cj] for i in ci])
        self.trimmed = not (coarse.all() and len(face.Wires) == 1)
        if not self.trimmed:
            return np.ones((n_u, n_v), bool)
        mask = np.zeros((n_u, n_v), bool)
        known = np.zeros((n_u, n_v), bool)
        # Coarse cells whose corners disagree, and their neighbours, are refined node by node;
        # the others take their corners' common value.
        mixed = np.zeros((len(ci) - 1, len(cj) - 1), bool)
        for a in range(len(ci) - 1):
            for b in range(len(cj) - 1):
                c = coarse[a:a + 2, b:b + 2]
                mixed[a, b] = c.any() and not c.all()
        grow = mixed.copy()
        grow[1:] |= mixed[:-1]
        grow[:-1] |= mixed[1:]
        grow[:, 1:] |= grow[:, :-1].copy()
        grow[:, :-1] |= grow[:, 1:].copy()
        if len(face.Wires) > 1 and not mixed.any():
            grow[:] = True  # a hole smaller than a coarse cell: refine everywhere
        for a in range(len(ci) - 1):
            for b in range(len(cj) - 1):
                i_lo, i_hi, j_lo, j_hi = ci[a], ci[a + 1], cj[b], cj[b + 1]
                if grow[a, b]:
                    for i in range(i_lo, i_hi + 1):
                        for j in range(j_lo, j_hi + 1):
                            if not known[i, j]:
                                mask[i, j] = inside(i, j)
                                known[i, j] = True
                else:
                    block = ~known[i_lo:i_hi + 1, j_lo:j_hi + 1]
                    mask[i_lo:i_hi + 1, j_lo:j_hi + 1][block] = bool(coarse[a, b])
                    known[i_lo:i_hi + 1, j_lo:j_hi + 1] = True
        return mask

    # ------------------------------------------------------------ counting

    def _prepare(self):
        Nu, Nv, Cu, Cv = self.nu_nodes, self.nv_nodes, self.cu, self.cv
        self.iu0 = np.arange(Cu)
        self.iu1 = (self.iu0 + 1) % Nu
        self.jv0 = np.arange(Cv)
        self.jv1 = (self.jv0 + 1) % Nv
        ins = self.inside
        a = ins[self.iu0][:, self.jv0] & ins[self.iu1][:, self.jv0] & ins[self.iu0][:, self.jv1] & ins[self.iu1][:, self.jv1]
        self.active = a
        # Edge ids: u-edge (i, j), i < Cu, j < Nv: i * Nv + j; v-edge (i, j), i < Nu, j < Cv:
        # Cu * Nv + i * Cv + j.
        self.n_uedges = Cu * Nv
        I, J = np.meshgrid(self.iu0, self.jv0, indexing="ij")
        self.cell_edges = np.stack([
            I * Nv + J,                              # bottom: u-edge (i, j)
            I * Nv + self.jv1[J],                    # top: u-edge (i, j + 1)
            self.n_uedges + I * Cv + J,              # left: v-edge (i, j)
            self.n_uedges + self.iu1[I] * Cv + J,    # right: v-edge (i + 1, j)
        ], axis=-1)
        # Boundary edges: in exactly one domain cell.
        n_edges = self.n_uedges + Nu * Cv
        count = np.zeros(n_edges, int)
        for k in range(4):
            np.add.at(count, self.cell_edges[..., k][a], 1)
        # bottom and top of the same cell are one edge when Cv == 1 (never here: Cv >= 24)
        self.boundary = count == 1
        # Rim cells of a trimmed face: domain cells with a cell outside the domain among their
        # eight neighbours (the sides of the UV box are not a rim: they are straight grid
        # lines). There the mask is a staircase, and a curve crossing the trimming edge at a
        # shallow angle can leave the domain at one notch and come back at the next, which
        # makes a sliver component of a few cells that the face does not have.
        rim = np.zeros_like(a)
        if self.trimmed:
            outside = ~a
            for di in (-1, 0, 1):
                for dj in (-1, 0, 1):
                    if di or dj:
                        rim |= self._shifted(outside, di, dj)
            rim &= a
        self.rim = rim

    def _shifted(self, cells, di, dj):
        """cells[i + di, j + dj] at every cell (i, j), wrapped where the face wraps, False
        beyond an unwrapped side."""
        out = np.zeros_like(cells)
        Cu, Cv = cells.shape
        src_i = np.arange(Cu) + di
        src_j = np.arange(Cv) + dj
        if self.wrap_u:
            src_i %= Cu
        if self.wrap_v:
            src_j %= Cv
        ok_i = (src_i >= 0) & (src_i < Cu)
        ok_j = (src_j >= 0) & (src_j < Cv)
        out[np.ix_(ok_i, ok_j)] = cells[np.ix_(src_i[ok_i], src_j[ok_j])]
        return out

    def count(self, g):
        """(closed, open, ambiguous) components of the zero set of the node values g; an open
        component that lies on rim cells only (a sliver at a trimming edge, see _prepare) is
        counted as open and also as ambiguous, so the frame is not trusted."""
        s = g > 0
        cross_u = s[self.iu0, :] != s[self.iu1, :]          # (Cu, Nv)
        cross_v = s[:, self.jv0] != s[:, self.jv1]          # (Nu, Cv)
        sides = (cross_u[:, self.jv0], cross_u[:, self.jv1], cross_v[self.iu0, :], cross_v[self.iu1, :])
        ci, cj = np.nonzero((sides[0] | sides[1] | sides[2] | sides[3]) & self.active)
        if len(ci) == 0:
            return 0, 0, 0
        f = np.stack([x[ci, cj] for x in sides], axis=1)
        e = self.cell_edges[ci, cj]
        nn = f.sum(axis=1)
        pairs = []
        on_rim = []  # per pair: its cell is a rim cell
        two = nn == 2
        if two.any():
            order = np.argsort(~f[two], axis=1, kind="stable")[:, :2]
            ee = np.take_along_axis(e[two], order, axis=1)
            pairs.append(ee)
            on_rim.append(self.rim[ci[two], cj[two]])
        four = nn == 4
        ambiguous = int(four.sum())
        if ambiguous:
            i4, j4 = ci[four], cj[four]
            i1, j1 = self.iu1[i4], self.jv1[j4]
            centre = 0.25 * (g[i4, j4] + g[i1, j4] + g[i4, j1] + g[i1, j1])
            ac = (centre > 0) == s[i4, j4]
            e4 = e[four]
            # ac: corners a and c joined through the centre: (bottom, right), (top, left);
            # else (bottom, left), (top, right).
            p1 = np.where(ac[:, None], e4[:, [0, 3]], e4[:, [0, 2]])
            p2 = np.where(ac[:, None], e4[:, [1, 2]], e4[:, [1, 3]])
            pairs += [p1, p2]
            on_rim += [self.rim[i4, j4]] * 2
        pairs = np.concatenate(pairs)
        on_rim = np.concatenate(on_rim) if on_rim else np.zeros(0, bool)
        ids, inv = np.unique(pairs, return_inverse=True)
        inv = inv.reshape(-1, 2)
        m = len(ids)
        graph = coo_matrix((np.ones(len(inv)), (inv[:, 0], inv[:, 1])), shape=(m, m))
        ncomp, labels = connected_components(graph, directed=False)
        open_labels = np.unique(labels[self.boundary[ids]])
        n_open = len(open_labels)
        if self.trimmed and len(on_rim):
            off_rim = np.unique(labels[inv[~on_rim, 0]])
            ambiguous += int(np.count_nonzero(~np.isin(open_labels, off_rim)))
        return ncomp - n_open, n_open, ambiguous


class Truth:
    """Counts and stability of a scenario's curves at any time (see the module docstring)."""

    def __init__(self, scenario, grid=None):
        self.sc = scenario
        self.grid = grid or FaceGrid(scenario.face_a, scenario.grid_nodes)
        self.delta = 3.0 * self.grid.h
        speed = max(scenario.tool.speed if not scenario.tool_frozen else 0.0,
                    float(np.linalg.norm(scenario.a_velocity)))
        self.dt = self.delta / speed if speed > 0 else 0.0

    def values(self, t):
        P = self.grid.P
        if self.sc.tool_frozen:
            P = P + self.sc.a_offset(t)
        return self.sc.tool_f(P, t)

    def at(self, t):
        """((closed, open) at level 0, stable, reason)."""
        g = self.values(t)
        c0 = self.grid.count(g)
        counts = [c0, self.grid.count(g - self.delta), self.grid.count(g + self.delta)]
        if self.dt > 0:
            counts += [self.grid.count(self.values(t - self.dt)), self.grid.count(self.values(t + self.dt))]
        base = c0[:2]
        if any(c[2] for c in counts):
            return base, False, "ambiguous cell"
        if any(c[:2] != base for c in counts):
            return base, False, "levels " + " ".join(f"{c[0]}+{c[1]}" for c in counts)
        return base, True, ""
