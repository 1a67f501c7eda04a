# The pybind11 module `Tracer._core`: conversions only, no logic. Built against the Python
# that FreeCAD uses (/usr/bin/python3 on Debian 12).
set(PYBIND11_FINDPYTHON ON)
if(NOT Python_EXECUTABLE)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python COMPONENTS Interpreter Development.Module REQUIRED)
find_package(pybind11 CONFIG REQUIRED)

pybind11_add_module(_core module.cpp bind_trace.cpp bind_triple.cpp bind_shape.cpp bind_clash.cpp)
target_link_libraries(_core PRIVATE tracer_core)
target_compile_options(_core PRIVATE -Wno-deprecated-declarations)

# Stage a complete FreeCAD Mod folder in the build tree (<build>/Mod/Tracer) so that tests and
# the demo run against exactly what `cmake --install` installs.
set(TRACER_STAGE_DIR ${PROJECT_BINARY_DIR}/Mod/Tracer CACHE INTERNAL "")
# The package folder is copied afresh, so that a module moved or removed in the source does not
# linger in the stage.
add_custom_target(tracer_stage ALL
  COMMAND ${CMAKE_COMMAND} -E remove_directory ${TRACER_STAGE_DIR}/Tracer
  COMMAND ${CMAKE_COMMAND} -E make_directory ${TRACER_STAGE_DIR}/Tracer
  COMMAND ${CMAKE_COMMAND} -E copy_if_different
          ${PROJECT_SOURCE_DIR}/Init.py ${PROJECT_SOURCE_DIR}/InitGui.py ${PROJECT_SOURCE_DIR}/package.xml
          ${TRACER_STAGE_DIR}/
  COMMAND ${CMAKE_COMMAND} -E copy_directory ${PROJECT_SOURCE_DIR}/Resources ${TRACER_STAGE_DIR}/Resources
  COMMAND ${CMAKE_COMMAND} -E copy_directory ${PROJECT_SOURCE_DIR}/Mod/Tracer ${TRACER_STAGE_DIR}/Tracer
  COMMAND ${CMAKE_COMMAND} -E copy_if_different $<TARGET_FILE:_core> ${TRACER_STAGE_DIR}/Tracer/
  DEPENDS _core
  COMMENT "Staging the FreeCAD Mod folder in ${TRACER_STAGE_DIR}")
