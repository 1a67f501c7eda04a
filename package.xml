<?xml version="1.0" encoding="UTF-8" standalone="no" ?>
<package format="1" xmlns="https://wiki.freecad.org/Package_Metadata">
  <name>Tracer</name>
  <description>Tracks the intersection curves of deforming B-spline surfaces through time, and traces curves on surfaces by ODEs. C++ core (OpenCASCADE, Eigen, TBB) with a pybind11 module.</description>
  <version>0.1.0</version>
  <date>2026-12-14</date>
  <maintainer email="tracer@example.org">Tracer developers</maintainer>
  <license file="LICENSE">LGPL-2.1-or-later</license>
  <url type="repository" branch="main">https://example.org/tracer</url>
  <icon>Resources/icons/Tracer.svg</icon>
  <freecadmin>0.20</freecadmin>
  <freecadmax>1.0.99</freecadmax>
  <content>
    <workbench>
      <name>Tracer</name>
      <classname>TracerWorkbench</classname>
      <subdirectory>./</subdirectory>
      <icon>Resources/icons/Tracer.svg</icon>
      <!-- Tested on FreeCAD 0.20 (Debian 12) and 1.0 (Debian 13): every 1.0.x bug-fix release, not 1.1 -->
      <freecadmin>0.20</freecadmin>
      <freecadmax>1.0.99</freecadmax>
      <pythonmin>3.8</pythonmin>
      <tag>intersection</tag>
      <tag>surface</tag>
      <tag>B-spline</tag>
    </workbench>
  </content>
</package>
