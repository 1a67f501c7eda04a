"""Three deforming faces: the intersection curves of each pair and the triple points where all
three meet, over [t0, t1]. Made by `Tracer.Tracker(faceA, faceB, faceC=..., fieldC=...)`.

    tr = Tracer.Tracker(a, b, faceC=c, fieldA=..., fieldB=..., fieldC=..., t0=0, t1=1)
    res = tr.run(frames=101)
    f = res.frames[i]
    f.loops                  # every curve of the three pairs; loop.pair is ('A', 'B'), ...
    f.triple_points          # .point (FreeCAD.Vector), .uv_a, .uv_b, .uv_c (faces' parameters)
    res.events               # pair events (event.pair) and 'triple_create' / 'triple_annihilate'

The pairs are tracked by the two-face tracker, each with its own events; the triple points by
marching the curve T = {X = X^ = X~} in (s, s^, s~, t), with pairs created and annihilated
where [N N^ N~] = 0 (the curve of two faces touches the third), found by the subdivision
solver on the 7x7 system. The pairs' curves share the triple points as common vertices: each
curve through a triple point has that exact point among its samples (`loop.vertices`: their
indices), and `res.shape(i)` splits the fitted edges there, the three pairs' edges meeting in
one vertex per triple point.
"""

from .. import _core
from .errors import GeometryKernelError, InvalidInputError
from .shapes import face_of, surface_of

PAIRS = (("A", "B"), ("A", "C"), ("B", "C"))


def _vector(t):
    import FreeCAD

    return FreeCAD.Vector(*t)


def _rows(values, width):
    """A read-only n x width float64 array of a list of vectors (FreeCAD.Vector, 3-tuples) or
    (u, v) tuples."""
    import numpy

    if width == 3:
        values = [(p[0], p[1], p[2]) for p in values]
    a = numpy.array(values, dtype=float).reshape(-1, width)
    a.flags.writeable = False
    return a


class PairLoop:
    """A curve of one pair of faces: every attribute of the two-face Loop (points, uv_a, uv_b
    on the pair's first and second face, closed, ends; array, uv_a_array, uv_b_array) plus
    `pair`, e.g. ('A', 'C'), and `vertices`: (sample index, triple point id) of each triple
    point on the curve, in sample order. The samples there are the triple points themselves.
    `uv_array(face)` gives the (u, v) array on face 'A', 'B' or 'C' (None if the curve is not on
    it); `uv_c_array` is uv_array('C'). Nothing is copied from the pair's loop until asked for
    or until a triple point is put in."""

    __slots__ = ("loop", "pair", "vertices", "_lists", "_arrays")

    def __init__(self, loop, pair):
        self.loop, self.pair = loop, pair
        self.vertices = []
        self._lists = None  # own copies of (points, uv_a, uv_b), made when first asked for
        self._arrays = None  # arrays of the own lists, once a triple point is put in

    def __getattr__(self, name):
        return getattr(self.loop, name)

    def _own(self):
        if self._lists is None:
            self._lists = (list(self.loop.points), list(self.loop.uv_a), list(self.loop.uv_b))
        return self._lists

    @property
    def points(self):
        return self._own()[0]

    @property
    def uv_a(self):
        return self._own()[1]

    @property
    def uv_b(self):
        return self._own()[2]

    def _array(self, k):
        if not self.vertices:
            return (self.loop.array, self.loop.uv_a_array, self.loop.uv_b_array)[k]
        if self._arrays is None:
            self._arrays = [None, None, None]
        if self._arrays[k] is None:
            self._arrays[k] = _rows(self._own()[k], 3 if k == 0 else 2)
        return self._arrays[k]

    @property
    def array(self):
        return self._array(0)

    @property
    def uv_a_array(self):
        return self._array(1)

    @property
    def uv_b_array(self):
        return self._array(2)

    def uv_array(self, face):
        """(u, v) of the samples on face 'A', 'B' or 'C' (n x 2), None if the curve is not on it."""
        if face not in self.pair:
            return None
        return self._array(1 + self.pair.index(face))

    @property
    def uv_c_array(self):
        return self.uv_array("C")

    def __len__(self):
        return len(self._lists[0]) if self._lists is not None else len(self.loop)

    def length(self):
        pts = self.points + (self.points[:1] if self.closed else [])
        return sum((b - a).Length for a, b in zip(pts, pts[1:]))

    def add_vertex(self, point, uv_first, uv_second, ident, index, replace):
        """Puts the triple point `point` at sample `index` (in place of that sample if
        `replace`, else before it) and records it as a vertex."""
        points, uv_a, uv_b = self._own()
        if replace:
            points[index], uv_a[index], uv_b[index] = point, uv_first, uv_second
        else:
            points.insert(index, point)
            uv_a.insert(index, uv_first)
            uv_b.insert(index, uv_second)
            self.vertices = [(k + 1 if k >= index else k, i) for k, i in self.vertices]
        self.vertices = sorted(self.vertices + [(index, ident)])
        self._arrays = None

    def __repr__(self):
        return f"<Tracer.PairLoop {self.pair[0]}{self.pair[1]} {self.loop!r}, {len(self.vertices)} triple vertices>"


def _nearest_segment(points, closed, p):
    """(distance, k, tau) of the polyline segment points[k] -> points[k + 1] (the closing one
    too for a closed loop) nearest to p, tau in [0, 1] along it."""
    n = len(points)
    best = (float("inf"), 0, 0.0)
    for k in range(n if closed else n - 1):
        a, b = points[k], points[(k + 1) % n]
        d = b - a
        l2 = d.dot(d)
        tau = 0.0 if l2 == 0 else min(max((p - a).dot(d) / l2, 0.0), 1.0)
        dist = (a + d * tau - p).Length
        if dist < best[0]:
            best = (dist, k, tau)
    return best


def attach_triple_vertices(loops, triple_points, same=1e-12):
    """Inserts each triple point into the nearest curve of each pair (see PairLoop). A curve
    takes it when the point lies within a quarter of the nearest segment's length of the
    sample polygon (the polygon's sag there is far smaller); a sample closer than `same`
    (relative to the segment) is replaced by it."""
    for tp in triple_points:
        uvs = {"A": tuple(tp.uv_a), "B": tuple(tp.uv_b), "C": tuple(tp.uv_c)}
        for pair in PAIRS:
            best = None
            for loop in loops:
                if loop.pair != pair or len(loop) < 2:
                    continue
                dist, k, tau = _nearest_segment(loop.points, loop.closed, tp.point)
                if best is None or dist < best[0]:
                    best = (dist, k, tau, loop)
            if best is None:
                continue
            dist, k, tau, loop = best
            n = len(loop.points)
            seg = (loop.points[(k + 1) % n] - loop.points[k]).Length
            if dist > 0.25 * seg:
                continue
            first, second = uvs[pair[0]], uvs[pair[1]]
            if (tp.point - loop.points[k]).Length <= same * max(seg, 1.0):
                loop.add_vertex(tp.point, first, second, tp.id, k, True)
            elif (tp.point - loop.points[(k + 1) % n]).Length <= same * max(seg, 1.0):
                loop.add_vertex(tp.point, first, second, tp.id, (k + 1) % n, True)
            else:
                loop.add_vertex(tp.point, first, second, tp.id, k + 1, False)


def split_edge(edge, loop, vertices):
    """The fitted edge of `loop` cut at its triple vertices: pieces whose ends are moved onto
    the exact triple points (the end pole of each piece) and share the vertex objects of
    `vertices` (triple point id -> Part.Vertex). The move is at most the fit's distance from
    the exact curve."""
    if not loop.vertices:
        return [edge]
    curve = edge.Curve
    if not hasattr(curve, "segment"):
        curve = edge.toNurbs().Edges[0].Curve
    first, last = edge.FirstParameter, edge.LastParameter
    cuts = sorted((curve.parameter(vertices[i].Point), i) for _, i in loop.vertices)
    if loop.closed:
        period = last - first
        spans = [(cuts[j][0], cuts[j + 1][0] if j + 1 < len(cuts) else cuts[0][0] + period, cuts[j][1],
                  cuts[(j + 1) % len(cuts)][1]) for j in range(len(cuts))]
    else:
        bounds = [(first, None)] + cuts + [(last, None)]
        spans = [(a, b, ia, ib) for (a, ia), (b, ib) in zip(bounds, bounds[1:]) if b - a > 1e-12 * max(1.0, last - first)]
    pieces = []
    for a, b, ia, ib in spans:
        piece = curve.copy()
        piece.segment(a, b)
        n = piece.NbPoles
        if ia is not None:
            piece.setPole(1, vertices[ia].Point, piece.getWeight(1))
        if ib is not None:
            piece.setPole(n, vertices[ib].Point, piece.getWeight(n))
        e = piece.toShape()
        swaps = []
        if ia is not None:
            swaps.append((e.Vertexes[0], vertices[ia]))
        if ib is not None and not (ia is not None and ib == ia and len(e.Vertexes) == 1):
            # An edge's last vertex is REVERSED in it; replaceShape keeps the new vertex's own
            # orientation, so the shared vertex goes in reversed (else the edge is invalid, two
            # FORWARD vertices, and OCCT's STEP writer refuses it).
            swaps.append((e.Vertexes[-1], vertices[ib].reversed()))
        pieces.append(e.replaceShape(swaps) if swaps else e)
    return pieces


class TriplePoint:
    """A point where the three faces meet; uv_* are each face's own parameters."""

    __slots__ = ("point", "uv_a", "uv_b", "uv_c", "id")

    def __init__(self, point, uvs, ident):
        self.point = point
        self.uv_a, self.uv_b, self.uv_c = uvs
        self.id = ident

    def __repr__(self):
        p = self.point
        return f"<Tracer.TriplePoint #{self.id} ({p.x:.6g}, {p.y:.6g}, {p.z:.6g})>"


class ThreeFrame:
    """The curves of the three pairs (`loops`, PairLoop) and the triple points at one time, made
    when first asked for. The triple points as arrays: `triple_array` (k x 3) and
    `triple_uv_a_array`, `triple_uv_b_array`, `triple_uv_c_array` (k x 2, each face's own
    parameters)."""

    # It holds what it is made from (each pair's frame, the C++ triple frame, the faces), not
    # the result, so that no reference cycle keeps a dropped result alive.
    __slots__ = ("time", "_pair_frames", "_core_frame", "_faces", "_loops", "_triple_points")

    def __init__(self, pair_frames, core_frame, faces):
        self._pair_frames, self._core_frame, self._faces = pair_frames, core_frame, faces
        self.time = core_frame.time
        self._loops = self._triple_points = None

    def _make(self):
        loops = [PairLoop(l, pair) for pair, frame in self._pair_frames for l in frame.loops]
        points = [TriplePoint(_vector(p.point), _face_uvs(self._faces, p), p.id)
                  for p in self._core_frame.triple_points]
        attach_triple_vertices(loops, points)
        self._loops, self._triple_points = loops, points

    @property
    def loops(self):
        if self._loops is None:
            self._make()
        return self._loops

    @property
    def triple_points(self):
        if self._triple_points is None:
            self._make()
        return self._triple_points

    @property
    def triple_array(self):
        return _rows([p.point for p in self.triple_points], 3)

    @property
    def triple_uv_a_array(self):
        return _rows([p.uv_a for p in self.triple_points], 2)

    @property
    def triple_uv_b_array(self):
        return _rows([p.uv_b for p in self.triple_points], 2)

    @property
    def triple_uv_c_array(self):
        return _rows([p.uv_c for p in self.triple_points], 2)

    def __repr__(self):
        return f"<Tracer.ThreeFrame t={self.time:.6g}, {len(self.loops)} curves, {len(self.triple_points)} triple points>"


class TripleEvent:
    """'triple_create' or 'triple_annihilate': a pair of triple points appears or vanishes where
    the curve of two faces touches the third. `point` and uv_* are the touching point.
    'degenerate': the curve of two faces touches the third with higher order contact (an
    inflexion of the triple points' path in time, or worse): the triple points are found afresh
    just after it, `ids` = (points dropped, points found anew)."""

    __slots__ = ("kind", "time", "point", "uv_a", "uv_b", "uv_c", "pair", "ids")

    def __init__(self, kind, time, point, uvs, ids):
        self.kind, self.time, self.point = kind, time, point
        self.uv_a, self.uv_b, self.uv_c = uvs
        self.pair = ("A", "B", "C")
        self.ids = ids

    def __repr__(self):
        p = self.point
        return f"<Tracer.TripleEvent {self.kind} t={self.time:.9g} at ({p.x:.6g}, {p.y:.6g}, {p.z:.6g})>"


class PairEvent:
    """An event of one pair's curves: every attribute of the two-face Event plus `pair`."""

    __slots__ = ("event", "pair")

    def __init__(self, event, pair):
        self.event, self.pair = event, pair

    def __getattr__(self, name):
        return getattr(self.event, name)

    def __repr__(self):
        return f"<Tracer.PairEvent {self.pair[0]}{self.pair[1]} {self.event!r}>"


class StaticPair:
    """The curves of two faces that do not move: traced once (Tracer.curves.intersect, by ODEs)
    and the same in every frame. Quacks like a TrackResult for ThreeTrackResult."""

    class Loop:
        __slots__ = ("points", "uv_a", "uv_b", "closed", "ends", "_arrays")

        def __init__(self, curve):
            # The samples that curve.edge() interpolates: not the closing repeat of a closed
            # curve's start, nor points crowding the last one kept.
            from .curves import _extent

            gap = 1e-6 * max(1e-300, _extent(curve.points))
            keep = []
            for k, p in enumerate(curve.points):
                if not keep or (p - curve.points[keep[-1]]).Length > gap:
                    keep.append(k)
            if curve.closed and len(keep) > 2 and (curve.points[keep[-1]] - curve.points[0]).Length <= gap:
                keep.pop()
            self.points = [curve.points[k] for k in keep]
            self.uv_a = [curve.uv[k] for k in keep] if curve.uv else []
            self.uv_b = [curve.uv_b[k] for k in keep] if curve.uv_b else []
            self.closed = curve.closed
            self.ends = []
            self._arrays = None

        def _array(self, k):
            # The same curve is every frame's: its arrays are made once, when first asked for.
            if self._arrays is None:
                self._arrays = (_rows(self.points, 3), _rows(self.uv_a, 2), _rows(self.uv_b, 2))
            return self._arrays[k]

        array = property(lambda self: self._array(0))
        uv_a_array = property(lambda self: self._array(1))
        uv_b_array = property(lambda self: self._array(2))

        def __len__(self):
            return len(self.points)

    class Frame:
        __slots__ = ("time", "loops")

        def __init__(self, time, loops):
            self.time, self.loops = time, loops

    def __init__(self, face_a, face_b, times, tolerance):
        from . import curves

        # The samples are exact; the edges interpolating them are checked against both faces
        # between the samples, and traced again with shorter steps until within half the
        # tolerance (the other half is for moving their ends onto the triple points).
        max_step = None
        for _ in range(8):
            self._curves = [c for c in curves.intersect(face_a, face_b, tolerance=min(tolerance, 1e-10),
                                                        max_step=max_step) if len(c.points) >= 2]
            worst, longest = 0.0, 0.0
            for c in self._curves:
                pts = c.edge().discretize(Number=4 * len(c.points))
                worst = max([worst] + [_off_faces(p, (face_a, face_b)) for p in pts])
                longest = max([longest] + [(q - p).Length for p, q in zip(c.points, c.points[1:])])
            if worst <= 0.5 * tolerance or longest == 0.0:
                break
            max_step = 0.5 * (max_step or longest)
        loops = [self.Loop(c) for c in self._curves]
        self.frames = [self.Frame(t, loops) for t in times]
        self.events = []

    def shape(self, i, tolerance=None):
        import Part

        return Part.makeCompound([c.edge() for c in self._curves])


def _off_faces(p, faces):
    """Largest distance of p from the faces' surfaces (by projection)."""
    import FreeCAD

    out = 0.0
    for face in faces:
        u, v = face.Surface.parameter(p)
        out = max(out, (FreeCAD.Vector(face.Surface.value(u, v)) - p).Length)
    return out


def _face_uvs(faces, p):
    """Each face's own (u, v) of a triple point (core parameters uv_a, uv_b, uv_c): the rest
    position x(s) of each face, located on the face's own surface. faces: (face, core surface)
    of A, B and C."""
    import FreeCAD

    out = []
    for (face, base), uv in zip(faces, (p.uv_a, p.uv_b, p.uv_c)):
        rest = FreeCAD.Vector(*base.point(*uv))
        out.append(tuple(face.Surface.parameter(rest)))
    return tuple(out)


class ThreeTrackResult:
    """Frames (curves of all three pairs, triple points) and events of one run."""

    def __init__(self, pair_results, triple_result, faces, bases, tolerance):
        self.tolerance = tolerance
        self.pairs = dict(zip(PAIRS, pair_results))  # ('A', 'B') -> TrackResult
        self._faces = tuple(zip(faces, bases))
        # Each frame's curves and triple points are made when first asked for.
        self.frames = [ThreeFrame([(pair, res.frames[i]) for pair, res in self.pairs.items()], tf, self._faces)
                       for i, tf in enumerate(triple_result.frames)]
        events = [PairEvent(e, pair) for pair, res in self.pairs.items() for e in res.events]
        events += [TripleEvent(e.kind, e.time, _vector(e.point), self._face_uvs(e), tuple(e.ids))
                   for e in triple_result.events]
        forward = len(self.frames) < 2 or self.frames[-1].time >= self.frames[0].time
        self.events = sorted(events, key=lambda e: e.time, reverse=not forward)
        self.stats = dict(triple_result.stats)

    def _face_uvs(self, p):
        return _face_uvs(self._faces, p)

    @property
    def times(self):
        return [f.time for f in self.frames]

    def loop_counts(self):
        return [len(f.loops) for f in self.frames]

    def triple_counts(self):
        return [len(f.triple_points) for f in self.frames]

    def edges(self, i, tolerance=None):
        """(pair, Part.Edge) of every pair's curves of frame i, cut at the triple points: the
        edges through a triple point end there, on one Part.Vertex shared by the three pairs'
        edges (`vertices(i)`). The pairs are fitted within half the tolerance, so that moving a
        piece's end onto the exact triple point keeps it within the tolerance."""
        tol = self.tolerance if tolerance is None else float(tolerance)
        frame = self.frames[i]
        vertices = self.vertices(i)
        out = []
        for pair, res in self.pairs.items():
            loops = [l for l in frame.loops if l.pair == pair]
            if not loops:
                continue
            edges = res.shape(i, 0.5 * tol).Edges
            if len(edges) != len(loops):
                raise GeometryKernelError(f"frame {i}: {len(edges)} edges for {len(loops)} curves of pair {pair}")
            for loop, edge in zip(loops, edges):
                out += [(pair, e) for e in split_edge(edge, loop, vertices)]
        return out

    def vertices(self, i):
        """Triple point id -> Part.Vertex at the exact point, of frame i (cached: the same
        objects as the edges' ends)."""
        import Part

        cache = self.__dict__.setdefault("_vertices", {})
        if i not in cache:
            cache[i] = {p.id: Part.Vertex(p.point) for p in self.frames[i].triple_points}
        return cache[i]

    def shape(self, i, tolerance=None):
        """Part compound of every pair's B-spline edges of frame i (cut at the triple points,
        which they share as vertices), and a vertex per triple point."""
        import Part

        shapes = [e for _, e in self.edges(i, tolerance)]
        shapes += list(self.vertices(i).values())
        return Part.makeCompound(shapes)

    def __len__(self):
        return len(self.frames)

    def __repr__(self):
        return (f"<Tracer.ThreeTrackResult {len(self.frames)} frames, {len(self.events)} events, "
                f"triple points {min(self.triple_counts(), default=0)}..{max(self.triple_counts(), default=0)}>")


class ThreeTracker:
    """Tracks three deforming faces: see the module's docstring. The options are those of the
    two-face Tracker, applied to each pair."""

    def __init__(self, faceA, faceB, faceC, fieldA=None, fieldB=None, fieldC=None, t0=0.0, t1=1.0,
                 tolerance=1e-7, **options):
        from .fields import Static
        from .tracking import Tracker

        fields = [Static() if f is None else f for f in (fieldA, fieldB, fieldC)]
        faces = [face_of(f, name) for f, name in ((faceA, "faceA"), (faceB, "faceB"), (faceC, "faceC"))]
        for i, j in ((0, 1), (0, 2), (1, 2)):
            if faces[i].isSame(faces[j]):
                raise InvalidInputError(f"Tracker: face{'ABC'[j]} is face{'ABC'[i]}; give three different faces")
        self._faces = faces
        moving = [not isinstance(f, Static) for f in fields]
        if not any(moving):
            raise InvalidInputError("Tracker: all three fields are static, so nothing deforms; give one a motion")
        # A pair of static faces is traced once (the two-face tracker wants a motion).
        self._pairs = [Tracker(faces[i], faces[j], fieldA=fields[i], fieldB=fields[j], t0=t0, t1=t1,
                               tolerance=tolerance, **options) if moving[i] or moving[j] else (faces[i], faces[j])
                       for i, j in ((0, 1), (0, 2), (1, 2))]
        first = next(p for p in self._pairs if not isinstance(p, tuple))
        self.t0, self.t1, self.tolerance = first.t0, first.t1, first.tolerance
        bases = [surface_of(f, name) for f, name in zip(faces, ("faceA", "faceB", "faceC"))]
        built = [field.surface(base, self.tolerance, self.t0, self.t1) for field, base in zip(fields, bases)]
        opts = _core.TripleTrackOptions()
        opts.tolerance = self.tolerance
        self._bases = bases
        self._core = _core.TripleTracker(built[0], built[1], built[2], opts)

    def run(self, frames=None, times=None, progress=None):
        """Frames at `frames` evenly spaced times from t0 to t1, or at `times`. progress(done,
        total, t) is called as the pairs and the triple points advance; returning False
        cancels (CancelledError)."""
        if times is None:
            n = 21 if frames is None else int(frames)
            if n < 1:
                raise InvalidInputError(f"frames must be at least 1, got {frames}")
            times = [self.t0 + (self.t1 - self.t0) * k / max(n - 1, 1) for k in range(n)]
        times = [float(t) for t in times]
        total = 4 * len(times)
        stage = {"done": 0}

        def step(done, _total, t):
            return progress is None or progress(stage["done"] + done, total, t) is not False

        results = []
        for tracker in self._pairs:
            if isinstance(tracker, tuple):
                results.append(StaticPair(*tracker, times, self.tolerance))
            else:
                results.append(tracker.run(times=times, progress=step if progress else None))
            stage["done"] += len(times)
        triple = self._core.run(times, step if progress else None)
        return ThreeTrackResult(results, triple, self._faces, self._bases, self.tolerance)
