cmake_minimum_required(VERSION 3.18)
project(Tracer VERSION 0.1.0 LANGUAGES CXX)

# Tracer: a C++ core (OCCT + Eigen + TBB + Boost headers, no Python, no FreeCAD), a pybind11
# module that FreeCAD's Python imports, and the FreeCAD workbench package.

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(TRACER_BUILD_TESTS "Build the GoogleTest suite and register FreeCAD tests" ON)
option(TRACER_BUILD_BENCH "Build the benchmark executables" ON)
option(TRACER_BUILD_PYTHON "Build the pybind11 module for FreeCAD" ON)

# Where `cmake --install` puts the workbench: <prefix>/Tracer is a FreeCAD Mod folder.
# Default: the user's FreeCAD 0.20 Mod folder.
set(TRACER_MOD_DIR "$ENV{HOME}/.local/share/FreeCAD/Mod" CACHE PATH "FreeCAD Mod folder to install into")

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCASCADE REQUIRED COMPONENTS FoundationClasses ModelingData ModelingAlgorithms)
find_package(TBB REQUIRED)
if(POLICY CMP0167)  # CMake 3.30 on (Debian 13): Boost's own BoostConfig.cmake, which Debian ships
  cmake_policy(SET CMP0167 NEW)
endif()
find_package(Boost 1.70 REQUIRED)

add_subdirectory(src/core)
if(TRACER_BUILD_PYTHON)
  add_subdirectory(src/python)
endif()

include(CTest)
if(TRACER_BUILD_TESTS AND BUILD_TESTING)
  add_subdirectory(tests)
endif()
if(TRACER_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# --- install: one FreeCAD Mod folder -------------------------------------------------------
set(_mod "${TRACER_MOD_DIR}/Tracer")
install(FILES Init.py InitGui.py package.xml DESTINATION "${_mod}")
install(DIRECTORY Resources/ DESTINATION "${_mod}/Resources")
install(DIRECTORY Mod/Tracer/ DESTINATION "${_mod}/Tracer"
        PATTERN "__pycache__" EXCLUDE PATTERN "*.pyc" EXCLUDE)
if(TRACER_BUILD_PYTHON)
  install(TARGETS _core LIBRARY DESTINATION "${_mod}/Tracer")
endif()

# --- the Debian package (scripts/package): the same Mod folder in FreeCAD's system Mod folder
if(TRACER_BUILD_PYTHON)
  include(cmake/Packaging.cmake)
endif()
