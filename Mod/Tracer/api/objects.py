"""Whole objects: the intersection of two moving shapes with many faces (solids, shells,
compounds, lists of faces), as wires across their faces, with the times of contact. Made by
`Tracer.Tracker(shapeA, shapeB, ...)` when either side has more than one face.

    tr = Tracer.Tracker(box, sphere, fieldB=Tracer.Translation(v), t0=0, t1=1, tolerance=1e-7)
    res = tr.run(frames=101)
    res.first_contact            # the time the shapes first touch (None if never)
    res.contact_intervals        # [ContactInterval(begin, end, from_start, to_end)]
    f = res.frames[i]
    f.wires                      # Wire: .points, .array, .closed, .pieces (PairLoop), .faces
    f.loops                      # every face pair's curves; loop.faces = (face of A, face of B)
    res.events                   # every pair's events (event.faces) and contact_begin / contact_end
    res.shape(i)                 # Part compound of the frame's wires (B-spline edges)

Every pair of faces whose swept boxes meet is tracked by the two-face tracker, in parallel, in
the C++ core, which also joins the pairs' curves into wires at the shapes' shared edges and
finds the contact events. A field given for a shape moves all its faces (Static, Translation,
NormalOffset face by face); a list of fields gives one per face (Morph and Poles are per face).
Faces index `shape.Faces` (a list of faces: that list).
"""

import collections
import functools

from .. import _core
from .errors import InvalidInputError
from .fields import Field, Morph, Poles, Static
from .shapes import shape_from_brep
from .tracking import Event, Loop, Tracker, _FrameFields, _vector, _vector_list, _vectors


def _faces_of_list(items, what):
    import Part

    faces = []
    for k, item in enumerate(items):
        if not isinstance(item, Part.Shape) or item.isNull() or item.ShapeType != "Face":
            raise InvalidInputError(f"{what}[{k}]: expected a Part.Face, got {type(item).__name__}"
                                    + (f" ({item.ShapeType})" if isinstance(item, Part.Shape) and not item.isNull() else ""))
        faces.append(item)
    if not faces:
        raise InvalidInputError(f"{what}: the list of faces is empty")
    return faces


def is_object(shape):
    """True for what the object form takes: a list or tuple of faces, or a Part.Shape that is
    not a lone face (a solid, shell or compound, even of one face: `Part.makeSphere` is a solid
    of one face, and a ball is an object). A Part.Face keeps the two-face Tracker."""
    import Part

    if isinstance(shape, (list, tuple)):
        return True
    return isinstance(shape, Part.Shape) and not shape.isNull() and shape.ShapeType != "Face" and len(shape.Faces) > 0


def _shape_of(shape, what):
    """(Part.Shape, its BREP string) of a shape or a list of faces."""
    import Part

    if isinstance(shape, (list, tuple)):
        shape = Part.makeCompound(_faces_of_list(shape, what))
    elif not isinstance(shape, Part.Shape):
        raise InvalidInputError(f"{what}: expected a Part.Shape (solid, shell, compound) or a list of faces, "
                                f"got {type(shape).__name__}")
    elif shape.isNull():
        raise InvalidInputError(f"{what}: the shape is null")
    if not shape.Faces:
        raise InvalidInputError(f"{what}: the {shape.ShapeType.lower()} holds no face")
    return shape, shape.exportBrepToString()


def _fields_for(field, count, what):
    """One field per face: the same for every face, or the list given (one per face)."""
    if field is None:
        field = Static()
    if isinstance(field, (list, tuple)):
        if len(field) != count:
            raise InvalidInputError(f"{what}: {len(field)} fields given for {count} faces")
        fields = list(field)
    else:
        if isinstance(field, (Morph, Poles)) and count > 1:
            raise InvalidInputError(
                f"{what}: {type(field).__name__} is made for one face; for a shape of {count} faces "
                f"give a list of {count} fields, one per face")
        fields = [field] * count
    for k, f in enumerate(fields):
        if not isinstance(f, Field):
            raise InvalidInputError(f"{what}[{k}]: expected a Tracer field (Static, Translation, Morph, "
                                    f"NormalOffset, Poles), got {type(f).__name__}")
    return fields


ContactInterval = collections.namedtuple("ContactInterval", "begin end from_start to_end")
ContactInterval.__doc__ = ("An interval of contact (in the run's direction). from_start: the shapes met "
                           "already at t0; to_end: they still meet at t1.")


class ContactEvent:
    """'contact_begin' (the shapes' intersection becomes non-empty: the first curve of any face
    pair is born) or 'contact_end' (the last one dies), at its exact time and point. `faces` is
    the face pair whose event it is; `exact` is False where no event explains the change (it
    was seen at a frame: `time` is the frame's)."""

    __slots__ = ("kind", "time", "point", "faces", "exact")

    def __init__(self, d, pairs):
        self.kind, self.time, self.exact = d["kind"], d["time"], d["exact"]
        self.point = _vector(d["point"])
        self.faces = tuple(pairs[d["pair"]][:2]) if d["pair"] >= 0 else None

    def __repr__(self):
        p = self.point
        return f"<Tracer.ContactEvent {self.kind} t={self.time:.9g} at ({p.x:.6g}, {p.y:.6g}, {p.z:.6g})>"


class PairEvent(Event):
    """An event of one face pair (every attribute of Tracer.Event), with `faces`: (face of A,
    face of B)."""

    __slots__ = ("faces",)

    def __init__(self, core_event, uv_a, uv_b, faces):
        super().__init__(core_event, uv_a, uv_b)
        self.faces = faces


class _PairView:
    """One pair's curves in the C++ result, as Tracer.Loop reads them."""

    __slots__ = ("_core", "_pair")

    def __init__(self, core, pair):
        self._core, self._pair = core, pair

    def loop_face_parameters(self, frame, loop, side):
        return self._core.pair_loop_face_parameters(self._pair, frame, loop, side)


class PairLoop(Loop):
    """A curve of one face pair (every attribute of Tracer.Loop: uv_a is on the pair's face of
    A, uv_b on its face of B), with `faces`: (face of A, face of B), and `pair_index`, its
    index in ObjectTrackResult.pairs."""

    __slots__ = ("faces", "pair_index")

    def __init__(self, view, frame, index, array, closed, ends, faces, pair):
        super().__init__(view, frame, index, array, closed, ends)
        self.faces, self.pair_index = faces, pair

    def __repr__(self):
        return f"<Tracer.PairLoop faces {self.faces} {super().__repr__()}>"


class Wire:
    """A curve of the shapes' intersection across their faces: `pieces` (PairLoop, in order
    along the wire; `reversed[k]` says piece k runs backwards in it), `faces` ((face of A,
    face of B) of each piece), `closed`, and its samples in order (`array`, n x 3, and `points`,
    FreeCAD.Vector), each join's point once."""

    __slots__ = ("closed", "pieces", "reversed", "faces", "_array", "_points")

    def __init__(self, array, closed, pieces, reversed_):
        self._array, self.closed, self.pieces, self.reversed = array, closed, pieces, reversed_
        self.faces = [p.faces for p in pieces]
        self._points = None

    @property
    def array(self):
        return self._array

    @property
    def points(self):
        if self._points is None:
            self._points = _vectors(self._array)
        return self._points

    def __len__(self):
        return len(self._array)

    def __repr__(self):
        kind = "closed" if self.closed else "open"
        return f"<Tracer.Wire {kind}, {len(self.pieces)} pieces on faces {self.faces}, {len(self)} samples>"


class ObjectFrame(_FrameFields):
    """The intersection at one time: `wires` and every pair's `loops` (made when first asked
    for), `verified` (every pair's frame verified and every curve continued across the shared
    edges it reaches), `wire_count`, `loop_count`, `unjoined`, `points`."""

    __slots__ = ("time", "_core", "_fields", "_index", "_pairs", "_loops", "_wires")

    def __init__(self, core, fields, index, pairs):
        self._core, self._fields, self._index, self._pairs = core, fields, index, pairs
        self.time = fields["time"][index]
        self._loops = self._wires = None

    def _pair_loops(self):
        if self._loops is None:
            core, i = self._core, self._index
            self._loops = {}
            for p, (fa, fb, _, _) in enumerate(self._pairs):
                _, _, loops = core.pair_frame(p, i)
                view = _PairView(core, p)
                self._loops[p] = [PairLoop(view, i, j, array, closed, ends, (fa, fb), p)
                                  for j, (array, closed, ends) in enumerate(loops)]
        return self._loops

    @property
    def loops(self):
        return [l for p in sorted(self._pair_loops()) for l in self._pair_loops()[p]]

    @property
    def points(self):
        """The isolated points of the intersection at this time: at a frame at the very time
        of a first contact (or a last one), the contact point (FreeCAD.Vector), with no wire."""
        return _vector_list(self._core.frame_points(self._index))

    @property
    def wires(self):
        if self._wires is None:
            loops = self._pair_loops()
            self._wires = [Wire(array, closed, [loops[p][l] for p, l, _ in pieces], [r for _, _, r in pieces])
                           for array, closed, pieces in self._core.frame_wires(self._index)]
        return self._wires

    def __repr__(self):
        return f"<Tracer.ObjectFrame t={self.time:.6g}, {self.wire_count} wires>"


class ObjectTrackResult:
    """Frames, events and contact of a run on two shapes. `pairs` lists the tracked face pairs
    as (face of A, face of B, t0, t1 of the part of the run they were tracked on: where their
    swept boxes meet); the others cannot meet. `first_contact` is the first time the shapes
    touch (t0 if they already do; None if never) and `first_contact_point` where;
    `contact_intervals` and `contact_events` the intervals of contact and their ends; `events`
    every pair's events (PairEvent, with .faces) and the contact events, in time order."""

    def __init__(self, core_result, tolerance, run_forward):
        self._core = core_result
        self.tolerance = tolerance
        self._forward = run_forward
        self.pairs = core_result.pairs
        self._frame_fields = fields = core_result.frame_fields()
        self.frames = [ObjectFrame(core_result, fields, i, self.pairs) for i in range(len(fields["time"]))]
        self.stats = core_result.stats
        self.core_seconds = core_result.core_seconds
        self.core_cpu_seconds = core_result.core_cpu_seconds
        first = core_result.first_contact
        self.first_contact = None if first is None else first[0]
        self.first_contact_point = None if first is None else _vector(first[1])
        self.contact_intervals = [ContactInterval(*c) for c in core_result.contact_intervals]

    @property
    def frame_fields(self):
        return self._frame_fields

    @functools.cached_property
    def contact_events(self):
        return [ContactEvent(d, self.pairs) for d in self._core.contact_events]

    @functools.cached_property
    def pair_events(self):
        out = []
        for p, (fa, fb, _, _) in enumerate(self.pairs):
            out.extend(PairEvent(e, ua, ub, (fa, fb)) for e, ua, ub in self._core.pair_events(p))
        return out

    @functools.cached_property
    def events(self):
        sign = 1 if self._forward else -1
        # Stable: at one time, a pair's event comes before the contact event it makes.
        return sorted(self.pair_events + self.contact_events, key=lambda e: sign * e.time)

    @property
    def times(self):
        return [f.time for f in self.frames]

    def wire_counts(self):
        return list(self._frame_fields["wire_count"])

    def loop_counts(self):
        return list(self._frame_fields["loop_count"])

    def shape(self, i, tolerance=None):
        """Part compound with one wire per wire of frame i (B-spline edges within the
        tolerance; the pieces of a wire share a vertex at each join)."""
        n = len(self.frames)
        if not -n <= i < n:
            raise IndexError(f"frame {i} out of range (0..{n - 1})")
        tol = self.tolerance if tolerance is None else float(tolerance)
        return shape_from_brep(self._core.frame_brep(i % n, tol))

    def __len__(self):
        return len(self.frames)

    def __repr__(self):
        counts = self.wire_counts()
        return (f"<Tracer.ObjectTrackResult {len(self.frames)} frames, {len(self.pairs)} face pairs, "
                f"wire counts {min(counts, default=0)}..{max(counts, default=0)}, first contact {self.first_contact}>")


class ObjectTracker:
    """Tracks the intersection of two deforming shapes over [t0, t1]: `shapeA`, `shapeB` are
    Part shapes of any number of faces (solid, shell, compound) or lists of faces; `fieldA`,
    `fieldB` a field for every face or a list of one field per face. Options: those of
    Tracer.Tracker, and cull_slabs (time slabs of the swept boxes, default 64), join_distance
    (how close two pieces' ends must be to join; 0: 100 x tolerance), parallel (track the face
    pairs in parallel, default True). A face of a moving shape may slide in itself (a box's side
    face under a translation along it)."""

    # Not a Tracker subclass (Tracker(...) returns one, and would then initialise it again):
    # the argument checks are Tracker's own.
    _OPTIONS = Tracker._OPTIONS
    _number = staticmethod(Tracker._number)
    _track_options = Tracker._track_options
    _run_times = Tracker._run_times
    times = Tracker.times

    def __init__(self, shapeA, shapeB, fieldA=None, fieldB=None, t0=0.0, t1=1.0, tolerance=1e-7,
                 cull_slabs=64, join_distance=0.0, parallel=True, **options):
        self.t0, self.t1 = self._number(t0, "t0"), self._number(t1, "t1")
        if self.t0 == self.t1:
            raise InvalidInputError("t1 == t0: the time range is empty")
        self.tolerance = self._number(tolerance, "tolerance")
        if self.tolerance <= 0:
            raise InvalidInputError("tolerance must be positive")
        if isinstance(cull_slabs, bool) or not isinstance(cull_slabs, int) or cull_slabs < 1:
            raise InvalidInputError(f"cull_slabs: expected a positive integer, got {cull_slabs!r}")
        join_distance = self._number(join_distance, "join_distance")
        if join_distance < 0:
            raise InvalidInputError("join_distance must not be negative")
        opts = self._track_options(options)
        sides = []
        for name, shape, field in (("shapeA", shapeA, fieldA), ("shapeB", shapeB, fieldB)):
            shape, brep = _shape_of(shape, name)
            bases = _core.shape_surfaces(brep)
            fields = _fields_for(field, len(bases), "fieldA" if name == "shapeA" else "fieldB")
            surfaces = [f.surface(b, self.tolerance, self.t0, self.t1, require_transversal=False)
                        for b, f in zip(bases, fields)]
            sides.append((shape, fields, _core.ShapeSide(brep, surfaces)))
        (self.shapeA, self.fieldA, self._a), (self.shapeB, self.fieldB, self._b) = sides
        self._core = _core.ShapeTracker(self._a, self._b, self.t0, self.t1, opts, cull_slabs=cull_slabs,
                                        join_distance=join_distance, parallel=bool(parallel))

    @property
    def pairs(self):
        """The face pairs that will be tracked: (face of A, face of B, t0, t1)."""
        return self._core.pairs

    def run(self, frames=None, times=None, progress=None):
        """Frames at `frames` evenly spaced times, or at the given `times` (from t0 towards t1).
        progress(done, total, t) is called as the pairs' frames are made (total: frames x pairs);
        returning False cancels the run (CancelledError)."""
        return ObjectTrackResult(self._core.run(self._run_times(frames, times), progress), self.tolerance,
                                 self.t1 > self.t0)

    def __repr__(self):
        return (f"<Tracer.ObjectTracker {len(self.shapeA.Faces)} x {len(self.shapeB.Faces)} faces, "
                f"{len(self.pairs)} pairs tracked, on [{self.t0:g}, {self.t1:g}], tolerance {self.tolerance:g}>")
