"""The parametric Clash study feature: linked parts, each with its motion, and the time range in;
a spreadsheet of the clashes (one row per pair and interval), a 3D curve feature per frame (the
curves of every touching pair) and, as the feature's own Shape, the curves at `Time` out. It
links the parts, so it recomputes when any of them changes.

Macro equivalent of the Clash study command::

    study = Tracer.makeClashStudy(doc, parts=[(crank, Tracer.Rotation(c, axis, 360)),
                                              (frame, Tracer.Static()), ...],
                                  t0=0.0, t1=1.0, frames=101, tolerance=1e-7)
    study.Clashes        # 'i;j;name i;name j;begin;end;kind' per pair and interval
    study.ClashSheet     # the same as a spreadsheet
    study.Time = 0.345   # the curves at exactly that time become the study's Shape

    # The Assembly form (FreeCAD 1.0): the assembly's parts, moved by its solver with `joint`
    # going from start to end over [t0, t1] (Tracer.AssemblyMotion, api/assembly.py)
    study = Tracer.makeClashStudy(doc, assembly=asm, joint=revolute, start=0.0, end=90.0, frames=101)
    study.Keyframes, study.Departure, study.MotionReport

execute() reads the properties and calls Tracer.ClashStudy (api/clash.py) once (and, for an
assembly, Tracer.AssemblyMotion before it, which writes the parts' motions).
"""

import json

import FreeCAD

from ..api import fields as F
from ..api.errors import InvalidInputError, TracerError
from . import preferences
from .document import NoState, attach_view_provider, keeping_error, property_adder, recompute_new, transaction

MOTION_KINDS = ["Static", "Translation", "Rotation", "Screw", "Placements"]
SHEET_COLUMNS = ["Part A", "Part B", "Begin", "End", "Kind", "First contact", "X", "Y", "Z", "Detail"]
SHEET_CELLS = "ABCDEFGHIJ"


def motion_to_json(field):
    """A motion of the macro API as the JSON a Clash study keeps per part."""
    if not isinstance(field, F.Field) or type(field).__name__ not in MOTION_KINDS:
        raise InvalidInputError(f"a Clash study holds a {', '.join(MOTION_KINDS)} motion per part, "
                                f"not {type(field).__name__}")
    deformation = getattr(field, "deformation", None)
    if deformation is not None and not isinstance(deformation, F.Static):
        raise InvalidInputError(f"a Clash study holds rigid motions only, not {field!r}")
    return json.dumps(field.to_dict())


def motion_from_json(text, what="motion"):
    """The motion of a part from its JSON (motion_to_json)."""
    try:
        d = json.loads(text)
        kind = d["kind"]
    except (ValueError, KeyError, TypeError):
        raise InvalidInputError(f"{what}: not a motion: {text!r}") from None
    if kind == "Static":
        return F.Static()
    if kind == "Translation":
        return F.Translation(d["vector"])
    if kind == "Rotation":
        return F.Rotation(d["center"], d["axis"], d["angle"])
    if kind == "Screw":
        return F.Screw(d["center"], d["axis"], d["angle"], d["advance"])
    if kind == "Placements":
        placements = [FreeCAD.Placement(FreeCAD.Matrix(*r0, p[0], *r1, p[1], *r2, p[2], 0, 0, 0, 1))
                      for r0, r1, r2, p in d["placements"]]
        return F.Placements(d["times"], placements)
    raise InvalidInputError(f"{what}: unknown motion kind {kind!r}")


def describe(field):
    """The motion's parameters as the task panel's table shows them."""
    if isinstance(field, F.Translation):
        return "vector ({:g}, {:g}, {:g})".format(*field.vector)
    if isinstance(field, (F.Rotation, F.Screw)):
        text = "centre ({:g}, {:g}, {:g}), axis ({:g}, {:g}, {:g}), angle {:g}".format(
            *field.center, *field.axis, field.angle)
        return text + (f", advance {field.advance:g}" if isinstance(field, F.Screw) else "")
    if isinstance(field, F.Placements):
        return f"{len(field.times)} keyframes on [{field.times[0]:g}, {field.times[-1]:g}]"
    return ""


class ClashFeature(NoState):
    """Proxy of a Part::FeaturePython Clash study. execute() reads the properties and runs the
    study; the study's culling is kept (not saved) for showing other times."""

    def __init__(self, obj):
        self._add_properties(obj)
        obj.Proxy = self

    @staticmethod
    def _add_properties(obj):
        add = property_adder(obj)
        add("App::PropertyString", "TracerKind", "Base", "What this Tracer feature is", "ClashStudy")
        add("App::PropertyLinkList", "Parts", "Parts", "The parts (objects with a shape), each moved by its motion")
        add("App::PropertyStringList", "Motions", "Parts", "Per part, its motion (JSON: kind and parameters)")
        add("App::PropertyFloat", "T0", "Time", "Start time", 0.0)
        add("App::PropertyFloat", "T1", "Time", "End time", 1.0)
        add("App::PropertyInteger", "FrameCount", "Time", "Frames from T0 to T1 inclusive", 101)
        add("App::PropertyFloat", "Time", "Time", "Show the curves at exactly this time", 0.0)
        add("App::PropertyFloat", "Tolerance", "Tracking", "Largest distance of a sample from either surface", 1e-7)
        add("App::PropertyInteger", "SketchEvery", "Results", "Every k-th frame (and the last) gets a 3D curve "
            "feature: 1 every frame, 0 none (Time shows any time), -1 every frame up to 101 frames, else about "
            "101 of them", -1)
        add("App::PropertyLink", "ClashSheet", "Results", "Spreadsheet of the clashes: one row per pair and interval")
        add("App::PropertyStringList", "Clashes", "Results", "i;j;name i;name j;begin;end;kind per pair and interval")
        add("App::PropertyLinkList", "Curves", "Results", "3D curves of each frame (every touching pair's)")
        add("App::PropertyFloatList", "UnverifiedTimes", "Results", "Times of the frames the tracker could not vouch for")
        add("App::PropertyStringList", "Stats", "Results", "The study's counters: pairs, culled, tracked, seconds ...")
        add("App::PropertyInteger", "Fallbacks", "Results", "Pairs whose tracker failed (checked frame by frame)")
        add("App::PropertyLinkGlobal", "Assembly", "Assembly", "A FreeCAD 1.0 Assembly: its parts, moved by its solver "
            "with Joint going from JointStart to JointEnd over [T0, T1] (Parts and Motions then follow from it)")
        add("App::PropertyLinkGlobal", "Joint", "Assembly", "The assembly's revolute, slider or cylindrical joint that drives it")
        add("App::PropertyFloat", "JointStart", "Assembly", "The joint's value at T0 (degrees, or mm for a length)", 0.0)
        add("App::PropertyFloat", "JointEnd", "Assembly", "The joint's value at T1 (degrees, or mm for a length)", 90.0)
        add("App::PropertyString", "JointQuantity", "Assembly", "What the joint's value is: 'angle' or 'length' "
            "(empty: a slider's length, else the angle)", "")
        add("App::PropertyInteger", "MaxKeyframes", "Assembly", "The most keyframes the solved motion is refined to", 257)
        add("App::PropertyLinkListGlobal", "AssemblyParts", "Assembly", "The assembly's parts (Parts stays empty: "
            "these are the solver's), each moved by its motion")
        add("App::PropertyFloatList", "Keyframes", "Assembly", "The times the assembly was solved at (keyframes)")
        add("App::PropertyFloat", "Departure", "Assembly", "How far the keyframe chains depart from the solved motion")
        add("App::PropertyBool", "Capped", "Assembly", "MaxKeyframes was reached above the tolerance", False)
        add("App::PropertyStringList", "MotionReport", "Assembly", "Each part's motion, the keyframes, the departure")
        for name in ("TracerKind", "ClashSheet", "Clashes", "Curves", "UnverifiedTimes", "Stats", "Fallbacks",
                     "AssemblyParts", "Keyframes", "Departure", "Capped", "MotionReport"):
            obj.setEditorMode(name, 1)

    # --- inputs ---------------------------------------------------------------------------

    @staticmethod
    def linked_parts(obj):
        """The parts: Parts, or for an assembly study AssemblyParts."""
        return obj.AssemblyParts if getattr(obj, "Assembly", None) is not None else obj.Parts

    @staticmethod
    def motions(obj):
        parts = ClashFeature.linked_parts(obj)
        if len(obj.Motions) != len(parts):
            raise InvalidInputError(f"{obj.Label}: {len(parts)} parts but {len(obj.Motions)} motions")
        return [motion_from_json(m, f"{obj.Label}: motion of {p.Label}") for p, m in zip(parts, obj.Motions)]

    def assembly_motion(self, obj, refresh=False):
        """The Tracer.AssemblyMotion of an assembly study (solved again when `refresh` or not
        yet solved since the document was opened), or None."""
        if obj.Assembly is None:
            return None
        cached = getattr(self, "_assembly_motion", None)
        if refresh or cached is None:
            from ..api.assembly import AssemblyMotion

            cached = AssemblyMotion(obj.Assembly, obj.Joint, obj.JointStart, obj.JointEnd, t0=obj.T0, t1=obj.T1,
                                    tolerance=obj.Tolerance, max_keyframes=obj.MaxKeyframes,
                                    quantity=obj.JointQuantity or None)
            self._assembly_motion = cached
        return cached

    def _from_assembly(self, obj):
        """Solves the assembly and writes its parts' motions (AssemblyParts, Motions, Keyframes, ...)."""
        m = self.assembly_motion(obj, refresh=True)
        objects = [pm.object for pm in m.part_motions]
        if list(obj.AssemblyParts) != objects:
            obj.AssemblyParts = objects
        obj.Motions = [motion_to_json(pm.motion) for pm in m.part_motions]
        obj.Keyframes = m.keyframes
        obj.Departure = m.departure
        obj.Capped = m.capped
        obj.MotionReport = m.report

    def parts(self, obj):
        m = self.assembly_motion(obj)
        if m is not None:  # the shapes at the joint's start value
            return list(m.parts)
        out = []
        for k, (part, motion) in enumerate(zip(obj.Parts, self.motions(obj))):
            if part is None or not hasattr(part, "Shape") or part.Shape.isNull():
                raise InvalidInputError(f"{obj.Label}: part {k + 1} has no shape")
            out.append((part.Shape, motion, part.Label))
        return out

    def tracker(self, obj):
        """The study (as a Track's tracker: `times(frames)` spaces the frames; the exports use it)."""
        return self.study(obj)

    def rigid_parts(self, obj):
        """Every part and t -> its FreeCAD.Placement (relative to the part as linked): what the
        animation export moves the parts' displays by."""
        m = self.assembly_motion(obj)
        if m is not None:  # motions of the shapes at the start value: from the part as linked to there first
            out = []
            for pm in m.part_motions:
                at = F.placement_of(pm.motion, obj.T0, obj.T1)
                to_start = pm.shape.Placement.multiply(pm.object.Shape.Placement.inverse())
                out.append((pm.object, (lambda at, s: lambda t: at(t).multiply(s))(at, to_start)))
            return out
        return [(p, F.placement_of(m, obj.T0, obj.T1)) for p, m in zip(obj.Parts, self.motions(obj))]

    def study(self, obj):
        """The ClashStudy of the properties (kept until the inputs change)."""
        from ..api.clash import ClashStudy

        key = (tuple((p.Name, p.Shape.hashCode(), str(p.Shape.Placement)) for p in obj.Parts), tuple(obj.Motions),
               obj.T0, obj.T1, obj.Tolerance, id(self.assembly_motion(obj)))
        cached = getattr(self, "_study", None)
        if cached is None or cached[0] != key:
            cached = (key, ClashStudy(self.parts(obj), t0=obj.T0, t1=obj.T1, tolerance=obj.Tolerance))
            self._study = cached
        return cached[1]

    # --- recompute -------------------------------------------------------------------------

    def execute(self, obj):
        from .track import _Progress

        with keeping_error(self):  # for makeClashStudy, which re-raises it
            if obj.Assembly is not None:
                self._from_assembly(obj)
            study = self.study(obj)
            # The task panel's progress (cancellable) when it set one, else FreeCAD's indicator.
            progress = getattr(self, "progress", None) or _Progress(obj.FrameCount)
            res = study.run(frames=obj.FrameCount, progress=progress)
            self._store(obj, res)
            self._show_time(obj)

    def _store(self, obj, res):
        import Part

        doc = obj.Document
        rows = []
        for r in res.clashes:
            for b, e in r.intervals:
                rows.append(f"{r.parts[0]};{r.parts[1]};{r.names[0]};{r.names[1]};{b!r};{e!r};{r.kind}")
        obj.Clashes = rows
        obj.Stats = [f"{k}={v}" for k, v in res.stats.items() if k != "fallback_reasons"]
        obj.Fallbacks = res.stats["fallbacks"]
        obj.UnverifiedTimes = [f.time for f in res.frames if not f.verified]
        _fill_sheet(obj, res)
        curves = list(obj.Curves)
        chosen = preferences.sketched_frames(len(res.frames), obj.SketchEvery)
        while len(curves) > len(chosen):
            doc.removeObject(curves.pop().Name)
        for slot, i in enumerate(chosen):
            frame = res.frames[i]
            if slot >= len(curves):
                from .track import _new_curve_feature

                curves.append(_new_curve_feature(doc, f"{obj.Name}Curves"))
            feature = curves[slot]
            feature.Label = f"{obj.Label} t={frame.time:.4f}"
            shapes = [r.result.shape(i) for r in _touching(res, i)]
            feature.Shape = Part.makeCompound(shapes) if shapes else Part.Shape()
        obj.Curves = curves
        for child in curves + [obj.ClashSheet]:
            child.recompute()
            child.purgeTouched()

    def _show_time(self, obj):
        """The curves of every touching pair at exactly obj.Time become the study's Shape."""
        import Part

        t = min(max(obj.Time, obj.T0), obj.T1)
        res = self.study(obj).run(times=[t])
        shapes = [r.result.shape(0) for r in _touching(res, 0)]
        obj.Shape = Part.makeCompound(shapes) if shapes else Part.Shape()

    def onChanged(self, obj, prop):
        if prop == "Time" and "Restore" not in obj.State and obj.Stats:
            try:
                self._show_time(obj)
            except TracerError as e:
                FreeCAD.Console.PrintError(f"Tracer: cannot show t={obj.Time}: {e}\n")

    def onDocumentRestored(self, obj):
        self._add_properties(obj)
        if FreeCAD.GuiUp:
            _attach_view_provider(obj)


def _touching(res, i):
    """The clash rows of the pairs with curves at frame i (permanent contacts have none)."""
    return [r for r in res.clashes if r.result is not None and r.result.frames[i].loop_count]


def _fill_sheet(obj, res):
    doc = obj.Document
    sheet = obj.ClashSheet
    if sheet is None:
        sheet = doc.addObject("Spreadsheet::Sheet", f"{obj.Name}Clashes")
        obj.ClashSheet = sheet
    sheet.Label = f"{obj.Label} clashes"
    sheet.clearAll()
    for col, title in zip(SHEET_CELLS, SHEET_COLUMNS):
        sheet.set(f"{col}1", title)
    row = 2
    for r in res.clashes:
        p = r.first_contact_point
        for b, e in r.intervals:
            values = [f"'{r.names[0]}", f"'{r.names[1]}", repr(b), repr(e), f"'{r.kind}", repr(r.first_contact)]
            values += [repr(p.x), repr(p.y), repr(p.z)] if p is not None else ["", "", ""]
            values.append(f"'{r.reason}" if r.reason else "")
            for col, value in zip(SHEET_CELLS, values):
                if value:
                    sheet.set(f"{col}{row}", value)
            row += 1
    return sheet


def _attach_view_provider(obj):
    attach_view_provider(obj, "task_clash", "ViewProviderClash")


def clashes_of(study):
    """The study's clash table as dicts (parts (i, j), names, begin, end, kind), one per pair
    and interval."""
    out = []
    for line in study.Clashes:
        i, j, a, b, begin, end, kind = line.split(";")
        out.append({"parts": (int(i), int(j)), "names": (a, b), "begin": float(begin), "end": float(end),
                    "kind": kind})
    return out


def makeClashStudy(doc, parts=None, t0=0.0, t1=1.0, frames=101, tolerance=None, name="ClashStudy", sketch_every=-1,
                   progress=None, assembly=None, joint=None, start=None, end=None, quantity=None, max_keyframes=257):
    """Creates and recomputes a Clash study in `doc` (one undo step); returns it. `parts` is a
    list of (document object, motion); or, for the Assembly form (FreeCAD 1.0), `assembly`,
    its `joint` (revolute, slider, cylindrical) and the joint's `start` and `end` values (and
    `quantity`, `max_keyframes`: see Tracer.AssemblyMotion), the parts and their motions then
    coming from the assembly's solver. On failure the document is left as it was and the
    error is raised."""
    tolerance = preferences.get()["Tolerance"] if tolerance is None else tolerance
    if doc is None:
        raise InvalidInputError("makeClashStudy: no document")
    if assembly is not None:
        if parts is not None:
            raise InvalidInputError("makeClashStudy: give either parts or an assembly, not both")
        from ..api.assembly import _assembly_modules, assembly_parts

        _assembly_modules()  # the clear error where FreeCAD has no Assembly workbench
        if getattr(assembly, "Document", None) != doc or not assembly.isDerivedFrom("Assembly::AssemblyObject"):
            raise InvalidInputError("makeClashStudy: assembly is not an Assembly of the document")
        if joint is None or start is None or end is None:
            raise InvalidInputError("makeClashStudy: the Assembly form needs joint, start and end")
        objects = assembly_parts(assembly)
        motions = [motion_to_json(F.Static())] * len(objects)  # the assembly's solver writes them
    else:
        if not isinstance(parts, (list, tuple)) or len(parts) < 2:
            raise InvalidInputError("makeClashStudy: give at least two (object, motion) parts")
        objects, motions = [], []
        for k, item in enumerate(parts):
            if not isinstance(item, (list, tuple)) or len(item) != 2:
                raise InvalidInputError(f"makeClashStudy: parts[{k}]: expected (object, motion)")
            o, motion = item
            if o is None or getattr(o, "Document", None) != doc or not hasattr(o, "Shape"):
                raise InvalidInputError(f"makeClashStudy: parts[{k}] is not an object with a shape in the document")
            if o in objects:
                raise InvalidInputError(f"makeClashStudy: {o.Label} is given twice")
            objects.append(o)
            motions.append(motion_to_json(motion))
    with transaction(doc, "Clash study"):
        obj = doc.addObject("Part::FeaturePython", name)
        ClashFeature(obj)
        if assembly is None:
            obj.Parts = objects
        else:  # links into the assembly (an App::Part) are global: Parts would be out of scope
            obj.AssemblyParts = objects
        obj.Motions = motions
        obj.T0, obj.T1, obj.FrameCount = float(t0), float(t1), int(frames)
        obj.Tolerance = float(tolerance)
        obj.SketchEvery = int(sketch_every)
        obj.Time = float(t0)
        if assembly is not None:
            if isinstance(joint, str):
                from ..api.assembly import AssemblyMotion

                joint = AssemblyMotion._joint_of(assembly, joint)
            obj.Assembly, obj.Joint = assembly, joint
            obj.JointStart, obj.JointEnd = float(start), float(end)
            obj.JointQuantity = quantity or ""
            obj.MaxKeyframes = int(max_keyframes)
        if FreeCAD.GuiUp:
            _attach_view_provider(obj)
        obj.Proxy.progress = progress
        try:
            recompute_new(obj, "makeClashStudy")
        finally:
            obj.Proxy.progress = None
    return obj
