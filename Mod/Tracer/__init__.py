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
    Rotation,
    Screw,
    Placements,
    pole_counts,
    Tracker,
    TrackResult,
    Frame,
    Loop,
    Event,
    ClashStudy,  # the clash study of many moving parts (api/clash.py)
    AssemblyMotion,  # a FreeCAD 1.0 Assembly driven by a joint, as a clash study's parts (api/assembly.py)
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
    makeClashStudy,
    clashes_of,
    makeSection,
    makeGradient,
    makeClosestPoint,
    makeIntersection,
    makeParallel,
    makeIsoDistance,
    makeHelix,
    makeSilhouette,
    export_step,
    export_events_csv,
    samples_of,
)


def export_animation(track, path, **options):
    """Renders the 3D view at every frame of `track` into an animated GIF (or MP4); needs the
    GUI (FreeCAD, or `xvfb-run freecad macro.py`). See Tracer.gui.animation.export_animation."""
    import FreeCAD

    if not FreeCAD.GuiUp:
        raise UnsupportedError("export_animation renders the 3D view: run it in FreeCAD's GUI "
                               "(under Xvfb for a macro: xvfb-run -a freecad macro.py), not in freecadcmd")
    from .gui.animation import export_animation as export

    return export(track, path, **options)


# The package's layout (imports go one way, down this list):
#   commands/  workbench commands (GUI only), read the selection, call features
#   gui/       task panels, view providers, the time slider and timeline (GUI only)
#   features/  parametric document objects; execute() calls one api function
#   api/       the macro API: fields, Tracker and its results, curves on surfaces
#   _core      the C++ core (pybind11)

__version__ = "0.1.0"
