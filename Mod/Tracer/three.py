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
solver on the 7x7 system. Limits: the pairs' curves are not split at the triple points (the
triple points are reported beside them, not as vertices of the curves).
"""

from . import _core
from .errors import InvalidInputError
from .shapes import face_of, surface_of

PAIRS = (("A", "B"), ("A", "C"), ("B", "C"))


def _vector(t):
    import FreeCAD

    return FreeCAD.Vector(*t)


class PairLoop:
    """A curve of one pair of faces: every attribute of the two-face Loop (points, uv_a, uv_b
    on the pair's first and second face, closed, ends) plus `pair`, e.g. ('A', 'C')."""

    __slots__ = ("loop", "pair")

    def __init__(self, loop, pair):
        self.loop, self.pair = loop, pair

    def __getattr__(self, name):
        return getattr(self.loop, name)

    def __len__(self):
        return len(self.loop)

    def __repr__(self):
        return f"<Tracer.PairLoop {self.pair[0]}{self.pair[1]} {self.loop!r}>"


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
    __slots__ = ("time", "loops", "triple_points")

    def __init__(self, time, loops, triple_points):
        self.time, self.loops, self.triple_points = time, loops, triple_points

    def __repr__(self):
        return f"<Tracer.ThreeFrame t={self.time:.6g}, {len(self.loops)} curves, {len(self.triple_points)} triple points>"


class TripleEvent:
    """'triple_create' or 'triple_annihilate': a pair of triple points appears or vanishes where
    the curve of two faces touches the third. `point` and uv_* are the touching point."""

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
        __slots__ = ("points", "uv_a", "uv_b", "closed", "ends")

        def __init__(self, curve):
            self.points, self.uv_a, self.uv_b, self.closed = curve.points, curve.uv, curve.uv_b, curve.closed
            self.ends = []

        def __len__(self):
            return len(self.points)

    class Frame:
        __slots__ = ("time", "loops")

        def __init__(self, time, loops):
            self.time, self.loops = time, loops

    def __init__(self, face_a, face_b, times, tolerance):
        from . import curves

        self._curves = curves.intersect(face_a, face_b, tolerance=min(tolerance, 1e-10))
        loops = [self.Loop(c) for c in self._curves]
        self.frames = [self.Frame(t, loops) for t in times]
        self.events = []

    def shape(self, i, tolerance=None):
        import Part

        return Part.makeCompound([c.edge() for c in self._curves if len(c.points) >= 2])


class ThreeTrackResult:
    """Frames (curves of all three pairs, triple points) and events of one run."""

    def __init__(self, pair_results, triple_result, faces, bases, tolerance):
        self.tolerance = tolerance
        self.pairs = dict(zip(PAIRS, pair_results))  # ('A', 'B') -> TrackResult
        self._faces, self._bases = faces, bases
        self.frames = []
        for i, tf in enumerate(triple_result.frames):
            loops = [PairLoop(l, pair) for pair, res in self.pairs.items() for l in res.frames[i].loops]
            points = [TriplePoint(_vector(p.point), self._face_uvs(p), p.id) for p in tf.triple_points]
            self.frames.append(ThreeFrame(tf.time, loops, points))
        events = [PairEvent(e, pair) for pair, res in self.pairs.items() for e in res.events]
        events += [TripleEvent(e.kind, e.time, _vector(e.point), self._face_uvs(e), tuple(e.ids))
                   for e in triple_result.events]
        forward = len(self.frames) < 2 or self.frames[-1].time >= self.frames[0].time
        self.events = sorted(events, key=lambda e: e.time, reverse=not forward)
        self.stats = dict(triple_result.stats)

    def _face_uvs(self, p):
        """Each face's own (u, v) of a triple point (core parameters uv_a, uv_b, uv_c): the rest
        position x(s) of each face, located on the face's own surface."""
        import FreeCAD

        out = []
        for face, base, uv in zip(self._faces, self._bases, (p.uv_a, p.uv_b, p.uv_c)):
            rest = FreeCAD.Vector(*base.point(*uv))
            out.append(tuple(face.Surface.parameter(rest)))
        return tuple(out)

    @property
    def times(self):
        return [f.time for f in self.frames]

    def loop_counts(self):
        return [len(f.loops) for f in self.frames]

    def triple_counts(self):
        return [len(f.triple_points) for f in self.frames]

    def shape(self, i, tolerance=None):
        """Part compound of every pair's B-spline edges of frame i, and a vertex per triple
        point."""
        import Part

        shapes = [res.shape(i, tolerance) for res in self.pairs.values()]
        shapes += [Part.Vertex(p.point) for p in self.frames[i].triple_points]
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
        built = [field.build(base, self.tolerance) for field, base in zip(fields, bases)]
        opts = _core.TripleTrackOptions()
        opts.tolerance = self.tolerance
        self._bases = bases
        self._core = _core.TripleTracker(bases[0], built[0], bases[1], built[1], bases[2], built[2], opts)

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
