"""Offset fields U(s) of the generalized offsets X(s,t) = x(s) + t U(s), and rigid motions
X(s,t) = g(t) (x(s) + t U(s)) (Rotation, Screw, Placements).

A field is given without a face and is bound to its face's surface when a Tracker is made.
"""

import math

from .. import _core
from .errors import InvalidInputError
from .shapes import surface_of, vector3


class Field:
    """Base of the field specifications."""

    def build(self, base, tolerance):
        """The core OffsetField on `base` (a core Surface)."""
        raise NotImplementedError

    def surface(self, base, tolerance, t0, t1, require_transversal=True):
        """The core DeformingSurface of `base` under this field over the run [t0, t1].
        require_transversal=False lets the face slide in itself (a face of a moving solid)."""
        return _core.DeformingSurface(base, self.build(base, tolerance), require_transversal=require_transversal)

    def to_dict(self):
        raise NotImplementedError


class Static(Field):
    """The surface does not move: U = 0."""

    def build(self, base, tolerance):
        return _core.static_field()

    def to_dict(self):
        return {"kind": "Static"}

    def __repr__(self):
        return "Static()"


class Translation(Field):
    """A rigid translation: U = v, so X(s,1) = x(s) + v."""

    def __init__(self, vector):
        self.vector = vector3(vector, "Translation")
        if self.vector == (0.0, 0.0, 0.0):
            raise InvalidInputError("Translation: the vector is zero; use Static() for no motion")

    def build(self, base, tolerance):
        return _core.translation_field(self.vector)

    def to_dict(self):
        return {"kind": "Translation", "vector": list(self.vector)}

    def __repr__(self):
        return "Translation({:g}, {:g}, {:g})".format(*self.vector)


class Morph(Field):
    """Morph the face into `target`: U = y(s) - x(s) on normalised parameter boxes.

    `target` is a face, or (document object, 'FaceN'), which a Track keeps as a link."""

    def __init__(self, target):
        self.link = None
        if isinstance(target, tuple) and len(target) == 2:
            self.link = target
            obj, sub = target
            if obj is None or not hasattr(obj, "Shape"):
                raise InvalidInputError("Morph target: expected (object with a Shape, 'FaceN')")
            target = obj.Shape.getElement(sub) if sub else obj.Shape
        self.target = target
        self._target_surface = surface_of(target, "Morph target")

    def build(self, base, tolerance):
        return _core.morph_field(base, self._target_surface)

    def to_dict(self):
        return {"kind": "Morph"}

    def __repr__(self):
        return "Morph(<face>)"


class NormalOffset(Field):
    """Offset along the unit normal: U = d n(s), fitted by a B-spline within the tolerance."""

    def __init__(self, distance):
        try:
            self.distance = float(distance)
        except (TypeError, ValueError):
            raise InvalidInputError(f"NormalOffset: expected a number, got {distance!r}") from None
        if not math.isfinite(self.distance):
            raise InvalidInputError("NormalOffset: the distance is NaN or infinite")
        if self.distance == 0:
            raise InvalidInputError("NormalOffset: the distance is zero; use Static() for no motion")

    def build(self, base, tolerance):
        return _core.normal_offset_field(base, self.distance, 0.1 * tolerance)

    def to_dict(self):
        return {"kind": "NormalOffset", "distance": self.distance}

    def __repr__(self):
        return f"NormalOffset({self.distance:g})"


class Poles(Field):
    """Explicit vector poles on the face's own B-spline knots: U = sum N_i(u) N_j(v) P_ij.

    `poles` is a list of rows (u index) of vectors (v index); `Tracer.pole_counts(face)` tells
    the shape the face needs.
    """

    def __init__(self, poles):
        try:
            self.poles = [[vector3(p, "Poles") for p in row] for row in poles]
        except TypeError:
            raise InvalidInputError("Poles: expected a list of rows of vectors") from None

    def build(self, base, tolerance):
        return _core.pole_field(base, self.poles)

    def to_dict(self):
        return {"kind": "Poles", "poles": [[list(p) for p in row] for row in self.poles]}

    def __repr__(self):
        rows = len(self.poles)
        cols = len(self.poles[0]) if rows else 0
        return f"Poles({rows}x{cols})"


def _number(x, what):
    try:
        v = float(x)
    except (TypeError, ValueError):
        raise InvalidInputError(f"{what}: expected a number, got {x!r}") from None
    if not math.isfinite(v):
        raise InvalidInputError(f"{what} is NaN or infinite")
    return v


class _Motion(Field):
    """A rigid motion g(t) of the face, with an optional deformation in the face's own frame
    (Static, NormalOffset or Poles): X(s,t) = g(t) (x(s) + t U(s))."""

    _name = "Motion"

    def _set_deformation(self, deformation):
        deformation = Static() if deformation is None else deformation
        if isinstance(deformation, Translation):
            raise InvalidInputError(f"{self._name}: a Translation cannot be combined with a rigid motion; a turn "
                                    "with a slide along its axis is a Screw, any other path is Placements")
        if not isinstance(deformation, (Static, NormalOffset, Poles)):
            raise InvalidInputError(f"{self._name}: deformation must be Static(), NormalOffset(d) or Poles(rows), "
                                    f"not {deformation!r}")
        self.deformation = deformation

    def build(self, base, tolerance):
        return self.deformation.build(base, tolerance)

    def motion(self, t0, t1):
        raise NotImplementedError

    def surface(self, base, tolerance, t0, t1, require_transversal=True):
        return _core.DeformingSurface(base, self.build(base, tolerance), self.motion(t0, t1),
                                      require_transversal=require_transversal)

    def _extra(self):
        return "" if isinstance(self.deformation, Static) else f", deformation={self.deformation!r}"


class Rotation(_Motion):
    """Turns the face by `angle` degrees (right hand) about the axis through `center` along
    `axis`, uniformly over the run: by angle (t - t0) / (t1 - t0) at time t, the face as given
    at t0. `deformation`: an optional NormalOffset or Poles field in the face's own frame."""

    _name = "Rotation"

    def __init__(self, center, axis, angle, deformation=None):
        self.center = vector3(center, "Rotation center")
        self.axis = vector3(axis, "Rotation axis")
        if self.axis == (0.0, 0.0, 0.0):
            raise InvalidInputError("Rotation: the axis is the zero vector")
        self.angle = _number(angle, "Rotation angle")
        if self.angle == 0:
            raise InvalidInputError("Rotation: the angle is zero; use Static() for no motion")
        self._set_deformation(deformation)

    def motion(self, t0, t1):
        return _core.rotation_motion(self.center, self.axis, math.radians(self.angle), t0, t1)

    def to_dict(self):
        return {"kind": "Rotation", "center": list(self.center), "axis": list(self.axis), "angle": self.angle,
                "deformation": self.deformation.to_dict()}

    def __repr__(self):
        return "Rotation(({:g}, {:g}, {:g}), ({:g}, {:g}, {:g}), {:g}{})".format(
            *self.center, *self.axis, self.angle, self._extra())


class Screw(_Motion):
    """Rotation plus a slide of `advance` (length) along the axis over the run, in proportion
    to the turn: a drill, a screw."""

    _name = "Screw"

    def __init__(self, center, axis, angle, advance, deformation=None):
        self.center = vector3(center, "Screw center")
        self.axis = vector3(axis, "Screw axis")
        if self.axis == (0.0, 0.0, 0.0):
            raise InvalidInputError("Screw: the axis is the zero vector")
        self.angle = _number(angle, "Screw angle")
        self.advance = _number(advance, "Screw advance")
        if self.angle == 0 and self.advance == 0:
            raise InvalidInputError("Screw: the angle and the advance are both zero; use Static() for no motion")
        self._set_deformation(deformation)

    def motion(self, t0, t1):
        return _core.screw_motion(self.center, self.axis, math.radians(self.angle), self.advance, t0, t1)

    def to_dict(self):
        return {"kind": "Screw", "center": list(self.center), "axis": list(self.axis), "angle": self.angle,
                "advance": self.advance, "deformation": self.deformation.to_dict()}

    def __repr__(self):
        return "Screw(({:g}, {:g}, {:g}), ({:g}, {:g}, {:g}), {:g}, {:g}{})".format(
            *self.center, *self.axis, self.angle, self.advance, self._extra())


def _rigid(p, j):
    """(rotation rows, translation) of a FreeCAD.Placement or FreeCAD.Matrix (conversion only)."""
    m = p.toMatrix() if hasattr(p, "toMatrix") else p
    try:
        rows = tuple((float(getattr(m, f"A{i}1")), float(getattr(m, f"A{i}2")), float(getattr(m, f"A{i}3")))
                     for i in (1, 2, 3))
        move = (float(m.A14), float(m.A24), float(m.A34))
    except (AttributeError, TypeError, ValueError):
        raise InvalidInputError(f"Placements: placement {j} is not a FreeCAD.Placement or Matrix: {p!r}") from None
    return rows, move


class Placements(_Motion):
    """Keyframed rigid motion: at times[j] the face has placement placements[j]
    (FreeCAD.Placement); the face as given is at placements[0]. Between keyframes the screw
    motion that carries one placement into the next (Chasles), turning by at most a half
    turn; before the first and after the last keyframe the end screws continue."""

    _name = "Placements"

    def __init__(self, times, placements, deformation=None):
        try:
            self.times = [_number(t, "Placements time") for t in times]
            placements = list(placements)
        except TypeError:
            raise InvalidInputError("Placements: expected a list of times and a list of placements") from None
        if len(self.times) != len(placements):
            raise InvalidInputError(f"Placements: {len(self.times)} times but {len(placements)} placements")
        if len(self.times) < 2:
            raise InvalidInputError("Placements: at least two keyframes are needed")
        self.placements = placements
        self._rigid = [_rigid(p, j) for j, p in enumerate(placements)]
        self._set_deformation(deformation)
        self._core = _core.placement_motion(self.times, self._rigid)  # checks the keyframes now

    def motion(self, t0, t1):
        return self._core

    def to_dict(self):
        return {"kind": "Placements", "times": list(self.times),
                "placements": [[list(r) for r in rows] + [list(p)] for rows, p in self._rigid],
                "deformation": self.deformation.to_dict()}

    def __repr__(self):
        return f"Placements({len(self.times)} keyframes{self._extra()})"


def placement_of(field, t0, t1):
    """t -> the rigid placement (FreeCAD.Placement) by which a rigid `field` (Static,
    Translation, Rotation, Screw, Placements without a deformation) carries its face as given
    to time t over the run [t0, t1]: t v for a Translation (X = x + t v), else the core's motion
    read off where it takes the origin and the unit points (a conversion: g(y) = R y + b)."""
    import FreeCAD

    if isinstance(field, Static):
        return lambda t: FreeCAD.Placement()
    if isinstance(field, Translation):
        v = FreeCAD.Vector(*field.vector)
        return lambda t: FreeCAD.Placement(v * t, FreeCAD.Rotation())
    if not isinstance(field, _Motion):
        raise InvalidInputError(f"placement_of: {field!r} is not a rigid motion")
    motion = field.motion(t0, t1)

    def at(t):
        b = FreeCAD.Vector(*motion.apply((0.0, 0.0, 0.0), t))
        cols = [FreeCAD.Vector(*motion.apply(e, t)) - b for e in ((1.0, 0, 0), (0, 1.0, 0), (0, 0, 1.0))]
        m = FreeCAD.Matrix(cols[0].x, cols[1].x, cols[2].x, b.x, cols[0].y, cols[1].y, cols[2].y, b.y,
                           cols[0].z, cols[1].z, cols[2].z, b.z, 0, 0, 0, 1)
        return FreeCAD.Placement(m)

    return at


def pole_counts(face):
    """(rows, columns) of poles that a Poles field on `face` needs."""
    return _core.pole_counts(surface_of(face))
