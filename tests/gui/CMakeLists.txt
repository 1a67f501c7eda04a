# GUI test: the FreeCAD GUI under Xvfb runs test_gui.py against the staged workbench (the same
# private HOME as the document tests). It drives the Track command, the task panel and the time
# slider, and saves screenshots into this build folder.
find_program(XVFB_RUN xvfb-run)
find_program(FREECAD_GUI freecad)
if(NOT XVFB_RUN OR NOT FREECAD_GUI)
  message(WARNING "xvfb-run or freecad not found: the FreeCAD GUI test is not registered")
  return()
endif()

set(TRACER_TEST_HOME ${PROJECT_BINARY_DIR}/freecad-home)
file(MAKE_DIRECTORY ${TRACER_TEST_HOME}/.local/share/FreeCAD/Mod)
if(NOT IS_SYMLINK ${TRACER_TEST_HOME}/.local/share/FreeCAD/Mod/Tracer)
  file(CREATE_LINK ${TRACER_STAGE_DIR} ${TRACER_TEST_HOME}/.local/share/FreeCAD/Mod/Tracer SYMBOLIC)
endif()

# test_share_gui.py: the preferences page, the animation and the export actions (issue 17).
foreach(name test_gui test_share_gui)
  add_test(NAME gui.${name}
           COMMAND ${CMAKE_COMMAND} -E env HOME=${TRACER_TEST_HOME} QTWEBENGINE_DISABLE_SANDBOX=1
                   MPLBACKEND=Agg TRACER_TEST_OUT=${CMAKE_CURRENT_BINARY_DIR}
                   ${XVFB_RUN} -a -s "-screen 0 1600x1000x24"
                   ${FREECAD_GUI} ${CMAKE_CURRENT_SOURCE_DIR}/${name}.py)
  # FreeCAD writes its settings into HOME when it quits: not at the same time as another FreeCAD.
  set_tests_properties(gui.${name} PROPERTIES LABELS gui TIMEOUT 300 RESOURCE_LOCK tracer_freecad_home)
endforeach()
