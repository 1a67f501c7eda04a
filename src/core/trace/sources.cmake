# Sources of the trace module (curves on surfaces by ODEs), relative to src/core.
set(TRACER_TRACE_SOURCES
  trace/traced_curve.cpp
  trace/implicit_surface.cpp
  trace/integrator.cpp
  trace/constrained_curve.cpp
  trace/section.cpp
  trace/silhouette.cpp
  trace/gradient.cpp
  trace/initial_points.cpp
  trace/surface_cells.cpp
  trace/cell_solve.cpp
  trace/contact_points.cpp
  trace/intersection.cpp
  trace/geodesic.cpp
  trace/parallel.cpp
  trace/helix.cpp
)
