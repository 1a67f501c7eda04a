"""Tracer: track intersection curves of deforming B-spline surfaces in FreeCAD.

Macro API (see README.md)::

    import Tracer
    tr = Tracer.Tracker(faceA, faceB, fieldA=Tracer.Translation(FreeCAD.Vector(0, 0, -4)),
                        fieldB=Tracer.Static(), t0=0.0, t1=1.0, tolerance=1e-7)
    res = tr.run(frames=201)
"""

from .api import (  # noqa: F401
    Static,
    Translation,
    Morph,
    NormalOffset,
    Poles,
    pole_counts,
    Tracker,
    TrackResult,
    Frame,
    Loop,
    Event,
    TracerError,
    InvalidInputError,
    DegenerateGeometryError,
    NotConvergedError,
    CancelledError,
    UnsupportedError,
    GeometryKernelError,
    curves,  # curves on surfaces by ODEs: Tracer.curves.section, ...
)
from .features import (  # noqa: F401
    makeTrack,
    events_of,
    makeSection,
    makeGradient,
    makeClosestPoint,
    makeIntersection,
    makeParallel,
    makeIsoDistance,
    makeHelix,
    makeSilhouette,
)

# The package's layout (imports go one way, down this list):
#   commands/  workbench commands (GUI only), read the selection, call features
#   gui/       task panels, view providers, the time slider and timeline (GUI only)
#   features/  parametric document objects; execute() calls one api function
#   api/       the macro API: fields, Tracker and its results, curves on surfaces
#   _core      the C++ core (pybind11)

__version__ = "0.1.0"
