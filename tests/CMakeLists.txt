find_package(GTest REQUIRED)
include(GoogleTest)

# Scenarios with exact answers, shared by tests and benchmarks.
add_library(tracer_scenarios STATIC support/scenarios.cpp)
target_include_directories(tracer_scenarios PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(tracer_scenarios PUBLIC tracer_core TKPrim)

# One gtest executable for the core; its sources mirror src/core/<module>/.
file(GLOB_RECURSE TRACER_CORE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/*.cpp)
add_executable(tracer_core_tests ${TRACER_CORE_TESTS})
target_link_libraries(tracer_core_tests PRIVATE tracer_scenarios TKFillet TKBool GTest::gtest_main)
target_compile_options(tracer_core_tests PRIVATE -Wno-deprecated-declarations)
# Faces kept as BREP files (tests/data): failures found by the fuzz harness, kept as tests.
target_compile_definitions(tracer_core_tests PRIVATE TRACER_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
gtest_discover_tests(tracer_core_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS core)

if(TRACER_BUILD_PYTHON)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/freecad/CMakeLists.txt)
    add_subdirectory(freecad)
  endif()
  add_subdirectory(gui)
  add_subdirectory(package)
endif()
