# Sources of the clash module (the clash study of many moving parts), relative to src/core.
set(TRACER_CLASH_SOURCES
  clash/clash_study.cpp
)
