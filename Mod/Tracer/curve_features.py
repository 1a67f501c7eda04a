"""Documents saved by Tracer 0.1 name their curve features' proxies `Tracer.curve_features`
(CurveFeature, ViewProviderCurve): this module keeps them opening. New code uses
Tracer.features.curves and Tracer.gui.view_provider."""

from .features.curves import CurveFeature  # noqa: F401

try:  # the view provider exists only with the GUI
    import FreeCAD

    if FreeCAD.GuiUp:
        from .gui.view_provider import ViewProviderCurve  # noqa: F401
except ImportError:
    pass
