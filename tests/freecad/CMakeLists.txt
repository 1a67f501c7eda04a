# FreeCAD document tests: unittest modules run inside freecadcmd against the staged workbench.
find_program(FREECADCMD freecadcmd)
if(NOT FREECADCMD)
  message(WARNING "freecadcmd not found: the FreeCAD document tests are not registered")
  return()
endif()

# A private HOME whose FreeCAD Mod folder links to the staged workbench, so tests never touch
# the user's FreeCAD and always see this build.
set(TRACER_TEST_HOME ${PROJECT_BINARY_DIR}/freecad-home)
file(MAKE_DIRECTORY ${TRACER_TEST_HOME}/.local/share/FreeCAD/Mod)
file(CREATE_LINK ${TRACER_STAGE_DIR} ${TRACER_TEST_HOME}/.local/share/FreeCAD/Mod/Tracer SYMBOLIC)

file(GLOB TRACER_FREECAD_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
foreach(test ${TRACER_FREECAD_TESTS})
  get_filename_component(name ${test} NAME_WE)
  add_test(NAME freecad.${name}
           COMMAND ${CMAKE_COMMAND} -E env HOME=${TRACER_TEST_HOME} MPLBACKEND=Agg
                   TRACER_RUN=${CMAKE_CURRENT_SOURCE_DIR}/run_unittest.py TRACER_TEST_MODULE=${test}
                   TRACER_TEST_OUT=${CMAKE_CURRENT_BINARY_DIR}/out
                   ${FREECADCMD} ${PROJECT_SOURCE_DIR}/scripts/fcrun.py)
  set_tests_properties(freecad.${name} PROPERTIES LABELS freecad TIMEOUT 900 RESOURCE_LOCK tracer_freecad_home)
endforeach()
