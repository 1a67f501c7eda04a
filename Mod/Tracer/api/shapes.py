"""Conversions between FreeCAD shapes and the core's BREP strings and surfaces."""

import math

from .. import _core
from .errors import InvalidInputError


def face_of(shape, what="face"):
    """The single Part.Face in `shape` (a Part.Face, or a shape holding exactly one face)."""
    import Part

    if shape is None:
        raise InvalidInputError(f"{what}: nothing given (an empty selection?)")
    if not isinstance(shape, Part.Shape):
        raise InvalidInputError(f"{what}: expected a Part.Face, got {type(shape).__name__}")
    if shape.isNull():
        raise InvalidInputError(f"{what}: the shape is null")
    if shape.ShapeType == "Face":
        return shape
    faces = shape.Faces
    if len(faces) != 1:
        kind = shape.ShapeType.lower()
        raise InvalidInputError(
            f"{what}: expected one face, got a {kind} with {len(faces)} faces; select a single face")
    return faces[0]


def surface_of(shape, what="face"):
    """The core surface of a face."""
    face = face_of(shape, what)
    return _core.Surface.from_brep(face.exportBrepToString())


def vector3(v, what="vector"):
    """A finite (x, y, z) tuple from a FreeCAD.Vector or any 3-sequence."""
    try:
        t = (float(v[0]), float(v[1]), float(v[2]))
    except (TypeError, IndexError, ValueError):
        raise InvalidInputError(f"{what}: expected a vector of 3 numbers, got {v!r}") from None
    if not all(math.isfinite(c) for c in t):
        raise InvalidInputError(f"{what}: has NaN or infinite components: {t}")
    return t


def shape_from_brep(brep):
    import Part

    shape = Part.Shape()
    shape.importBrepFromString(brep)
    return shape
