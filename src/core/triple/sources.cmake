# Sources of the triple module (triple points of three deforming surfaces), relative to src/core.
set(TRACER_TRIPLE_SOURCES
  triple/triple_point.cpp
  triple/triple_system.cpp
  triple/triple_seed.cpp
  triple/triple_events.cpp
  triple/triple_march.cpp
  triple/triple_tracker.cpp
  triple/triple_cut.cpp
)
