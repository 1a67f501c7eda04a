# Benchmarks: standalone executables that print a table (and optionally write JSON).

# The scenarios with exact answers live in tests/support; tests/ defines tracer_scenarios only
# when testing is on, so otherwise the benchmarks build their own copy.
if(TARGET tracer_scenarios)
  set(TRACER_BENCH_SCENARIOS tracer_scenarios)
else()
  add_library(tracer_bench_scenarios STATIC ${PROJECT_SOURCE_DIR}/tests/support/scenarios.cpp)
  target_include_directories(tracer_bench_scenarios PUBLIC ${PROJECT_SOURCE_DIR}/tests/support)
  target_link_libraries(tracer_bench_scenarios PUBLIC tracer_core TKPrim)
  set(TRACER_BENCH_SCENARIOS tracer_bench_scenarios)
endif()

# Tracking vs GeomAPI_IntSS recomputed at every frame: CPU time, accuracy, loop counts.
add_executable(track_vs_intss track_vs_intss.cpp)
target_link_libraries(track_vs_intss PRIVATE ${TRACER_BENCH_SCENARIOS})
target_compile_options(track_vs_intss PRIVATE -Wall -Wextra -Wno-deprecated-declarations)
# The build type goes into the report: figures from a Debug build mean little.
target_compile_definitions(track_vs_intss PRIVATE TRACER_BENCH_BUILD_TYPE="$<CONFIG>")

# Transition points (torus pair, two B-spline sheets) and a whole run with events vs IntSS.
add_executable(transitions_vs_intss transitions_vs_intss.cpp)
target_link_libraries(transitions_vs_intss PRIVATE ${TRACER_BENCH_SCENARIOS})
target_compile_options(transitions_vs_intss PRIVATE -Wall -Wextra -Wno-deprecated-declarations)

# Plane sections and closest points by ODE vs GeomAPI_IntSS and GeomAPI_ProjectPointOnSurf.
add_executable(sections_vs_occt sections_vs_occt.cpp)
target_link_libraries(sections_vs_occt PRIVATE ${TRACER_BENCH_SCENARIOS})
target_compile_options(sections_vs_occt PRIVATE -Wall -Wextra -Wno-deprecated-declarations)
target_compile_definitions(sections_vs_occt PRIVATE TRACER_BENCH_BUILD_TYPE="$<CONFIG>")

# The 7x7 triple-point event search: each equation's own degrees vs the former common degree.
add_executable(triple_events_bench triple_events.cpp)
target_include_directories(triple_events_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/core/triple)
target_link_libraries(triple_events_bench PRIVATE ${TRACER_BENCH_SCENARIOS})
target_compile_options(triple_events_bench PRIVATE -Wall -Wextra -Wno-deprecated-declarations)

# One tracked run of two BREP faces (bench/cases.py exports the table's cases): its phases,
# the transition and boundary searches alone; for `perf record`.
add_executable(profile_case profile_case.cpp)
target_link_libraries(profile_case PRIVATE tracer_core)
target_compile_options(profile_case PRIVATE -Wall -Wextra -Wno-deprecated-declarations)
