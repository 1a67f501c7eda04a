"""Parametric document features: the Track, the Clash study and the curve features, and the document helpers
they share (linked shapes, transactions). Each feature's execute() reads its properties and
calls one function of Tracer.api; view providers are attached only when the GUI is up.

Documents store a feature's proxy by module and class name: the names below are re-exported so
that documents saved when they lived in `Tracer.features` keep opening.
"""

from .track import TrackFeature, makeTrack, events_of, is_three  # noqa: F401
from .clash import ClashFeature, makeClashStudy, clashes_of  # noqa: F401
from .export import export_step, export_events_csv  # noqa: F401
from .samples import samples_of  # noqa: F401
from .curves import (  # noqa: F401
    CurveFeature,
    KINDS,
    make_curve,
    makeSection,
    makeGradient,
    makeClosestPoint,
    makeIntersection,
    makeParallel,
    makeIsoDistance,
    makeHelix,
    makeSilhouette,
)
