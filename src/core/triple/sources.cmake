# Sources of the triple module (triple points of three deforming surfaces), relative to src/core.
set(TRACER_TRIPLE_SOURCES
)
