// Faces with known answers for the trace tests: full sphere, finite cylinder, torus, square
// plane and the paraboloid z = x^2 + y^2 as an exact degree-2 Bezier patch.
#pragma once

#include <BRepBuilderAPI_MakeFace.hxx>
#include <Geom_BezierSurface.hxx>
#include <Geom_CylindricalSurface.hxx>
#include <Geom_SphericalSurface.hxx>
#include <Precision.hxx>
#include <TColgp_Array2OfPnt.hxx>
#include <cmath>
#include <gp_Ax3.hxx>

#include "scenarios.h"
#include "tracer/geometry/surface.h"

namespace tracer::tracetest {

inline Surface sphereFace(const Vec3& c, double r) {
  Handle(Geom_SphericalSurface) s =
      new Geom_SphericalSurface(gp_Ax3(gp_Pnt(c.x(), c.y(), c.z()), gp::DZ()), r);
  return Surface::fromFace(
      BRepBuilderAPI_MakeFace(s, 0, 2 * M_PI, -M_PI / 2, M_PI / 2, Precision::Confusion()));
}

// Axis z through the origin, z in [z0, z1].
inline Surface cylinderFace(double r, double z0, double z1) {
  Handle(Geom_CylindricalSurface) s =
      new Geom_CylindricalSurface(gp_Ax3(gp::Origin(), gp::DZ()), r);
  return Surface::fromFace(BRepBuilderAPI_MakeFace(s, 0, 2 * M_PI, z0, z1, Precision::Confusion()));
}

inline Surface torusFace(double R, double r) {
  return Surface::fromFace(scenarios::makeTorusFace(Vec3::Zero(), Vec3::UnitZ(), R, r));
}

inline Surface planeFace(double half, double height) {
  return Surface::fromFace(scenarios::makeSquarePlaneFace(half, height));
}

// z = x^2 + y^2 on [-1, 1]^2: x = 2u - 1 has Bernstein coefficients (-1, 0, 1), x^2 has (1, -1, 1).
inline Surface paraboloidFace() {
  TColgp_Array2OfPnt poles(1, 3, 1, 3);
  const double x[3] = {-1, 0, 1}, xx[3] = {1, -1, 1};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) poles(i + 1, j + 1) = gp_Pnt(x[i], x[j], xx[i] + xx[j]);
  Handle(Geom_BezierSurface) s = new Geom_BezierSurface(poles);
  return Surface::fromFace(BRepBuilderAPI_MakeFace(s, Precision::Confusion()));
}

}  // namespace tracer::tracetest
