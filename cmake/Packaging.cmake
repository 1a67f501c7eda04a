# The Debian package of the workbench (scripts/package builds it): CPack's DEB generator over
# the install component "deb", which puts the same Mod folder as `cmake --install` into
# FreeCAD's system Mod folder, so FreeCAD finds it for every user. Debian's FreeCAD 0.20 scans
# <HomePath>/Mod = /usr/lib/freecad/Mod, a link to /usr/share/freecad/Mod (FreeCAD.getHomePath()
# is /usr/lib/freecad/, getResourceDir() /usr/share/freecad/), and the user's Mod folder after
# it (a workbench of the same name there wins, as a developer's build should).
#
#   cpack -G DEB --config <build>/CPackConfig.cmake -B <out>   ->  freecad-tracer_<ver>_<arch>.deb
#
# The component is EXCLUDE_FROM_ALL: `cmake --install` (scripts/demo) never writes into /usr.
set(TRACER_SYSTEM_MOD_DIR "share/freecad/Mod" CACHE STRING
    "FreeCAD's system Mod folder, relative to the package's /usr prefix")
set(_deb_mod "${TRACER_SYSTEM_MOD_DIR}/Tracer")
install(FILES Init.py InitGui.py package.xml DESTINATION "${_deb_mod}" COMPONENT deb EXCLUDE_FROM_ALL)
install(DIRECTORY Resources/ DESTINATION "${_deb_mod}/Resources" COMPONENT deb EXCLUDE_FROM_ALL)
install(DIRECTORY Mod/Tracer/ DESTINATION "${_deb_mod}/Tracer" COMPONENT deb EXCLUDE_FROM_ALL
        PATTERN "__pycache__" EXCLUDE PATTERN "*.pyc" EXCLUDE)
install(TARGETS _core LIBRARY DESTINATION "${_deb_mod}/Tracer" COMPONENT deb EXCLUDE_FROM_ALL)

# Python writes byte code beside the modules when root runs FreeCAD; prerm removes it, so that
# `dpkg -r` leaves no file behind (what Debian's py3clean does for packaged modules).
set(_control "${PROJECT_BINARY_DIR}/debian-control")
file(MAKE_DIRECTORY "${_control}")
file(WRITE "${_control}/prerm"
     "#!/bin/sh\nset -e\nif [ -d /usr/${_deb_mod} ]; then\n"
     "  find /usr/${_deb_mod} -depth -name __pycache__ -type d -exec rm -rf {} +\nfi\n")
file(CHMOD "${_control}/prerm" PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ
     GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME freecad-tracer)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_VENDOR "Tracer")
set(CPACK_PACKAGE_CONTACT "Tracer developers <tracer@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "FreeCAD workbench: track the intersection curves of deforming surfaces")
set(CPACK_PACKAGE_DESCRIPTION
    "Tracer follows the intersection curves of two or three deforming faces through time, with \
the exact times of their topological events, and traces curves on surfaces. It installs into \
FreeCAD's system Mod folder for every user.")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_INSTALL_CMAKE_PROJECTS "${PROJECT_BINARY_DIR};Tracer;deb;/")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_STRIP_FILES ON)  # the module without its symbol tables
set(CPACK_DEBIAN_PACKAGE_SECTION science)
# The OCCT and TBB runtime libraries _core links, found by dpkg-shlibdeps; FreeCAD itself and
# NumPy (the loops' arrays) by name. Pillow makes the animations; ffmpeg their MP4s.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "freecad-python3 (>= 0.20), python3-numpy")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "python3-pil, python3-matplotlib")
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "ffmpeg")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA "${_control}/prerm")
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION TRUE)
# cpack runs the `preinstall` target first; without this it would build everything (tests,
# benchmarks) for a package that holds the module only.
set(CMAKE_SKIP_INSTALL_ALL_DEPENDENCY ON)
include(CPack)
