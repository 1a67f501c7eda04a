"""Offset fields U(s) of the generalized offsets X(s,t) = x(s) + t U(s).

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


def pole_counts(face):
    """(rows, columns) of poles that a Poles field on `face` needs."""
    return _core.pole_counts(surface_of(face))
