"""Tracer: track intersection curves of deforming B-spline surfaces in FreeCAD.

Macro API (see README.md)::

    import Tracer
    tr = Tracer.Tracker(faceA, faceB, fieldA=Tracer.Translation(FreeCAD.Vector(0, 0, -4)),
                        fieldB=Tracer.Static(), t0=0.0, t1=1.0, tolerance=1e-7)
    res = tr.run(frames=201)
"""

from .fields import Static, Translation, Morph, NormalOffset, Poles, pole_counts  # noqa: F401
from .tracking import Tracker, TrackResult, Frame, Loop, Event  # noqa: F401
from .errors import (  # noqa: F401
    TracerError,
    InvalidInputError,
    DegenerateGeometryError,
    NotConvergedError,
    CancelledError,
    UnsupportedError,
    GeometryKernelError,
)

from .features import makeTrack, events_of  # noqa: F401,E402
from . import curves  # noqa: F401,E402  (curves on surfaces by ODEs: Tracer.curves.section, ...)
from .curve_features import (  # noqa: F401,E402
    makeSection,
    makeGradient,
    makeClosestPoint,
    makeIntersection,
    makeParallel,
    makeIsoDistance,
    makeHelix,
    makeSilhouette,
)

__version__ = "0.1.0"
