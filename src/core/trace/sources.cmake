# Sources of the trace module (curves on surfaces by ODEs), relative to src/core.
set(TRACER_TRACE_SOURCES
)
