"""The parametric Track feature: two (or three) linked faces, their deformations and times in;
frame sketches, 3D curves, an event sheet and a timeline plot out. With a third face (FaceC)
the Track follows the curves of the three pairs (A-B, A-C, B-C) and the triple points where
all three faces meet: each frame's curves meet there in common vertices, and a point feature
per frame marks them.

Macro equivalent of the Track command::

    track = Tracer.makeTrack(doc, faces=[(torus, 'Face1'), (plane, 'Face1')],
                             fields=[Tracer.Translation(FreeCAD.Vector(0, 0, -4)), Tracer.Static()],
                             t0=0.0, t1=1.0, frames=21, tolerance=1e-7)
    track.Frames, track.Events, track.Time
    track3 = Tracer.makeTrack(doc, faces=[(a, 'Face1'), (b, 'Face1'), (c, 'Face1')],
                              fields=[Tracer.Static(), Tracer.Static(), Tracer.Translation(v)])
    track3.TriplePoints          # one vertex compound per frame
    # Whole objects: link an object (no sub-element) on either side; its faces all move
    trackO = Tracer.makeTrack(doc, faces=[(sphere, ''), (body, '')],
                              fields=[Tracer.Translation(v), Tracer.Static()])
    trackO.Curves[i]             # the frame's wires (closed ones are closed TopoDS_Wires)
    trackO.FirstContact, trackO.ContactIntervals
"""

import math
import os

import FreeCAD

from ..api import fields as F
from . import preferences, samples
from .document import NoState, keeping_error, linked_shape, property_adder, recompute_new, transaction
from ..api.errors import InvalidInputError, TracerError
from ..api.tracking import Tracker

FIELD_KINDS = ["Static", "Translation", "Morph", "NormalOffset", "Rotation", "Screw", "Placements"]
MOTION_KINDS = ("Rotation", "Screw", "Placements")
EVOLUTIONS = ["zeta", "eta", "chi"]
EVENT_COLUMNS = ["Time", "Kind", "X", "Y", "Z", "uA", "vA", "uB", "vB", "Surface", "Boundary"]
EVENT_CELLS = "ABCDEFGHIJK"
THREE_EVENT_COLUMNS = EVENT_COLUMNS + ["Pair", "uC", "vC"]  # a three-face Track's sheet
THREE_EVENT_CELLS = "ABCDEFGHIJKLMN"
OBJECT_EVENT_COLUMNS = EVENT_COLUMNS + ["Faces"]  # a Track of whole objects: (face of A)-(face of B)
OBJECT_EVENT_CELLS = "ABCDEFGHIJKL"
NAN = float("nan")


def _linked_face(link, what):
    """The face a PropertyLinkSub value (obj, ['FaceN']) points to."""
    return linked_shape(link, what)


def _linked_side(link, what):
    """What a side of a Track links: a face (obj, ['FaceN']), or a whole object (obj, []): its
    shape, with all its faces."""
    return linked_shape(link, what, single_face=False)


def _time_decimals(t0, t1, frames):
    spacing = abs(t1 - t0) / max(frames - 1, 1)
    return max(3, int(math.ceil(-math.log10(spacing))) + 1) if spacing > 0 else 3


class TrackFeature(NoState):
    """Proxy of a Part::FeaturePython Track. execute() reads the properties and runs the core."""

    def __init__(self, obj):
        self._add_properties(obj)
        obj.Proxy = self

    @staticmethod
    def _add_properties(obj):
        add = property_adder(obj)
        for side in ("A", "B", "C"):
            group = f"Surface {side}"
            add("App::PropertyLinkSub", f"Face{side}", group, f"Face {side}: (object, 'FaceN')" +
                (", or a whole object (object, no sub-element): all its faces" if side != "C" else "") +
                (" (optional: a third face; the Track then follows the three pairs' curves and their"
                 " triple points)" if side == "C" else ""))
            add("App::PropertyEnumeration", f"Field{side}", group, "How the face deforms")
            setattr(obj, f"Field{side}", FIELD_KINDS)
            add("App::PropertyVector", f"Vector{side}", group, "Translation over [T0, T1]",
                FreeCAD.Vector(0, 0, 0))
            add("App::PropertyLinkSub", f"Target{side}", group, "Morph target face")
            add("App::PropertyFloat", f"Distance{side}", group, "Normal offset distance over [T0, T1] (with a "
                "Rotation, Screw or Placements: the face also offsets along its normals, in its own frame)", 0.0)
            add("App::PropertyVector", f"Center{side}", group, "Rotation or Screw: a point on the axis",
                FreeCAD.Vector(0, 0, 0))
            add("App::PropertyVector", f"Axis{side}", group, "Rotation or Screw: the axis direction",
                FreeCAD.Vector(0, 0, 1))
            add("App::PropertyFloat", f"Angle{side}", group, "Rotation or Screw: the turn over [T0, T1], degrees", 0.0)
            add("App::PropertyFloat", f"Advance{side}", group, "Screw: the slide along the axis over [T0, T1]", 0.0)
            add("App::PropertyFloatList", f"KeyTimes{side}", group, "Placements: the keyframes' times")
            add("App::PropertyPlacementList", f"KeyPlacements{side}", group,
                "Placements: the face's placement at each keyframe (the face as linked is at the first)")
        add("App::PropertyFloat", "T0", "Time", "Start time", 0.0)
        add("App::PropertyFloat", "T1", "Time", "End time", 1.0)
        add("App::PropertyInteger", "FrameCount", "Time", "Frames from T0 to T1 inclusive", 21)
        add("App::PropertyFloat", "Time", "Time", "Show the curves at exactly this time", 0.0)
        add("App::PropertyFloat", "Tolerance", "Tracking", "Largest distance of a sample from either surface", 1e-7)
        add("App::PropertyEnumeration", "Evolution", "Tracking", "Evolution vector field (paper section 2)")
        obj.Evolution = EVOLUTIONS
        add("App::PropertyLinkList", "Frames", "Results", "Frame sketches, in time order")
        add("App::PropertyLinkList", "Curves", "Results", "3D curves of each frame")
        add("App::PropertyLinkList", "TriplePoints", "Results",
            "Triple points of each frame (vertex compounds; three faces only)")
        add("App::PropertyLink", "EventSheet", "Results", "Spreadsheet of the events")
        add("App::PropertyStringList", "Events", "Results", "kind;time;x;y;z;uA;vA;uB;vB;surface;boundary per event")
        add("App::PropertyString", "Timeline", "Results", "Timeline plot (PNG)")
        add("App::PropertyFloatList", "UnverifiedTimes", "Results",
            "Times of the frames the tracker could not vouch for (their sketches say '(unverified)')")
        add("App::PropertyInteger", "Fallbacks", "Results",
            "Events and evolutions recovered by seeding the curves afresh (res.stats)")
        add("App::PropertyString", "FirstContact", "Results",
            "Whole objects: the time the two first touch ('' if they never do)")
        add("App::PropertyStringList", "ContactIntervals", "Results",
            "Whole objects: 'begin;end' of every interval of contact")
        add("App::PropertyInteger", "SketchEvery", "Results", "Every k-th frame (and the last) gets a "
            "sketch and a 3D curve feature: 1 every frame, 0 none (Time shows any time), -1 every frame "
            "up to 101 frames, else about 101 of them", 1)
        samples.add_property(obj)  # every frame's samples, one file
        for name in ("Frames", "Curves", "TriplePoints", "EventSheet", "Events", "Timeline",
                     "UnverifiedTimes", "Fallbacks", "FirstContact", "ContactIntervals"):
            obj.setEditorMode(name, 1)  # read-only in the property editor

    # --- inputs ---------------------------------------------------------------------------

    @staticmethod
    def field_of(obj, side):
        kind = getattr(obj, f"Field{side}")
        if kind == "Static":
            return F.Static()
        if kind == "Translation":
            return F.Translation(getattr(obj, f"Vector{side}"))
        if kind == "NormalOffset":
            return F.NormalOffset(getattr(obj, f"Distance{side}"))
        if kind in MOTION_KINDS:
            distance = getattr(obj, f"Distance{side}")
            deformation = F.NormalOffset(distance) if distance else None
            if kind == "Placements":
                return F.Placements(getattr(obj, f"KeyTimes{side}"), getattr(obj, f"KeyPlacements{side}"),
                                    deformation=deformation)
            center, axis, angle = getattr(obj, f"Center{side}"), getattr(obj, f"Axis{side}"), getattr(obj, f"Angle{side}")
            if kind == "Rotation":
                return F.Rotation(center, axis, angle, deformation=deformation)
            return F.Screw(center, axis, angle, getattr(obj, f"Advance{side}"), deformation=deformation)
        target = getattr(obj, f"Target{side}")
        return F.Morph(_linked_face(target, f"Morph target of face {side}"))

    def tracker(self, obj):
        faceA = _linked_side(obj.FaceA, "Face A")
        faceB = _linked_side(obj.FaceB, "Face B")
        three = {}
        if is_three(obj):
            three = {"faceC": _linked_face(obj.FaceC, "Face C"), "fieldC": self.field_of(obj, "C")}
        return Tracker(faceA, faceB, fieldA=self.field_of(obj, "A"), fieldB=self.field_of(obj, "B"),
                       t0=obj.T0, t1=obj.T1, tolerance=obj.Tolerance, evolution=obj.Evolution, **three)

    # --- recompute -------------------------------------------------------------------------

    def execute(self, obj):
        with keeping_error(self):  # for makeTrack, which re-raises it
            tracker = self.tracker(obj)
            # A three-face run reports the three pairs' frames and the triple points' (4 per frame).
            steps = obj.FrameCount * (4 if is_three(obj) else 1)
            res = tracker.run(frames=obj.FrameCount, progress=_Progress(steps))
            self._store(obj, res)  # fitting the edges may fail too (GeometryKernelError)
            self._show_time(obj, tracker, res)

    def _store(self, obj, res):
        import Part

        doc = obj.Document
        three = is_three(obj)
        objects = hasattr(res, "first_contact")  # an ObjectTrackResult
        decimals = _time_decimals(obj.T0, obj.T1, obj.FrameCount)
        periods = (0.0, 0.0)
        if not objects:
            surface = _linked_face(obj.FaceA, "Face A").Surface
            periods = (surface.UPeriod() if surface.isUPeriodic() else 0.0,
                       surface.VPeriod() if surface.isVPeriodic() else 0.0)
        sketches, curves, points = list(obj.Frames), list(obj.Curves), list(obj.TriplePoints)
        chosen = preferences.sketched_frames(len(res.frames), obj.SketchEvery)
        for children, keep in ((sketches, len(chosen)), (curves, len(chosen)), (points, len(chosen) if three else 0)):
            while len(children) > keep:
                doc.removeObject(children.pop().Name)
        for slot, i in enumerate(chosen):  # slot: the child's place, i: the frame's
            frame = res.frames[i]
            stamp = f"t={frame.time:.{decimals}f}"
            if slot >= len(sketches):
                sketches.append(doc.addObject("Sketcher::SketchObject", f"{obj.Name}Frame"))
            if slot >= len(curves):
                curves.append(_new_curve_feature(doc, f"{obj.Name}Curves"))
            if three:
                edges = res.edges(i) if frame.loops else []
                shape = Part.makeCompound([e for _, e in edges])
                space = _fill_three_sketch(sketches[slot], frame, periods)
                _set_pairs(curves[slot], "Pair of faces of each edge of Shape", [_pair_name(p) for p, _ in edges])
                if slot >= len(points):
                    points.append(_new_point_feature(doc, f"{obj.Name}TriplePoints"))
                points[slot].Shape = Part.makeCompound([Part.Vertex(p.point) for p in frame.triple_points])
                points[slot].Label = f"{obj.Label} triple points {stamp}"
            elif objects:
                shape = res.shape(i) if frame.wire_count else Part.Compound([])
                space = _fill_object_sketch(sketches[slot], frame, shape)
                _set_wire_faces(curves[slot], frame)
            else:
                shape = res.shape(i) if frame.loops else Part.Compound([])
                space = _fill_sketch(sketches[slot], frame, shape, periods)
            suffix = {"3D": "", "uv": " (uv of A)", "none": " (not planar: see its curves)"}[space]
            sketches[slot].Label = (f"{obj.Label} {stamp}" + suffix
                                    + ("" if getattr(frame, "verified", True) else " (unverified)"))
            _set_info(sketches[slot], frame.time, space)
            curves[slot].Shape = shape
            curves[slot].Label = f"{obj.Label} curves {stamp}"
        obj.Frames, obj.Curves, obj.TriplePoints = sketches, curves, points
        obj.UnverifiedTimes = [f.time for f in res.frames if not getattr(f, "verified", True)]
        stats = getattr(res, "stats", None) or {}
        obj.Fallbacks = int(stats.get("fallbacks", 0)) + int(stats.get("evolution_reseeds", 0))
        obj.Events = [";".join(_event_fields(e, three, objects)) for e in res.events]
        obj.FirstContact = repr(res.first_contact) if objects and res.first_contact is not None else ""
        obj.ContactIntervals = [f"{c.begin!r};{c.end!r}" for c in res.contact_intervals] if objects else []
        obj.EventSheet = _fill_event_sheet(obj, res, three, objects)
        obj.Timeline = _plot(obj, res)
        samples.write(obj, res)
        for child in sketches + curves + points + [obj.EventSheet]:
            child.recompute()
            child.purgeTouched()

    def _show_time(self, obj, tracker=None, res=None):
        """Puts the curves at exactly obj.Time into the Track's Shape (evolved on demand; a
        three-face Track takes the frame of `res` at that time when there is one)."""
        import Part

        lo, hi = min(obj.T0, obj.T1), max(obj.T0, obj.T1)
        t = min(max(obj.Time, lo), hi)
        index = 0
        if res is not None and is_three(obj):
            index = next((k for k, f in enumerate(res.frames) if f.time == t), None)
        if res is None or index is None or not is_three(obj):
            tracker = tracker or self.tracker(obj)
            res, index = tracker.run(times=[t]), 0
        # No curves: a null shape, which Part's view provider draws as nothing (an empty compound
        # would leave the last curves drawn).
        frame = res.frames[index]
        empty = not (frame.wire_count if hasattr(frame, "wire_count") else frame.loops)
        obj.Shape = Part.Shape() if empty else res.shape(index)

    def onChanged(self, obj, prop):
        if prop == "Time" and "Restore" not in obj.State and (obj.Frames or getattr(obj, "Samples", "")):
            try:
                self._show_time(obj)
            except TracerError as e:
                FreeCAD.Console.PrintError(f"Tracer: cannot show t={obj.Time}: {e}\n")

    def onDocumentRestored(self, obj):
        self._add_properties(obj)  # properties added by newer versions
        if FreeCAD.GuiUp:
            _attach_view_provider(obj)

    # FreeCAD 0.20 serialises proxies through both of these pairs.


class _Progress:
    """Progress callback: a FreeCAD progress indicator (cancellable in the GUI) and console lines."""

    def __init__(self, total):
        self.total = total
        self.indicator = None
        try:
            self.indicator = FreeCAD.Base.ProgressIndicator()
            self.indicator.start("Tracer: tracking", total)
        except Exception:
            self.indicator = None

    def __call__(self, done, total, t):
        if total != self.total and self.indicator is not None:
            # Whole objects report the face pairs' frames: restart on their count.
            self.indicator.stop()
            self.indicator.start("Tracer: tracking", total)
        self.total = total
        if done == total or done % max(1, total // 10) == 0:
            FreeCAD.Console.PrintMessage(f"Tracer: frame {done}/{total}, t={t:.6g}\n")
        if self.indicator is not None:
            try:
                self.indicator.next(True)
            except Exception:  # the user pressed cancel
                self.indicator.stop()
                self.indicator = None
                return False
            if done == total:
                self.indicator.stop()
                self.indicator = None
        return True


def _set_info(sketch, time, space):
    if "TracerTime" not in sketch.PropertiesList:
        sketch.addProperty("App::PropertyFloat", "TracerTime", "Tracer", "Time of this frame")
        sketch.addProperty("App::PropertyString", "TracerSpace", "Tracer",
                           "'3D': the sketch lies in the loops' plane; 'uv A': in face A's (u, v) plane; "
                           "'none': whole objects' wires that lie in no plane (the frame's curves hold them)")
    sketch.TracerTime = time
    sketch.TracerSpace = {"3D": "3D", "uv": "uv A"}.get(space, "none")


def _set_wire_faces(curves, frame):
    """Per wire of a whole-objects frame, the faces of its pieces ('A3/B7 A4/B7': shape.Faces
    indices from 1, as FreeCAD names them), in a TracerWireFaces property."""
    if "TracerWireFaces" not in curves.PropertiesList:
        curves.addProperty("App::PropertyStringList", "TracerWireFaces", "Tracer",
                           "Per wire of Shape, the faces of its pieces: 'A<i>/B<j>' (FaceN numbering)")
        curves.setEditorMode("TracerWireFaces", 1)
    curves.TracerWireFaces = [" ".join(f"A{a + 1}/B{b + 1}" for a, b in w.faces) for w in frame.wires]


def _fill_object_sketch(sketch, frame, shape):
    """A whole-objects frame: its wires in their plane when they lie in one ('3D'); else the
    sketch stays empty ('none': a sketch is planar, and the wires run over several faces, so
    there is no one face's (u, v) plane for them; the frame's curves feature holds them)."""
    sketch.deleteAllGeometry()
    sketch.Placement = FreeCAD.Placement()
    if not frame.wire_count:
        _add_points(sketch, getattr(frame, "points", []))
        return "3D"
    plane = _plane_of(shape)
    if plane is None:
        return "none"
    _fill_planar(sketch, shape, plane, frame.wires[0].points[0])
    return "3D"


def _add_points(sketch, points):
    """A frame at the very time of a creation or an annihilation: its curve is the contact
    point. One point: the sketch placed there, holding a point at its origin (more than one
    point lie in no one plane in general: the first is taken, the rest are in frame.points)."""
    import Part

    points = [p for p in points if isinstance(p, FreeCAD.Vector)]
    if not points:
        return
    sketch.Placement = FreeCAD.Placement(points[0], FreeCAD.Rotation())
    sketch.addGeometry(Part.Point(FreeCAD.Vector(0, 0, 0)), False)


def _fill_planar(sketch, shape, plane, point):
    """The shape's edges into the sketch, placed in `plane` (through its projection of point)."""
    import Part

    normal = plane.Axis
    origin = plane.projectPoint(point)
    placement = FreeCAD.Placement(origin, FreeCAD.Rotation(FreeCAD.Vector(0, 0, 1), normal))
    sketch.Placement = placement
    inverse = placement.inverse().toMatrix()
    for edge in shape.Edges:
        # A loop fitted in pieces (a tiny loop at its creation time) has line segments too:
        # every piece goes in as a B-spline over the edge's own range.
        curve = (edge.Curve if isinstance(edge.Curve, Part.BSplineCurve) else edge.toNurbs().Edges[0].Curve).copy()
        curve.transform(inverse)
        for k, p in enumerate(curve.getPoles(), start=1):
            curve.setPole(k, FreeCAD.Vector(p.x, p.y, 0), curve.getWeight(k))
        sketch.addGeometry(curve, False)


def is_three(obj):
    """True for a Track with a third face linked (FaceC)."""
    link = getattr(obj, "FaceC", None)
    return bool(link) and link[0] is not None


def _pair_name(pair):
    return "-".join(pair)


def _set_pairs(child, doc, names):
    """Per geometry or edge, the pair of faces it belongs to ('A-B', 'A-C', 'B-C'; 'triple'
    for a triple point), in a TracerPairs property."""
    if "TracerPairs" not in child.PropertiesList:
        child.addProperty("App::PropertyStringList", "TracerPairs", "Tracer", doc)
        child.setEditorMode("TracerPairs", 1)
    child.TracerPairs = names


def _new_curve_feature(doc, name):
    """A frame's 3D curve feature, drawn in the preferences' frame curve colour and width."""
    feature = doc.addObject("Part::Feature", name)
    if FreeCAD.GuiUp and feature.ViewObject is not None:
        feature.ViewObject.LineColor = preferences.rgb(preferences.value("FrameCurveColor"))
        feature.ViewObject.LineWidth = preferences.value("LineWidth")
    return feature


def _new_point_feature(doc, name):
    feature = doc.addObject("Part::Feature", name)
    if FreeCAD.GuiUp and feature.ViewObject is not None:
        feature.ViewObject.PointSize = 14  # above the Track's own points (10)
        feature.ViewObject.PointColor = (1.0, 0.85, 0.0)
    return feature


def _pieces(seq, closed, cuts):
    """Sub-sequences of `seq` from each vertex index in `cuts` (sorted) to the next (round the
    end of a closed sequence); for an open one also from its start and to its end (the core's
    piecesBetween, triple_cut.h)."""
    from .. import _core

    n = len(seq)
    out = []
    for a, b in _core.pieces_between(n, closed, [(k, -1) for k in cuts]):
        if closed and cuts and b <= a:
            b += n  # round the end (one vertex: the whole loop, back to it)
        out.append([seq[k % n] for k in range(a, b + 1)])
    return out


def _fill_three_sketch(sketch, frame, periods):
    """A three-face frame in face A's (u, v) plane: the A-B and A-C curves (cut at the triple
    points) and the triple points as construction points. The B-C curves lie off face A: they
    are in the frame's 3D curves only. (The three pairs' curves are planar together only in
    degenerate cases, so there is no 3D sketch.) TracerPairs names the pair of each geometry.
    Returns 'uv', or '3D' for an empty frame."""
    import Part

    sketch.deleteAllGeometry()
    sketch.Placement = FreeCAD.Placement()
    names = []
    for loop in frame.loops:
        if loop.pair[0] != "A":
            continue
        for piece in _pieces(loop.uv_a, loop.closed, [k for k, _ in loop.vertices]):
            _add_uv_curve(sketch, piece, loop.closed and not loop.vertices, periods)
            names.append(_pair_name(loop.pair))
    for p in frame.triple_points:
        sketch.addGeometry(Part.Point(FreeCAD.Vector(p.uv_a[0], p.uv_a[1], 0)), True)
        names.append("triple")
    _set_pairs(sketch, "Pair of faces of each geometry ('triple': a triple point)", names)
    return "uv" if frame.loops else "3D"


def _plane_of(shape):
    try:
        return shape.findPlane(1e-7)
    except Exception:
        return None


def _add_uv_curve(sketch, uv, closed, periods):
    """A B-spline through the (u, v) samples: periodic for a closed loop, from a point to its
    copy one period on for a loop round a periodic direction."""
    import Part

    pts = [FreeCAD.Vector(u, v, 0) for (u, v) in _unwrapped(uv, periods)]
    curve = Part.BSplineCurve()
    if closed and _winds(uv, periods):
        first = _unwrapped(list(uv) + list(uv[:1]), periods)[-1]
        pts.append(FreeCAD.Vector(first[0], first[1], 0))
        curve.interpolate(pts)
    else:
        curve.interpolate(pts, PeriodicFlag=closed)
    sketch.addGeometry(curve, False)


def _fill_sketch(sketch, frame, shape, periods=(0.0, 0.0)):
    """Loops as B-spline geometry: in their plane when planar, else in face A's (u, v) plane.
    Returns '3D' or 'uv'."""
    import Part

    sketch.deleteAllGeometry()
    if not frame.loops:
        sketch.Placement = FreeCAD.Placement()
        _add_points(sketch, getattr(frame, "points", []))
        return "3D"
    plane = _plane_of(shape)
    if plane is not None:
        _fill_planar(sketch, shape, plane, frame.loops[0].points[0])
        return "3D"
    sketch.Placement = FreeCAD.Placement()
    for loop in frame.loops:
        _add_uv_curve(sketch, loop.uv_a, loop.closed, periods)
    return "uv"


def _unwrapped(uv, periods):
    """The (u, v) sequence made continuous across periodic seams."""
    out = []
    for u, v in uv:
        if out:
            pu, pv = out[-1]
            if periods[0]:
                u += periods[0] * round((pu - u) / periods[0])
            if periods[1]:
                v += periods[1] * round((pv - v) / periods[1])
        out.append((u, v))
    return out


def _winds(uv, periods):
    """True if the closed sequence goes round a periodic direction."""
    closed = _unwrapped(list(uv) + list(uv[:1]), periods)
    du, dv = closed[-1][0] - closed[0][0], closed[-1][1] - closed[0][1]
    return abs(du) > 1e-9 or abs(dv) > 1e-9


def _event_fields(e, three=False, objects=False):
    """An event as the strings of Track.Events: kind;time;x;y;z;uA;vA;uB;vB;surface;boundary,
    and for a three-face Track ;pair;uC;vC. There the uv columns are each face's own (nan for a
    face not in the event's pair) and `surface` names the face(s) by their letters. A Track of
    whole objects appends ;faces: the event's face pair as 'i-j' (FaceN numbers; '' for a
    contact event seen at a frame), and its contact events have no uv (nan)."""
    if objects:
        faces = f"{e.faces[0] + 1}-{e.faces[1] + 1}" if e.faces else ""
        uv_a, uv_b = getattr(e, "uv_a", (NAN, NAN)), getattr(e, "uv_b", (NAN, NAN))
        return [e.kind, repr(e.time), repr(e.point.x), repr(e.point.y), repr(e.point.z), repr(uv_a[0]),
                repr(uv_a[1]), repr(uv_b[0]), repr(uv_b[1]), getattr(e, "surface", ""), getattr(e, "boundary", ""),
                faces]
    if not three:
        uvs, surface, pair = (e.uv_a, e.uv_b, (NAN, NAN)), e.surface, ""
    elif len(e.pair) == 3:  # a triple event
        uvs, surface, pair = (e.uv_a, e.uv_b, e.uv_c), "", "A-B-C"
    else:
        by = {e.pair[0]: e.uv_a, e.pair[1]: e.uv_b}
        uvs = tuple(by.get(k, (NAN, NAN)) for k in "ABC")
        surface = "".join(e.pair[0] if c == "A" else e.pair[1] for c in e.surface)
        pair = _pair_name(e.pair)
    out = [e.kind, repr(e.time), repr(e.point.x), repr(e.point.y), repr(e.point.z),
           repr(uvs[0][0]), repr(uvs[0][1]), repr(uvs[1][0]), repr(uvs[1][1]), surface, getattr(e, "boundary", "")]
    if three:
        out += [pair, repr(uvs[2][0]), repr(uvs[2][1])]
    return out


def _fill_event_sheet(obj, res, three=False, objects=False):
    doc = obj.Document
    sheet = obj.EventSheet
    if sheet is None:
        sheet = doc.addObject("Spreadsheet::Sheet", f"{obj.Name}Events")
    sheet.Label = f"{obj.Label} events"
    sheet.clearAll()
    columns, cells = ((THREE_EVENT_COLUMNS, THREE_EVENT_CELLS) if three else
                      (OBJECT_EVENT_COLUMNS, OBJECT_EVENT_CELLS) if objects else (EVENT_COLUMNS, EVENT_CELLS))
    for col, title in zip(cells, columns):
        sheet.set(f"{col}1", title)
    row = 1
    for row, e in enumerate(res.events, start=2):
        fields = _event_fields(e, three, objects)
        values = [fields[1], f"'{fields[0]}"] + fields[2:9] + [f"'{v}" for v in fields[9:11]]
        if three:
            values += [f"'{fields[11]}"] + fields[12:14]
        if objects:
            values += [f"'{fields[11]}"]
        for col, value in zip(cells, values):
            if value not in ("''", "nan"):  # the boundary's face and curve ('' inside)
                sheet.set(f"{col}{row}", value)
    if objects:
        # Below the events: when the objects touch.
        row += 2
        sheet.set(f"A{row}", "'Contact intervals")
        sheet.set(f"B{row}", "'First contact")
        if res.first_contact is not None:
            sheet.set(f"C{row}", repr(res.first_contact))
        sheet.set(f"A{row + 1}", "Begin")
        sheet.set(f"B{row + 1}", "End")
        for k, c in enumerate(res.contact_intervals, start=row + 2):
            sheet.set(f"A{k}", repr(c.begin))
            sheet.set(f"B{k}", repr(c.end))
    return sheet


def _plot(obj, res):
    from ..demo import plot_timeline

    doc = obj.Document
    folder = preferences.timeline_folder(doc.FileName)  # None: no plot (the preferences say so)
    if folder is None:
        return ""
    path = os.path.join(folder, f"{doc.Name}_{obj.Name}_timeline.png")
    try:
        return plot_timeline(res, path)
    except Exception as e:  # a missing matplotlib must not break tracking
        FreeCAD.Console.PrintWarning(f"Tracer: no timeline plot: {e}\n")
        return ""


def _attach_view_provider(obj):
    try:
        from ..gui.view_provider import ViewProviderTrack
    except ImportError:
        return
    ViewProviderTrack(obj.ViewObject)


def events_of(track):
    """The Track's events as dicts (kind, time, point, uv_a, uv_b, surface, boundary: the
    face and boundary curve of a boundary event, '' for interior ones). A three-face Track's
    also have pair ('A-C', ...; 'A-B-C' for a triple event) and uv_c; their uv_* are each
    face's own, (nan, nan) for a face not in the pair."""
    out = []
    for line in track.Events:
        kind, *fields = line.split(";")
        t, x, y, z, ua, va, ub, vb = (float(v) for v in fields[:8])
        surface, boundary = (fields[8:10] + ["", ""])[:2]  # documents of older versions have neither
        event = {"kind": kind, "time": t, "point": FreeCAD.Vector(x, y, z), "uv_a": (ua, va), "uv_b": (ub, vb),
                 "surface": surface, "boundary": boundary}
        if len(fields) >= 13:
            event["pair"] = fields[10]
            event["uv_c"] = (float(fields[11]), float(fields[12]))
        elif len(fields) == 11:  # a Track of whole objects: the event's face pair, 'i-j'
            event["faces"] = fields[10]
        out.append(event)
    return out


def makeTrack(doc, faces, fields, t0=0.0, t1=1.0, frames=None, tolerance=None, evolution=None, name="Track",
              sketch_every=None):
    """Creates and recomputes a Track in `doc` (one undo step); returns it. On failure the
    document is left as it was and the error is raised. `frames`, `tolerance`, `evolution` and
    `sketch_every` (1: a sketch and a 3D curve feature for every frame, k: every k-th and the
    last, 0: none, -1: every frame up to 101 frames, else about 101) not given are Tracer's
    preferences (21, 1e-7, 'zeta', -1 unless changed)."""
    prefs = preferences.get()
    frames = prefs["Frames"] if frames is None else frames
    tolerance = prefs["Tolerance"] if tolerance is None else tolerance
    evolution = prefs["Evolution"] if evolution is None else evolution
    sketch_every = preferences.sketch_every() if sketch_every is None else sketch_every
    if doc is None:
        raise InvalidInputError("makeTrack: no document")
    if not faces or len(faces) not in (2, 3):
        raise InvalidInputError(f"makeTrack: select two or three faces, got {len(faces or [])}")
    if not fields or len(fields) != len(faces):
        raise InvalidInputError(f"makeTrack: give one field per face ({len(faces)} faces, "
                                f"{len(fields or [])} fields)")
    # A bare object, or (object, ''), links the whole object (all its faces).
    faces = [(f, "") if not isinstance(f, (tuple, list)) else (f[0], f[1] or "") for f in faces]
    for k, (o, sub) in enumerate(faces):
        if o is None or getattr(o, "Document", None) != doc:
            raise InvalidInputError(f"makeTrack: face {k + 1} is not in the document")
        _linked_side((o, [sub] if sub else []), f"face {k + 1}")
        if (o, sub) in [tuple(f) for f in faces[:k]]:
            raise InvalidInputError(f"makeTrack: face {k + 1} ({o.Label}.{sub}) is given twice")
    if evolution not in EVOLUTIONS:
        raise InvalidInputError(f"makeTrack: evolution must be one of {EVOLUTIONS}")
    if isinstance(sketch_every, bool) or not isinstance(sketch_every, int) or sketch_every < -1:
        raise InvalidInputError(f"makeTrack: sketch_every must be an integer >= -1, got {sketch_every!r}")
    with transaction(doc, "Track"):
        obj = doc.addObject("Part::FeaturePython", name)
        TrackFeature(obj)
        for side, (o, sub), field in zip("ABC", faces, fields):
            setattr(obj, f"Face{side}", (o, [sub] if sub else []))
            kind = type(field).__name__
            if kind not in FIELD_KINDS:
                raise InvalidInputError(f"makeTrack: a Track cannot hold a {kind} field yet")
            setattr(obj, f"Field{side}", kind)
            if kind == "Translation":
                setattr(obj, f"Vector{side}", FreeCAD.Vector(*field.vector))
            elif kind == "NormalOffset":
                setattr(obj, f"Distance{side}", field.distance)
            elif kind in MOTION_KINDS:
                deformation = field.deformation
                if not isinstance(deformation, (F.Static, F.NormalOffset)):
                    raise InvalidInputError(f"makeTrack: a Track holds a {kind} with a NormalOffset deformation "
                                            f"at most, not {deformation!r}")
                if isinstance(deformation, F.NormalOffset):
                    setattr(obj, f"Distance{side}", deformation.distance)
                if kind == "Placements":
                    setattr(obj, f"KeyTimes{side}", list(field.times))
                    setattr(obj, f"KeyPlacements{side}", [FreeCAD.Placement(FreeCAD.Matrix(
                        *rows[0], move[0], *rows[1], move[1], *rows[2], move[2], 0, 0, 0, 1))
                        for rows, move in field._rigid])
                else:
                    setattr(obj, f"Center{side}", FreeCAD.Vector(*field.center))
                    setattr(obj, f"Axis{side}", FreeCAD.Vector(*field.axis))
                    setattr(obj, f"Angle{side}", field.angle)
                    if kind == "Screw":
                        setattr(obj, f"Advance{side}", field.advance)
            elif kind == "Morph":
                if field.link is None:
                    raise InvalidInputError("makeTrack: give the Morph target as (object, 'FaceN')")
                setattr(obj, f"Target{side}", (field.link[0], [field.link[1]]))
        obj.T0, obj.T1, obj.FrameCount = float(t0), float(t1), int(frames)
        obj.Tolerance, obj.Evolution = float(tolerance), evolution
        obj.SketchEvery = sketch_every
        obj.Time = float(t0)
        if FreeCAD.GuiUp:
            _attach_view_provider(obj)
        recompute_new(obj, "makeTrack")
    return obj
