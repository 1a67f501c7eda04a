"""Tracking intersection curves of two deforming faces: the macro API.

    tr = Tracer.Tracker(faceA, faceB, fieldA=Tracer.Translation(v), fieldB=Tracer.Static(),
                        t0=0.0, t1=1.0, tolerance=1e-7)
    res = tr.run(frames=201)          # or tr.run(times=[...])
    res.frames[i].loops[j].points     # FreeCAD.Vector samples, exact within the tolerance
    res.frames[i].loops[j].array      # the same as an n x 3 NumPy array (uv_a_array, uv_b_array)
    res.shape(i)                      # Part compound of B-spline edges for frame i

The samples stay in the C++ result; frames' loops, arrays and lists are made on first access.
"""

import functools
import json
import math

from .. import _core
from .errors import InvalidInputError
from .fields import Field, Static
from .shapes import shape_from_brep, surface_of


def _vector(t):
    import FreeCAD

    return FreeCAD.Vector(*t)


def _vectors(rows):
    """FreeCAD.Vector list of an n x 3 array's rows."""
    import FreeCAD

    return list(map(FreeCAD.Vector, *rows.T.tolist())) if len(rows) else []


def _vector_list(points):
    """FreeCAD.Vector list of (x, y, z) tuples."""
    import FreeCAD

    return [FreeCAD.Vector(*p) for p in points]


def _tuples(rows):
    """List of (u, v) tuples of an n x 2 array's rows."""
    return list(zip(*rows.T.tolist())) if len(rows) else []


class Loop:
    """One intersection curve at one time: ordered samples, a closed loop or an open segment.
    uv_a and uv_b are the samples' parameters on each face's own surface (as Part.Face.valueAt
    takes them). For a segment, `ends` holds two (surface, boundary) pairs, for its first and
    last sample: the face whose boundary the end lies on ('A' or 'B') and which boundary: an
    iso-line of that face's UV box ('u0', 'u1', 'v0', 'v1': u = umin, u = umax, v = vmin,
    v = vmax) or, on a face trimmed inside its box, one of its edges ('edge3': face.Edges[2]).
    A closed loop has `ends == []`.

    The samples as NumPy arrays: `array` (n x 3 float64: the points), `uv_a_array` and
    `uv_b_array` (n x 2). They are read-only and made from the C++ result when first asked for,
    like the lists (points: FreeCAD.Vector, uv_a, uv_b: (u, v) tuples), which are made from the
    arrays; each is kept once made."""

    __slots__ = ("closed", "ends", "_core", "_frame", "_index", "_array", "_uv_arrays", "_points", "_uv_lists")

    def __init__(self, core, frame, index, array, closed, ends):
        # core: the C++ result (frames and loops hold it, not the Python result, so that no
        # reference cycle keeps a dropped result's samples alive until the garbage collector).
        self._core, self._frame, self._index = core, frame, index
        self._array = array
        self.closed = closed
        self.ends = [tuple(e) for e in ends]
        self._uv_arrays = [None, None]
        self._points = None
        self._uv_lists = [None, None]

    @property
    def array(self):
        """The points, an n x 3 read-only float64 array."""
        return self._array

    def _uv_array(self, side):
        a = self._uv_arrays[side]
        if a is None:
            a = self._uv_arrays[side] = self._core.loop_face_parameters(self._frame, self._index, side)
        return a

    @property
    def uv_a_array(self):
        """(u, v) on face A's own surface, an n x 2 read-only float64 array."""
        return self._uv_array(0)

    @property
    def uv_b_array(self):
        """(u, v) on face B's own surface, an n x 2 read-only float64 array."""
        return self._uv_array(1)

    @property
    def points(self):
        """The points as FreeCAD.Vector."""
        if self._points is None:
            self._points = _vectors(self._array)
        return self._points

    def _uv_list(self, side):
        uv = self._uv_lists[side]
        if uv is None:
            uv = self._uv_lists[side] = _tuples(self._uv_array(side))
        return uv

    @property
    def uv_a(self):
        """(u, v) tuples on face A's own surface."""
        return self._uv_list(0)

    @property
    def uv_b(self):
        """(u, v) tuples on face B's own surface."""
        return self._uv_list(1)

    def __len__(self):
        return len(self._array)

    def length(self):
        """Length of the sample polygon (closing chord included for a closed loop)."""
        pts = self.points + (self.points[:1] if self.closed else [])
        return sum((b - a).Length for a, b in zip(pts, pts[1:]))

    def __repr__(self):
        kind = "closed" if self.closed else "open " + "-".join(f"{s}.{b}" for s, b in self.ends)
        return f"<Tracer.Loop {kind}, {len(self)} samples, length {self.length():.6g}>"


class _FrameFields:
    """The C++ frame's per-frame fields (loop_count, verified, ...) as attributes, by name. A
    subclass sets `_fields` (name -> one value per frame) and `_index` (its frame)."""

    __slots__ = ()

    def __getattr__(self, name):
        # Called only for names that are neither slots nor class attributes.
        fields = self._fields
        if name in fields:
            return fields[name][self._index]
        raise AttributeError(f"'{type(self).__name__}' object has no attribute {name!r}")


class Frame(_FrameFields):
    """The curves at one time. `sample_time` is the time the samples are exact at: `time`
    (even at an event's very time; only a frame there that cannot be vouched for, `verified`
    False, shows the curves just after the event).
    `loop_count` is len(loops) without making them. `loops` are made from the C++ result when
    first asked for (and kept): a frame whose loops are never asked for costs nothing more.
    Every per-frame field of the C++ frame is an attribute (see TrackResult.frame_fields).
    `points`: the isolated points of the intersection at the frame's time: where two static
    faces only touch, their contact points (Tracer.curves.ContactPoint, kind 'contact', the
    same at every time); for moving faces, at a frame at the very time of a creation or an
    annihilation, the contact point itself (FreeCAD.Vector; the curve there is that point, and
    no loop)."""

    __slots__ = ("time", "sample_time", "points", "_core", "_fields", "_index", "_loops")

    def __init__(self, core, fields, index, points=()):
        self._core, self._fields, self._index = core, fields, index
        self.time, self.sample_time = fields["time"][index], fields["sample_time"][index]
        self.points = list(points) + _vector_list(core.frame_points(index))
        self._loops = None

    @property
    def loops(self):
        if self._loops is None:
            core, i = self._core, self._index
            self._loops = [Loop(core, i, j, array, closed, ends)
                           for j, (array, closed, ends) in enumerate(core.frame_loops(i))]
        return self._loops

    def __repr__(self):
        return f"<Tracer.Frame t={self.time:.6g}, {self.loop_count} loops>"


class Event:
    """A topological event, in the direction the run goes. `kind`:

    - interior transitions: 'create', 'annihilate' (a closed loop appears or vanishes),
      'split', 'merge' (two arcs exchange partners: one curve becomes two, or two become one);
    - boundary tangencies (a curve touches a face's boundary): 'boundary_create',
      'boundary_annihilate' (a short segment appears or vanishes there), 'boundary_split'
      (an arc touching the boundary parts into two segment ends), 'boundary_merge' (two ends
      meet and join), 'loop_opens' (a closed loop reaches the boundary and becomes a
      segment), 'segment_closes' (a segment's two ends meet: it becomes a loop);
    - corners of a face: 'vertex_create', 'vertex_annihilate' (a segment across the corner is
      born or dies), 'vertex_jump' (an end passes from one boundary curve to the next); the
      same kinds where a boundary curve of A meets one of B on the intersection;
    - a cone's apex (where the face has no tangent plane), when the other face passes through
      it: 'create', 'annihilate' (a loop round the apex) or 'apex_pass' (arcs near the apex
      jump from one side of it to the other, the count unchanged), with `detail` 'apex',
      `surface` the cone's face and `boundary` 'apex'. The curves are seeded afresh just after
      it; `curves_before`, `curves_after` are set;
    - degenerate transitions: 'degenerate' (a parabolic point, a monkey saddle, a contact along
      a curve, as of a torus lowered flat onto a plane, or over an area, as of coplanar
      patches). No local surgery is known to be right there: the curves are seeded afresh just
      after it, so the curves after it are right; `detail` says what is known: 'create',
      'annihilate' (an extremum of higher order), 'split', 'merge', 'switch' (a degenerate
      saddle), 'no_change' (one arc passes through the point), 'monkey_saddle' (three arcs
      cross), 'saddle_<k>' (k arcs), 'contact_curve',
      'contact_area', or 'unknown'. `branches` is the number of arc ends at an isolated point
      at the event time (0 an extremum, 4 a saddle, 6 a monkey saddle; -1 unknown),
      `dimension` 0 for an isolated point, 1 or 2 for a contact set, `extent` the set's
      bounding box (two FreeCAD.Vector; the point itself for an isolated one), and
      `curves_before`, `curves_after` the counts of the pair's curves just either side. For
      other kinds `detail` is '' and the counts are -1.

    For boundary events `surface` is 'A' or 'B' (whose boundary) and `boundary` the curve
    ('u0', ...) or corner ('u0v1', ...); where A's boundary meets B's, `surface` is 'AB' and
    `boundary` names both curves, A's first ('u1/v0'). Both are '' for interior events."""

    __slots__ = ("kind", "time", "point", "uv_a", "uv_b", "offset", "surface", "boundary",
                 "detail", "branches", "dimension", "extent", "curves_before", "curves_after",
                 "reseeded")

    def __init__(self, core_event, uv_a, uv_b):
        self.kind = core_event.kind
        self.time = core_event.time
        self.offset = core_event.offset
        self.surface = core_event.surface
        self.boundary = core_event.boundary
        self.point = _vector(core_event.point)
        self.uv_a = uv_a
        self.uv_b = uv_b
        self.detail = core_event.detail
        self.branches = core_event.branches
        self.dimension = core_event.dimension
        lo, hi = core_event.extent
        self.extent = (_vector(lo), _vector(hi))
        self.curves_before = core_event.curves_before
        self.curves_after = core_event.curves_after
        self.reseeded = core_event.reseeded

    def __repr__(self):
        p = self.point
        where = f" on {self.surface}.{self.boundary}" if self.boundary else ""
        if self.kind == "degenerate":
            where = f" ({self.detail})"
        return f"<Tracer.Event {self.kind}{where} t={self.time:.9g} at ({p.x:.6g}, {p.y:.6g}, {p.z:.6g})>"


class TrackResult:
    """Frames, events and statistics of one run. The samples stay in the C++ result: a frame's
    loops, their arrays and their lists are made when first asked for. `frame_fields` holds the
    per-frame scalars as lists over the frames (time, sample_time, loop_count, ...), `stats` the
    tracker's counters, `core_seconds` and `core_cpu_seconds` the wall and CPU time of the C++
    run (the rest of Tracker.run's time is this result's making)."""

    def __init__(self, core_result, tolerance, contact_points=()):
        self._core = core_result
        self.tolerance = tolerance
        self._frame_fields = fields = core_result.frame_fields()
        self.frames = [Frame(core_result, fields, i, contact_points) for i in range(len(fields["time"]))]
        self.stats = core_result.stats
        self.core_seconds = core_result.core_seconds
        self.core_cpu_seconds = core_result.core_cpu_seconds

    @property
    def frame_fields(self):
        return self._frame_fields

    @functools.cached_property
    def events(self):
        return [Event(e, ua, ub) for e, (ua, ub) in zip(self._core.events, self._core.event_face_parameters())]

    @functools.cached_property
    def transitions(self):
        """Every transition point in [t0, t1]: (time, type, point) with type 'minimum',
        'maximum', 'saddle' or 'degenerate'."""
        return [(p.time, p.type, _vector(p.point)) for p in self._core.transitions]

    @functools.cached_property
    def boundary_points(self):
        """Every boundary point in [t0, t1]: (time, 'tangency', 'corner', 'crossing' or 'apex',
        surface, boundary, point)."""
        return [(p["time"], p["kind"], p["surface"], p["boundary"], _vector(p["point"]))
                for p in self._core.boundary_points]

    @property
    def times(self):
        return [f.time for f in self.frames]

    def loop_counts(self):
        return list(self._frame_fields["loop_count"])

    def shape(self, i, tolerance=None):
        """Part compound with one B-spline edge per loop of frame i, within the tolerance of
        the exact intersection (samples are added where the interpolant strays)."""
        n = len(self.frames)
        if not -n <= i < n:
            raise IndexError(f"frame {i} out of range (0..{n - 1})")
        tol = self.tolerance if tolerance is None else float(tolerance)
        return shape_from_brep(self._core.frame_brep(i % n, tol))

    def to_dict(self):
        return {
            "tolerance": self.tolerance,
            "frames": [
                {
                    "time": f.time,
                    "sample_time": f.sample_time,
                    "loops": [
                        {
                            "closed": l.closed,
                            "ends": [list(e) for e in l.ends],
                            "points": l.array.tolist(),
                            "uv_a": l.uv_a_array.tolist(),
                            "uv_b": l.uv_b_array.tolist(),
                        }
                        for l in f.loops
                    ],
                }
                for f in self.frames
            ],
            "events": [
                {"kind": e.kind, "time": e.time, "point": [e.point.x, e.point.y, e.point.z],
                 "uv_a": list(e.uv_a), "uv_b": list(e.uv_b), "surface": e.surface,
                 "boundary": e.boundary, "detail": e.detail}
                for e in self.events
            ],
            "stats": dict(self.stats),
        }

    def to_json(self, path):
        """Writes frames, events and statistics as JSON (from the samples' arrays)."""
        text = json.dumps(self.to_dict())  # one shot, by the C encoder (json.dump streams in Python)
        with open(path, "w") as out:
            out.write(text)

    def __len__(self):
        return len(self.frames)

    def __repr__(self):
        return (f"<Tracer.TrackResult {len(self.frames)} frames, {len(self.events)} events, "
                f"loop counts {min(self.loop_counts(), default=0)}..{max(self.loop_counts(), default=0)}>")


class Tracker:
    """Tracks the intersection curves of two deforming faces over [t0, t1].

    Each face deforms as X(s,t) = x(s) + t U(s) with its field (Static, Translation, Morph,
    NormalOffset or Poles), or moves rigidly (Rotation, Screw, Placements: X = g(t)(x + t U),
    with an optional NormalOffset or Poles deformation in the face's frame). Options: tolerance (|X^ - X| of every sample), evolution
    ('zeta', 'eta' or 'chi'), max_spacing, min_spacing, max_turning (sampling bounds),
    max_step (largest time step), events (find and apply topological events, default True),
    boundaries (find and apply the boundary events of open faces, default True),
    event_radius (surgery radius around an event, relative to the surfaces' size).
    Open faces give segments whose ends lie on the faces' boundaries (Loop.ends): the iso-lines
    of a face's UV box, or the edges of a face trimmed inside its box (a hole, a fillet-cut
    corner), within the face's own wires.
    """

    def __new__(cls, faceA, faceB, *args, faceC=None, fieldC=None, **kwargs):
        """With faceC (and fieldC), the tracker of three faces: the curves of each pair and the
        triple points (Tracer.api.three.ThreeTracker). With a shape of many faces (a solid, a
        shell, a compound) or a list of faces on either side, the tracker of whole objects
        (Tracer.api.objects.ObjectTracker)."""
        from .objects import ObjectTracker, is_object

        if is_object(faceA) or is_object(faceB):
            if faceC is not None:
                raise InvalidInputError("faceC: three faces only; whole objects are tracked two at a time")
            return ObjectTracker(faceA, faceB, *args, **kwargs)
        if faceC is None:
            return super().__new__(cls)
        from .three import ThreeTracker

        return ThreeTracker(faceA, faceB, faceC, *args, fieldC=fieldC, **kwargs)

    _OPTIONS = ("evolution", "max_spacing", "min_spacing", "max_turning", "max_step",
                "max_refine_iterations", "parallel_threshold", "events", "boundaries", "event_radius")

    def __init__(self, faceA, faceB, fieldA=None, fieldB=None, t0=0.0, t1=1.0, tolerance=1e-7,
                 faceC=None, fieldC=None, **options):
        fieldA = Static() if fieldA is None else fieldA
        fieldB = Static() if fieldB is None else fieldB
        for name, f in (("fieldA", fieldA), ("fieldB", fieldB)):
            if not isinstance(f, Field):
                raise InvalidInputError(
                    f"{name}: expected a Tracer field (Static, Translation, Morph, NormalOffset, "
                    f"Poles, Rotation, Screw, Placements), got {type(f).__name__}")
        self.t0, self.t1 = self._number(t0, "t0"), self._number(t1, "t1")
        if self.t0 == self.t1:
            raise InvalidInputError("t1 == t0: the time range is empty")
        self.tolerance = self._number(tolerance, "tolerance")
        if self.tolerance <= 0:
            raise InvalidInputError("tolerance must be positive")
        self.fieldA, self.fieldB = fieldA, fieldB
        self._faces = (faceA, faceB)
        self._contacts = None
        opts = self._track_options(options)
        baseA, baseB = surface_of(faceA, "faceA"), surface_of(faceB, "faceB")
        self._a = fieldA.surface(baseA, self.tolerance, self.t0, self.t1)
        self._b = fieldB.surface(baseB, self.tolerance, self.t0, self.t1)
        self._core = _core.Tracker(self._a, self._b, self.t0, self.t1, opts)

    def _track_options(self, options):
        """The core TrackOptions of the keyword options (and self.tolerance)."""
        opts = _core.TrackOptions()
        opts.tolerance = self.tolerance
        for key, value in options.items():
            if key not in self._OPTIONS:
                raise InvalidInputError(f"unknown option {key!r}; known: {', '.join(self._OPTIONS)}")
            setattr(opts, key, value)
        return opts

    @staticmethod
    def _number(x, name):
        try:
            v = float(x)
        except (TypeError, ValueError):
            raise InvalidInputError(f"{name}: expected a number, got {x!r}") from None
        if not math.isfinite(v):
            raise InvalidInputError(f"{name} is NaN or infinite")
        return v

    def times(self, frames):
        """`frames` evenly spaced times from t0 to t1 inclusive."""
        if isinstance(frames, bool) or not isinstance(frames, int):
            raise InvalidInputError(f"frames: expected an integer, got {frames!r}")
        if frames < 1:
            raise InvalidInputError(f"frames must be at least 1, got {frames}")
        return self._core.even_times(frames)

    def run(self, frames=None, times=None, progress=None):
        """Frames at `frames` evenly spaced times, or at the given `times` (from t0 towards t1).

        progress(done, total, t) is called after each frame; returning False cancels the run
        (CancelledError)."""
        res = self._core.run(self._run_times(frames, times), progress)
        return TrackResult(res, self.tolerance, self.contact_points())

    def _run_times(self, frames, times):
        if (frames is None) == (times is None):
            raise InvalidInputError("run: give either frames=N or times=[...]")
        if times is None:
            return self.times(frames)
        times = [self._number(t, "time") for t in times]
        if not times:
            raise InvalidInputError("run: times is empty")
        return times

    def contact_points(self):
        """Two static faces: the isolated points where they only touch (Tracer.curves.intersect's
        .points, by the subdivision solver on the tangency system), computed once. [] when a face
        moves: a moving contact is an event (res.events), at its exact time."""
        if self._contacts is None:
            both_static = isinstance(self.fieldA, Static) and isinstance(self.fieldB, Static)
            if both_static:
                from . import curves

                self._contacts = list(curves.intersect(*self._faces).points)
            else:
                self._contacts = []
        return self._contacts

    def __repr__(self):
        return (f"<Tracer.Tracker {self.fieldA!r} x {self.fieldB!r} on [{self.t0:g}, {self.t1:g}], "
                f"tolerance {self.tolerance:g}>")
