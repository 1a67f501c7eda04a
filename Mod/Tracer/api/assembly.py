"""The motions of a FreeCAD 1.0 Assembly driven by one of its joints, as the parts of a clash
study. Made by `Tracer.AssemblyMotion(assembly, joint, start, end, ...)`:

    motion = Tracer.AssemblyMotion(asm, asm_joint, 0.0, 90.0, t0=0, t1=1, tolerance=1e-7)
    motion.parts          # [(shape at the start value, motion, label)]: what Tracer.ClashStudy takes
    motion.kinds          # per part: 'Static', 'Rotation', 'Translation' or 'Placements'
    motion.keyframes      # the times the assembly was solved at and the chains go through
    motion.departure      # how far (length) a chain departs from the solved motion between keyframes
    motion.capped         # True when max_keyframes stopped the refinement above the tolerance
    res = motion.study().run(frames=101)     # Tracer.ClashStudy(motion.parts, t0, t1, tolerance)

The joint's value (a revolute's angle in degrees, a slider's length in mm; a cylindrical joint's
angle, or its length with quantity='length') goes linearly from `start` at t0 to `end` at t1:
the angle (about the joint's Z axis) and the length (along it) of the second connector in the
first one's frame, as the joint's limits measure them. At each keyframe the Assembly
workbench's own solver places every part, with the driven joint held at that value (made a
Fixed joint at the value for the solve; the joint's other freedom, a cylindrical joint's slide
or turn, kept as it is at the start). Each part's solved placements give its motion:

- 'Static': it does not move (grounded, or not linked to the driven joint);
- 'Rotation' / 'Translation': every solved placement is one fixed-axis turn (or one slide)
  uniform in t to within the tolerance (a part rigidly carried by the driven joint): the exact
  Tracer.Rotation / Tracer.Translation;
- 'Placements': the screw chain through the keyframes (Tracer.Placements). An interval between
  two keyframes is halved while the chain, at the interval's midpoint, departs from the solved
  placement there by more than the tolerance; the departure is measured at the part's bounding
  box corners (the largest distance between where the chain and the solver put a corner).

`departure` is the largest such distance over the parts and the final intervals' midpoints
(0.0 where every part moves exactly). Where `max_keyframes` stops the halving first, `capped`
is True, `departure` says how far the chains are off, and a warning says so.

The assembly is left as it was: every part's placement and the joints' properties are put back
and what was not touched before is untouched after. Needs the Assembly workbench of FreeCAD 1.0
(Tracer.compat.has_assembly()).
"""

import math
import warnings

from .errors import InvalidInputError
from .fields import Placements, Rotation, Static, Translation, _number

JOINT_QUANTITIES = {"Revolute": ("angle",), "Slider": ("length",), "Cylindrical": ("angle", "length")}


def _assembly_modules():
    from .. import compat

    if not compat.has_assembly():
        import FreeCAD

        raise InvalidInputError("AssemblyMotion needs the Assembly workbench of FreeCAD 1.0 (its solver and "
                                f"joints); this FreeCAD {'.'.join(FreeCAD.Version()[:2])} has none")
    import JointObject
    import UtilsAssembly

    return JointObject, UtilsAssembly


def assembly_parts(assembly):
    """The parts of `assembly` a clash study takes: its children with a shape (Part features,
    links, App::Part containers), not its joint, view and BOM groups."""
    import Part

    out = []
    for obj in assembly.Group:
        if obj.isDerivedFrom("Assembly::JointGroup") or obj.isDerivedFrom("Assembly::ViewGroup") \
                or obj.isDerivedFrom("Assembly::BomGroup") or obj.isDerivedFrom("App::Origin"):
            continue
        if not (obj.isDerivedFrom("Part::Feature") or obj.isDerivedFrom("App::Part")
                or obj.isDerivedFrom("App::Link")):
            continue
        try:
            shape = Part.getShape(obj)
        except Exception:
            continue
        if shape.isNull() or not shape.Faces:
            continue
        out.append(obj)
    return out


def drivable_joints(assembly):
    """The joints of `assembly` an AssemblyMotion can drive (revolute, slider, cylindrical)."""
    return [j for j in _joints(assembly) if getattr(j, "JointType", None) in JOINT_QUANTITIES]


def _joints(assembly):
    out = []
    for obj in assembly.Group:
        if obj.isDerivedFrom("Assembly::JointGroup"):
            out.extend(o for o in obj.Group if hasattr(o, "Reference1") and hasattr(o, "JointType"))
    return out


def _corners(box):
    import FreeCAD

    return [FreeCAD.Vector(x, y, z) for x in (box.XMin, box.XMax) for y in (box.YMin, box.YMax)
            for z in (box.ZMin, box.ZMax)]


def _apart(g, h, corners):
    """The largest distance between where placements g and h put the corners."""
    return max((g.multVec(c) - h.multVec(c)).Length for c in corners)


class _Restore:
    """Keeps what solving the assembly changes (the parts' placements, the joints' connector
    placements, the driven joint's type and detach flag) and puts it back."""

    def __init__(self, assembly, parts, joints, driven):
        self.objects = list(assembly.Document.Objects)
        self.touched = {o.Name for o in self.objects if "Touched" in o.State}
        self.placements = [(p, p.Placement) for p in parts]
        self.connectors = [(j, j.Placement1, j.Placement2) for j in joints]
        self.driven = (driven, driven.JointType, driven.Detach1, driven.Placement1)

    def restore(self):
        for p, plc in self.placements:
            if p.Placement != plc:
                p.Placement = plc
        j, kind, detach, plc1 = self.driven
        if j.JointType != kind:
            j.JointType = kind
        if j.Detach1 != detach:
            j.Detach1 = detach
        for j, p1, p2 in self.connectors:
            if j.Placement1 != p1:
                j.Placement1 = p1
            if j.Placement2 != p2:
                j.Placement2 = p2
        for o in self.objects:
            if o.Name not in self.touched and "Touched" in o.State:
                o.purgeTouched()


class PartMotion:
    """One part of an AssemblyMotion: `object`, `name`, `kind` ('Static', 'Rotation',
    'Translation', 'Placements'), `motion` (the Tracer motion), `shape` (at the start value),
    `departure` (the largest distance, at its bounding box corners, between its motion and the
    solved placements: at every solved time for an exact motion, at the final intervals'
    midpoints for a chain) and `placements` (time -> solved global FreeCAD.Placement)."""

    __slots__ = ("object", "name", "kind", "motion", "shape", "departure", "placements")

    def __repr__(self):
        return f"<Tracer.PartMotion {self.name}: {self.kind}, departure {self.departure:.3g}>"


class AssemblyMotion:
    """Solves `assembly` (an Assembly::AssemblyObject of FreeCAD 1.0) with `joint` (one of its
    revolute, slider or cylindrical joints, the object or its name or label) going from `start`
    to `end` over [t0, t1], and gives every part's motion (see the module's help). Options:
    tolerance (the largest departure of a chain from the solved motion, and of an exact motion
    taken for a part, default 1e-7), max_keyframes (default 257), keyframes (the first,
    evenly spaced, count: default one per 30 degrees or 4, at least 2), quantity ('angle' or
    'length': what a cylindrical joint's value is; default 'angle'), parts (a subset of the
    assembly's parts; default every part with a shape), exact (False: a chain for every moving
    part, no exact Rotation / Translation)."""

    def __init__(self, assembly, joint, start, end, t0=0.0, t1=1.0, tolerance=1e-7, max_keyframes=257,
                 keyframes=None, quantity=None, parts=None, exact=True):
        JointObject, self._utils = _assembly_modules()
        if assembly is None or not hasattr(assembly, "isDerivedFrom") \
                or not assembly.isDerivedFrom("Assembly::AssemblyObject"):
            kind = getattr(assembly, "TypeId", type(assembly).__name__)
            label = getattr(assembly, "Label", "")
            raise InvalidInputError(f"AssemblyMotion: {label + ' ' if label else ''}({kind}) is not an Assembly "
                                    "(Assembly::AssemblyObject of the Assembly workbench)")
        self.assembly = assembly
        self.joint = self._joint_of(assembly, joint)
        self.joint_type = self.joint.JointType
        if self.joint_type not in JOINT_QUANTITIES:
            raise InvalidInputError(f"AssemblyMotion: {self.joint.Label} is a {self.joint_type} joint; a revolute, "
                                    "slider or cylindrical joint drives the assembly")
        if not getattr(self.joint, "Activated", True):
            raise InvalidInputError(f"AssemblyMotion: {self.joint.Label} is deactivated (Activated is False)")
        if self.joint.Reference1 is None or self.joint.Reference2 is None:
            raise InvalidInputError(f"AssemblyMotion: {self.joint.Label} does not connect two parts")
        quantities = JOINT_QUANTITIES[self.joint_type]
        self.quantity = quantities[0] if quantity is None else quantity
        if self.quantity not in quantities:
            raise InvalidInputError(f"AssemblyMotion: a {self.joint_type} joint's value is its "
                                    f"{' or '.join(quantities)}, not {quantity!r}")
        self.start, self.end = _number(start, "start"), _number(end, "end")
        if self.start == self.end:
            raise InvalidInputError(f"AssemblyMotion: start and end are both {self.start:g}: the joint does not move")
        self.t0, self.t1 = _number(t0, "t0"), _number(t1, "t1")
        if not self.t1 > self.t0:
            raise InvalidInputError(f"t1 must be greater than t0 (got t0={self.t0:g}, t1={self.t1:g})")
        self.tolerance = _number(tolerance, "tolerance")
        if self.tolerance <= 0:
            raise InvalidInputError("tolerance must be positive")
        if isinstance(max_keyframes, bool) or not isinstance(max_keyframes, int) or max_keyframes < 2:
            raise InvalidInputError(f"max_keyframes: expected an integer of at least 2, got {max_keyframes!r}")
        self.max_keyframes = max_keyframes
        if keyframes is None:
            span = abs(self.end - self.start)
            keyframes = 1 + max(4, math.ceil(span / 30.0)) if self.quantity == "angle" else 5
        if isinstance(keyframes, bool) or not isinstance(keyframes, int) or keyframes < 2:
            raise InvalidInputError(f"keyframes: expected an integer of at least 2, got {keyframes!r}")
        keyframes = min(keyframes, max_keyframes)
        if self.quantity == "angle" and abs(self.end - self.start) / (keyframes - 1) >= 180:
            raise InvalidInputError(f"keyframes: {keyframes} keyframes over {abs(self.end - self.start):g} degrees turn "
                                    "by a half turn or more between keyframes; give more")
        objects = assembly_parts(assembly)
        if parts is not None:
            chosen = []
            for p in parts:
                if p not in objects:
                    raise InvalidInputError(f"AssemblyMotion: {getattr(p, 'Label', p)!r} is not a part of "
                                            f"{assembly.Label} with a shape")
                if p not in chosen:
                    chosen.append(p)
            objects = chosen
        if len(objects) < 2:
            raise InvalidInputError(f"AssemblyMotion: {assembly.Label} has {len(objects)} part(s) with a shape; a "
                                    "clash study needs two")
        self._objects = objects
        self._movable = assembly_parts(assembly)  # every part the solver may move: the guesses set them all
        self._exact = bool(exact)
        self._solve_count = 0
        restore = _Restore(assembly, self._movable, _joints(assembly), self.joint)
        try:
            self._run(keyframes)
        finally:
            restore.restore()

    # --- the joint -------------------------------------------------------------------------

    @staticmethod
    def _joint_of(assembly, joint):
        joints = _joints(assembly)
        if isinstance(joint, str):
            found = [j for j in joints if joint in (j.Name, j.Label)]
            if not found:
                raise InvalidInputError(f"AssemblyMotion: {assembly.Label} has no joint named {joint!r}")
            return found[0]
        if joint not in joints:
            label = getattr(joint, "Label", repr(joint))
            raise InvalidInputError(f"AssemblyMotion: {label} is not a joint of {assembly.Label}")
        return joint

    def _relative(self, plc1=None):
        """The second connector's global placement in the first one's frame."""
        u, j = self._utils, self.joint
        a = u.getJcsGlobalPlc(j.Placement1 if plc1 is None else plc1, j.Reference1)
        b = u.getJcsGlobalPlc(j.Placement2, j.Reference2)
        return a.inverse().multiply(b)

    @staticmethod
    def _value_of(rel, quantity):
        if quantity == "angle":
            import FreeCAD

            x = rel.Rotation.multVec(FreeCAD.Vector(1, 0, 0))
            return math.degrees(math.atan2(x.y, x.x))
        return rel.Base.z

    def value(self, t):
        """The joint's value at time t."""
        return self.start + (self.end - self.start) * (t - self.t0) / (self.t1 - self.t0)

    # --- solving ---------------------------------------------------------------------------

    def _run(self, first):
        import FreeCAD

        j = self.joint
        plc1 = FreeCAD.Placement(j.Placement1)
        self._rel0 = self._relative(plc1)
        self.value_before = self._value_of(self._rel0, self.quantity)
        self._placement1 = plc1
        self._global = self.assembly.getGlobalPlacement() if hasattr(self.assembly, "getGlobalPlacement") \
            else self.assembly.Placement
        # The driven joint made Fixed at the value, its first connector detached so that the
        # solve keeps the connector it is given.
        j.Detach1 = True
        j.JointType = "Fixed"
        self._states = {}  # t -> [global placement per part]
        self._guesses = {}  # t -> [local placement of every movable part]: the next solves' start
        times = [self.t0 + (self.t1 - self.t0) * i / (first - 1) for i in range(first - 1)] + [self.t1]
        for i, t in enumerate(times):
            self._solve(t, times[i - 1] if i else None)
        self._classify(times)
        self.capped = False
        checked = {}
        while True:
            for a, b in zip(times, times[1:]):
                m = 0.5 * (a + b)
                if m not in self._states:
                    self._solve(m, a)
            self._demote(times)
            bad = []
            for a, b in zip(times, times[1:]):
                d = 0.0
                for k in self._chained():
                    if (a, b, k) not in checked:
                        checked[(a, b, k)] = self._interval_departure(a, b, k)
                    d = max(d, checked[(a, b, k)])
                if d > self.tolerance:
                    bad.append((d, a, b))
            if not bad:
                break
            room = self.max_keyframes - len(times)
            if room <= 0:
                self.capped = True
                break
            bad.sort(reverse=True)
            if len(bad) > room:
                self.capped = True
                bad = bad[:room]
            times = sorted(times + [0.5 * (a + b) for _, a, b in bad])
            if self.capped:
                for a, b in zip(times, times[1:]):
                    m = 0.5 * (a + b)
                    if m not in self._states:
                        self._solve(m, a)
                self._demote(times)
                break
        self.keyframes = times
        self._build(times)
        if self.capped:
            msg = (f"AssemblyMotion: {self.assembly.Label}: max_keyframes={self.max_keyframes} reached with the "
                   f"keyframe chains departing up to {self.departure:.3g} from the solved motion, above the "
                   f"tolerance {self.tolerance:g}")
            warnings.warn(msg, RuntimeWarning, stacklevel=2)
            FreeCAD.Console.PrintWarning(f"Tracer: {msg}\n")

    def _solve(self, t, guess):
        """Solves the assembly with the joint at value(t) from the parts as solved at time
        `guess` (None: as they are), and records every part's global placement."""
        import FreeCAD

        v = self.value(t)
        if guess is not None:
            for obj, local in zip(self._movable, self._guesses[guess]):
                if obj.Placement != local:
                    obj.Placement = local
        delta = v - self.value_before
        if self.quantity == "angle":
            move = FreeCAD.Placement(FreeCAD.Vector(), FreeCAD.Rotation(FreeCAD.Vector(0, 0, 1), delta))
        else:
            move = FreeCAD.Placement(FreeCAD.Vector(0, 0, delta), FreeCAD.Rotation())
        self.joint.Placement1 = self._placement1.multiply(move.multiply(self._rel0))
        unit = "°" if self.quantity == "angle" else " mm"
        try:
            status = self.assembly.solve()
        except Exception as e:
            raise InvalidInputError(f"AssemblyMotion: the assembly solver failed with {self.joint.Label} at "
                                    f"{v:.9g}{unit} (t={t:.9g}): {e}") from None
        self._solve_count += 1
        if status != 0:
            raise InvalidInputError(f"AssemblyMotion: the assembly solver failed with {self.joint.Label} at "
                                    f"{v:.9g}{unit} (t={t:.9g}): status {status}")
        rel = self._relative(self._placement1)
        got = self._value_of(rel, self.quantity)
        off = (got - v + 180.0) % 360.0 - 180.0 if self.quantity == "angle" else got - v
        if abs(off) > 1e-6:
            raise InvalidInputError(f"AssemblyMotion: the solver did not bring {self.joint.Label} to {v:.9g}{unit} "
                                    f"(t={t:.9g}): it is at {got:.9g}{unit} (is the joint linked to a grounded part?)")
        self._states[t] = [self._global.multiply(obj.Placement) for obj in self._objects]
        self._guesses[t] = [FreeCAD.Placement(obj.Placement) for obj in self._movable]

    # --- the parts' motions ----------------------------------------------------------------

    def _classify(self, times):
        import Part

        self._shapes, self._corners, self._kinds, self._exact_motion = [], [], [], []
        start = self._states[self.t0]
        for k, obj in enumerate(self._objects):
            shape = Part.getShape(obj).copy()
            offset = obj.Placement.inverse().multiply(shape.Placement)  # the shape in its object's frame
            shape.Placement = start[k].multiply(offset)
            self._shapes.append(shape)
            self._corners.append(_corners(shape.BoundBox))
            kind, motion = "Placements", None
            if self._exact:
                kind, motion = self._fit(k, times)
            self._kinds.append(kind)
            self._exact_motion.append(motion)

    def _relative_motion(self, k, t):
        """Part k's solved placement at t relative to the start: global g(t) g(t0)^-1."""
        return self._states[t][k].multiply(self._states[self.t0][k].inverse())

    def _fit(self, k, times):
        """Static, or one uniform fixed-axis turn or slide through every solved state of part k
        within the tolerance (kind, motion); else ('Placements', None)."""
        import FreeCAD

        corners = self._corners[k]
        ident = FreeCAD.Placement()
        if all(_apart(self._relative_motion(k, t), ident, corners) <= self.tolerance for t in self._states):
            return "Static", Static()
        t1 = times[1]
        g = self._relative_motion(k, t1)
        s = (self.t1 - self.t0) / (t1 - self.t0)
        angle = g.Rotation.Angle
        candidates = []
        if angle < 1e-12:
            candidates.append(("Translation", g.Base * s))
        elif angle < math.pi - 1e-6:
            axis = g.Rotation.Axis
            # A point c of the axis: g(c) = c, in the plane through the origin normal to the axis.
            c = _fixed_point(g, axis)
            if c is not None and abs(g.Base.dot(axis)) <= self.tolerance:
                candidates.append(("Rotation", (c, axis, math.degrees(angle) * s)))
        for kind, p in candidates:
            if kind == "Translation":
                if p.Length == 0:
                    continue
                at = (lambda v: lambda t: FreeCAD.Placement(v * ((t - self.t0) / (self.t1 - self.t0)),
                                                            FreeCAD.Rotation()))(p)
            else:
                c, axis, deg = p
                at = (lambda c, axis, deg: lambda t: _turn(c, axis, deg * (t - self.t0) / (self.t1 - self.t0)))(
                    c, axis, deg)
            if all(_apart(at(t), self._relative_motion(k, t), corners) <= self.tolerance for t in self._states):
                return kind, (p, at)
        return "Placements", None

    def _demote(self, times):
        """Parts whose exact motion a new solved state contradicts become chains."""
        for k, kind in enumerate(self._kinds):
            if kind == "Placements":
                continue
            corners = self._corners[k]
            if kind == "Static":
                import FreeCAD

                at = lambda t: FreeCAD.Placement()  # noqa: E731
            else:
                at = self._exact_motion[k][1]
            if any(_apart(at(t), self._relative_motion(k, t), corners) > self.tolerance for t in self._states):
                self._kinds[k], self._exact_motion[k] = "Placements", None

    def _chained(self):
        return [k for k, kind in enumerate(self._kinds) if kind == "Placements"]

    def _interval_departure(self, a, b, k):
        """How far the screw from part k's solved placement at a to the one at b departs, at
        the midpoint, from the solved placement there."""
        m = 0.5 * (a + b)
        ga, gb, gm = (self._relative_motion(k, t) for t in (a, b, m))
        corners = self._corners[k]
        if _apart(ga, gb, corners) == 0.0:  # no screw between equal placements: the part stays
            return _apart(ga, gm, corners)
        chain = Placements([a, b], [self._states[a][k], self._states[b][k]])._core
        return max(_distance(chain.apply(_tuple(ga.multVec(c)), m), gm.multVec(c)) for c in corners)

    def _build(self, times):
        import FreeCAD

        self.part_motions = []
        self.parts = []
        for k, obj in enumerate(self._objects):
            pm = PartMotion()
            pm.object, pm.name, pm.kind = obj, obj.Label, self._kinds[k]
            pm.placements = {t: FreeCAD.Placement(s[k]) for t, s in sorted(self._states.items())}
            shape = self._shapes[k]
            corners = self._corners[k]
            if pm.kind == "Static":
                pm.motion = Static()
                pm.departure = max(_apart(self._relative_motion(k, t), FreeCAD.Placement(), corners)
                                   for t in self._states)
            elif pm.kind == "Translation":
                v, at = self._exact_motion[k]
                v = v * (1.0 / (self.t1 - self.t0))  # Tracer.Translation(v): x + t v, the shape as given at t = 0
                pm.motion = Translation(v)
                shape = shape.copy()
                shape.Placement = FreeCAD.Placement(v * (-self.t0), FreeCAD.Rotation()).multiply(shape.Placement)
                pm.departure = max(_apart(at(t), self._relative_motion(k, t), corners) for t in self._states)
            elif pm.kind == "Rotation":
                (c, axis, deg), at = self._exact_motion[k]
                pm.motion = Rotation(c, axis, deg)
                pm.departure = max(_apart(at(t), self._relative_motion(k, t), corners) for t in self._states)
            elif all(_apart(self._relative_motion(k, t), FreeCAD.Placement(), corners) == 0.0 for t in times):
                # Still at every keyframe (moving only between them, the departure says how far).
                pm.kind, pm.motion = "Static", Static()
                pm.departure = max(_apart(self._relative_motion(k, t), FreeCAD.Placement(), corners)
                                   for t in self._states)
            else:
                pm.motion = Placements(times, [self._states[t][k] for t in times])
                chain = pm.motion._core
                dep = 0.0
                for a, b in zip(times, times[1:]):
                    m = 0.5 * (a + b)
                    gm = self._relative_motion(k, m)
                    dep = max(dep, max(_distance(chain.apply(_tuple(c), m), gm.multVec(c)) for c in corners))
                pm.departure = dep
            pm.shape = shape
            self.part_motions.append(pm)
            self.parts.append((shape, pm.motion, pm.name))
        self.kinds = [pm.kind for pm in self.part_motions]
        self.departure = max(pm.departure for pm in self.part_motions)
        self.solves = self._solve_count

    # --- results ---------------------------------------------------------------------------

    @property
    def values(self):
        """The joint's value at each keyframe."""
        return [self.value(t) for t in self.keyframes]

    def study(self, **options):
        """The Tracer.ClashStudy of the parts over [t0, t1] at the tolerance (options: those of
        ClashStudy)."""
        from .clash import ClashStudy

        options.setdefault("tolerance", self.tolerance)
        return ClashStudy(self.parts, t0=self.t0, t1=self.t1, **options)

    @property
    def report(self):
        """Lines describing the keyframes, each part's motion and the departure."""
        unit = "°" if self.quantity == "angle" else " mm"
        lines = [f"{self.joint.Label} ({self.joint_type}) from {self.start:g}{unit} to {self.end:g}{unit} over "
                 f"[{self.t0:g}, {self.t1:g}]: {len(self.keyframes)} keyframes, {self.solves} solves, departure "
                 f"{self.departure:.3g} (tolerance {self.tolerance:g})"
                 + (f"; max_keyframes={self.max_keyframes} reached" if self.capped else "")]
        for pm in self.part_motions:
            lines.append(f"{pm.name}: {pm.kind} {pm.motion!r}, departure {pm.departure:.3g}")
        return lines

    def __repr__(self):
        kinds = ", ".join(f"{k} {self.kinds.count(k)}" for k in ("Static", "Rotation", "Translation", "Placements")
                          if self.kinds.count(k))
        return (f"<Tracer.AssemblyMotion {self.assembly.Label} by {self.joint.Label} {self.start:g} -> {self.end:g}: "
                f"{len(self.parts)} parts ({kinds}), {len(self.keyframes)} keyframes, departure "
                f"{self.departure:.3g}{', capped' if self.capped else ''}>")


def _tuple(v):
    return (v.x, v.y, v.z)


def _distance(p, v):
    return math.sqrt((p[0] - v.x) ** 2 + (p[1] - v.y) ** 2 + (p[2] - v.z) ** 2)


def _turn(c, axis, deg):
    """The placement turning by deg degrees about the axis through c."""
    import FreeCAD

    r = FreeCAD.Rotation(axis, deg)
    return FreeCAD.Placement(c - r.multVec(c), r)


def _fixed_point(g, axis):
    """The point c of the plane through the origin normal to `axis` with g(c) = c (g a turn
    about `axis`): (I - R) c = b restricted to that plane."""
    import FreeCAD

    a = FreeCAD.Vector(axis).normalize()
    e1 = FreeCAD.Vector(1, 0, 0) if abs(a.x) < 0.9 else FreeCAD.Vector(0, 1, 0)
    e1 = (e1 - a * e1.dot(a)).normalize()
    e2 = a.cross(e1)
    b = g.Base - a * g.Base.dot(a)
    # (I - R) restricted to span(e1, e2) as a 2x2 matrix M: M [x, y] = [b.e1, b.e2]
    r1, r2 = g.Rotation.multVec(e1), g.Rotation.multVec(e2)
    m11, m21 = 1 - r1.dot(e1), -r1.dot(e2)
    m12, m22 = -r2.dot(e1), 1 - r2.dot(e2)
    det = m11 * m22 - m12 * m21
    if abs(det) < 1e-15:
        return None
    y1, y2 = b.dot(e1), b.dot(e2)
    x = (y1 * m22 - m12 * y2) / det
    y = (m11 * y2 - m21 * y1) / det
    return e1 * x + e2 * y
