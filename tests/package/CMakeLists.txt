# The Debian package, built by CPack from this build tree and installed into a clean place:
# extracted (dpkg -x) into a temporary root always; and, when the test runs as root (CI) and no
# freecad-tracer is installed, installed for real with dpkg -i, used, and removed with dpkg -r,
# which must leave no file behind. In each, `import Tracer`, the demo and a document test run
# in freecadcmd against the installed copy. Skipped (77) without dpkg-deb or cpack.
find_program(FREECADCMD freecadcmd)
if(NOT FREECADCMD)
  return()
endif()
add_test(NAME package.deb
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_package.py
                 --build ${PROJECT_BINARY_DIR} --source ${PROJECT_SOURCE_DIR}
                 --out ${CMAKE_CURRENT_BINARY_DIR}/out)
set_tests_properties(package.deb PROPERTIES LABELS package TIMEOUT 900 SKIP_RETURN_CODE 77
                     RESOURCE_LOCK tracer_system_freecad)
