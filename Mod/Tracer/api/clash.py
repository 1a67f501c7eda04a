"""The clash study of a mechanism: N moving parts, every pair of them, the exact intervals of
contact of the pairs that touch. Made by `Tracer.ClashStudy(parts, ...)`.

    study = Tracer.ClashStudy([(crank, Tracer.Rotation(c, axis, 360)), (frame, Tracer.Static()),
                               (rod, Tracer.Placements(times, placements))], t0=0, t1=1)
    res = study.run(frames=101)
    for row in res.clashes:          # every pair that ever touches, by first contact
        row.parts, row.names         # (i, j) into `parts`, i < j; their names
        row.first_contact, row.first_contact_point
        row.intervals                # [(begin, end)], as contact_intervals of a two-object result
        row.events                   # that pair's events (PairEvent, ContactEvent)
        row.permanent                # touching for all time (a pin in its hole), not tracked
    res.frames[i].pairs              # [FramePair(parts, names, frame)]: frame is the pair's ObjectFrame
    res.frames[i].wires              # every touching pair's wires at that frame
    res.stats                        # pairs, culled, tracked, permanent, ..., seconds per phase

Every geometric step is in the C++ core (clash_study.h): swept boxes of the parts per time
slab culled with a bounding volume hierarchy, the near pairs' face pairs culled by the faces'
boxes, the rest tracked as two whole objects (ObjectTracker's core) in parallel, each face
converted once however many pairs it is in.
"""

import collections
import functools

from .. import _core
from .errors import InvalidInputError
from .fields import Field
from .objects import ObjectTrackResult, _fields_for, _shape_of
from .tracking import Tracker

FramePair = collections.namedtuple("FramePair", "parts names frame")
FramePair.__doc__ = "A pair of parts touching at a frame: their indices, names and the pair's ObjectFrame."


def _part_of(item, k):
    """(shape, field, name) of one entry of `parts`."""
    if not isinstance(item, (list, tuple)) or len(item) not in (2, 3):
        raise InvalidInputError(f"parts[{k}]: expected (shape, motion) or (shape, motion, name), "
                                f"got {type(item).__name__}")
    obj, field = item[0], item[1]
    name = item[2] if len(item) == 3 else None
    if name is not None and not isinstance(name, str):
        raise InvalidInputError(f"parts[{k}]: the name must be a string, got {type(name).__name__}")
    shape = obj
    if hasattr(obj, "TypeId") and hasattr(obj, "Shape") and not hasattr(obj, "ShapeType"):
        shape = obj.Shape  # a document object: its placed shape, and its label as the name
        name = name or obj.Label
    if field is None:
        raise InvalidInputError(f"parts[{k}]: no motion given (use Tracer.Static() for a fixed part)")
    if not isinstance(field, (Field, list, tuple)):
        raise InvalidInputError(f"parts[{k}]: expected a Tracer field or motion (Static, Translation, "
                                f"Rotation, Screw, Placements, ...), got {type(field).__name__}")
    return shape, field, name or f"part {k}"


class ClashRow:
    """One pair of parts that touches: `parts` (i, j), `names`, `first_contact` (time) and
    `first_contact_point`, `intervals` [(begin, end)], `events` (its ObjectTrackResult's, in time
    order; [] for a permanent contact), `permanent` (touching for all time: reported once, not
    tracked; `reason` says why), `exact` (False where the pair's tracker failed and its frames
    were checked one by one: the intervals then begin and end at frames), `kind` ('tracked',
    'permanent', 'sampled') and `result` (the pair's ObjectTrackResult, None unless tracked)."""

    __slots__ = ("parts", "names", "kind", "reason", "first_contact", "first_contact_point", "intervals",
                 "result", "permanent", "exact", "_events")

    def __init__(self, parts, names, kind, reason, first, point, intervals, result):
        self.parts, self.names, self.kind, self.reason = parts, names, kind, reason
        self.first_contact, self.first_contact_point, self.intervals = first, point, intervals
        self.result = result
        self.permanent = kind == "permanent"
        self.exact = kind != "sampled"
        self._events = None

    @property
    def events(self):
        if self._events is None:
            self._events = list(self.result.events) if self.result is not None else []
        return self._events

    def __repr__(self):
        iv = ", ".join(f"[{a:.9g}, {b:.9g}]" for a, b in self.intervals)
        return f"<Tracer.ClashRow {self.names[0]} / {self.names[1]} ({self.kind}): {iv}>"


class ClashFrame:
    """One frame of a study: `time`, `verified` (every pair's frame vouched for), `pairs`
    (FramePair of every pair with curves at that time) and `wires` (all of theirs)."""

    __slots__ = ("time", "verified", "_rows", "_index", "_pairs")

    def __init__(self, time, verified, rows, index):
        self.time, self.verified, self._rows, self._index = time, verified, rows, index
        self._pairs = None

    @property
    def pairs(self):
        if self._pairs is None:
            self._pairs = []
            for row in self._rows:
                f = row.result.frames[self._index]
                if f.loop_count:
                    self._pairs.append(FramePair(row.parts, row.names, f))
        return self._pairs

    @property
    def wires(self):
        return [w for p in self.pairs for w in p.frame.wires]

    def __repr__(self):
        return f"<Tracer.ClashFrame t={self.time:.6g}, {len(self.pairs)} touching pairs>"


class ClashResult:
    """A study's run: `clashes` (ClashRow of every pair that ever touches, by first contact),
    `frames` (ClashFrame per time), `stats` (pairs in all, culled, tracked, permanent,
    fallbacks, face pairs, box tests; seconds per phase: box_seconds, cull_seconds,
    permanent_seconds, track_seconds), `near` (every pair kept after culling, as dicts), and the
    C++ run's `core_seconds`, `core_cpu_seconds`."""

    def __init__(self, core, names, t0, t1, tolerance):
        self._core = core
        self.t0, self.t1, self.tolerance = t0, t1, tolerance
        self.stats = core.stats
        self.core_seconds, self.core_cpu_seconds = core.core_seconds, core.core_cpu_seconds
        self.near = core.pairs
        times, verified = core.times, core.verified
        rows, tracked = [], []
        for q, p in enumerate(self.near):
            parts = (p["a"], p["b"])
            pair_names = (names[p["a"]], names[p["b"]])
            if p["kind"] == "tracked":
                r = ObjectTrackResult(core.pair_result(q), tolerance, True)
                row = ClashRow(parts, pair_names, "tracked", "", r.first_contact, r.first_contact_point,
                               [(c.begin, c.end) for c in r.contact_intervals], r)
                tracked.append(row)
                if r.first_contact is not None:
                    rows.append(row)
            elif p["kind"] == "permanent":
                rows.append(ClashRow(parts, pair_names, "permanent", p["reason"], t0, _point(p["point"]),
                                     [(t0, t1)], None))
            elif p["sampled_intervals"]:
                iv = [(b, e) for b, e, _, _ in p["sampled_intervals"]]
                rows.append(ClashRow(parts, pair_names, "sampled", p["reason"], iv[0][0], None, iv, None))
        rows.sort(key=lambda r: (r.first_contact, r.parts))
        self.clashes = rows
        self.frames = [ClashFrame(t, v, tracked, i) for i, (t, v) in enumerate(zip(times, verified))]

    @property
    def times(self):
        return [f.time for f in self.frames]

    @functools.cached_property
    def table(self):
        """One row per pair and interval: (name i, name j, i, j, begin, end, kind)."""
        return [(r.names[0], r.names[1], r.parts[0], r.parts[1], b, e, r.kind)
                for r in self.clashes for b, e in r.intervals]

    def __len__(self):
        return len(self.frames)

    def __repr__(self):
        s = self.stats
        return (f"<Tracer.ClashResult {s['parts']} parts, {len(self.clashes)} clashing pairs of {s['pairs']} "
                f"({s['culled']} culled, {s['tracked']} tracked, {s['permanent']} permanent), "
                f"{len(self.frames)} frames>")


def _point(p):
    import FreeCAD

    return FreeCAD.Vector(*p)


class ClashStudy:
    """The clash study of `parts` over [t0, t1]: a list of (shape, motion) or (shape, motion,
    name); a shape is a Part shape (solid, shell, compound) or a document object (its Shape,
    its Label as the name); a motion is any field or rigid motion of the macro API
    (Tracer.Static() for a fixed part; a list of one field per face where a field is per face).
    Options: those of Tracer.Tracker, and slabs (time slabs of the swept boxes, default 64),
    join_distance, parallel (track the near pairs in parallel, default True). t1 must be
    greater than t0."""

    _number = staticmethod(Tracker._number)
    _track_options = Tracker._track_options
    _OPTIONS = Tracker._OPTIONS

    def __init__(self, parts, t0=0.0, t1=1.0, tolerance=1e-7, slabs=64, join_distance=0.0, parallel=True,
                 **options):
        self.t0, self.t1 = self._number(t0, "t0"), self._number(t1, "t1")
        if not self.t1 > self.t0:
            raise InvalidInputError(f"t1 must be greater than t0 (got t0={self.t0:g}, t1={self.t1:g})")
        self.tolerance = self._number(tolerance, "tolerance")
        if self.tolerance <= 0:
            raise InvalidInputError("tolerance must be positive")
        if isinstance(slabs, bool) or not isinstance(slabs, int) or slabs < 1:
            raise InvalidInputError(f"slabs: expected a positive integer, got {slabs!r}")
        join_distance = self._number(join_distance, "join_distance")
        if join_distance < 0:
            raise InvalidInputError("join_distance must not be negative")
        if not isinstance(parts, (list, tuple)):
            raise InvalidInputError(f"parts: expected a list of (shape, motion), got {type(parts).__name__}")
        if len(parts) < 2:
            raise InvalidInputError(f"parts: a clash study needs at least two parts, got {len(parts)}")
        opts = self._track_options(options)
        self.parts, self.names, self.fields, sides = [], [], [], []
        for k, item in enumerate(parts):
            shape, field, name = _part_of(item, k)
            shape, brep = _shape_of(shape, f"parts[{k}]")
            bases = _core.shape_surfaces(brep)
            fields = _fields_for(field, len(bases), f"parts[{k}] motion")
            surfaces = [f.surface(b, self.tolerance, self.t0, self.t1, require_transversal=False)
                        for b, f in zip(bases, fields)]
            sides.append(_core.ShapeSide(brep, surfaces))
            self.parts.append(shape)
            self.names.append(name)
            self.fields.append(field)
        self._core = _core.ClashStudy(sides, self.names, self.t0, self.t1, opts, slabs=slabs,
                                      join_distance=join_distance, parallel=bool(parallel))

    @property
    def stats(self):
        """The culling's counters before any run (pairs, near, culled, tracked, permanent, ...)."""
        return self._core.stats

    @property
    def pairs(self):
        """The pairs kept after culling: dicts of a, b, kind ('tracked', 'permanent'), t0, t1,
        face_pairs, reason, point."""
        return self._core.pairs

    def times(self, frames):
        """`frames` evenly spaced times from t0 to t1 inclusive."""
        if isinstance(frames, bool) or not isinstance(frames, int):
            raise InvalidInputError(f"frames: expected an integer, got {frames!r}")
        if frames < 1:
            raise InvalidInputError(f"frames must be at least 1, got {frames}")
        if frames == 1:
            return [self.t0]
        return [self.t0 + (self.t1 - self.t0) * i / (frames - 1) for i in range(frames - 1)] + [self.t1]

    def run(self, frames=None, times=None, progress=None):
        """Frames at `frames` evenly spaced times, or at the given `times` (increasing, in
        [t0, t1]). progress(done, total, t) may return False to cancel (CancelledError)."""
        if (frames is None) == (times is None):
            raise InvalidInputError("run: give either frames=N or times=[...]")
        if times is None:
            times = self.times(frames)
        else:
            times = [self._number(t, "time") for t in times]
            if not times:
                raise InvalidInputError("run: times is empty")
        return ClashResult(self._core.run(times, progress), self.names, self.t0, self.t1, self.tolerance)

    def __repr__(self):
        s = self.stats
        return (f"<Tracer.ClashStudy {s['parts']} parts, {s['near']} near pairs of {s['pairs']}, on "
                f"[{self.t0:g}, {self.t1:g}], tolerance {self.tolerance:g}>")
