# The Tracer core: geometry, tracking, tracing. No Python, no FreeCAD.
# trace/ (curves on surfaces by ODEs) lists its sources in trace/sources.cmake.
include(${CMAKE_CURRENT_SOURCE_DIR}/trace/sources.cmake)
# triple/ (triple points of three surfaces) lists its sources in triple/sources.cmake.
include(${CMAKE_CURRENT_SOURCE_DIR}/triple/sources.cmake)
# clash/ (the clash study of many moving parts) lists its sources in clash/sources.cmake.
include(${CMAKE_CURRENT_SOURCE_DIR}/clash/sources.cmake)
add_library(tracer_core STATIC
  geometry/bezier_patches.cpp
  geometry/surface.cpp
  geometry/fit_surface.cpp
  geometry/offset_field.cpp
  geometry/rigid_motion.cpp
  geometry/deforming_surface.cpp
  geometry/boundary.cpp
  geometry/piecewise_fit.cpp
  geometry/trimmed_domain.cpp
  solver/bernstein.cpp
  solver/subdivision.cpp
  track/intersection_pair.cpp
  track/loop.cpp
  track/march.cpp
  track/seed.cpp
  track/motion_forms.cpp
  track/transition_system.cpp
  track/transition.cpp
  track/degenerate.cpp
  track/events.cpp
  track/pole_transition.cpp
  track/boundary_end.cpp
  track/boundary_pieces.cpp
  track/boundary_transition.cpp
  track/tracker.cpp
  track/tracker_evolution.cpp
  track/tracker_surgery.cpp
  track/curve_fit.cpp
  track/solver_seeds.cpp
  track/shape_side.cpp
  track/swept_box.cpp
  track/wire_join.cpp
  track/contact_events.cpp
  track/shape_tracker.cpp
  track/wire_shape.cpp
  ${TRACER_TRACE_SOURCES}
  ${TRACER_TRIPLE_SOURCES}
  ${TRACER_CLASH_SOURCES}
)
target_include_directories(tracer_core PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_include_directories(tracer_core SYSTEM PUBLIC ${OpenCASCADE_INCLUDE_DIR})
target_link_libraries(tracer_core PUBLIC
  Eigen3::Eigen TBB::tbb Boost::headers
  TKernel TKMath TKG2d TKG3d TKGeomBase TKBRep TKGeomAlgo TKTopAlgo)
target_compile_options(tracer_core PRIVATE -Wall -Wextra -Wno-deprecated-declarations)
