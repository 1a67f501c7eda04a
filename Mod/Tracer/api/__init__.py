"""The macro API: fields, trackers and their results, curves on surfaces, errors.

No FreeCAD document here: these take `Part.Face` objects (or shapes) and give plain results.
Every geometric computation happens in the C++ core (`Tracer._core`); this layer converts.
"""

from .errors import (  # noqa: F401
    TracerError,
    InvalidInputError,
    DegenerateGeometryError,
    NotConvergedError,
    CancelledError,
    UnsupportedError,
    GeometryKernelError,
)
from .fields import Static, Translation, Morph, NormalOffset, Poles, Rotation, Screw, Placements, pole_counts  # noqa: F401
from .tracking import Tracker, TrackResult, Frame, Loop, Event  # noqa: F401
from .objects import ObjectTracker, ObjectTrackResult, ObjectFrame, Wire, ContactEvent  # noqa: F401
from .clash import ClashStudy, ClashResult, ClashRow, ClashFrame  # noqa: F401
from .assembly import AssemblyMotion  # noqa: F401  (a FreeCAD 1.0 Assembly driven by a joint)
from . import curves  # noqa: F401
