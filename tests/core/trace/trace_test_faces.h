// Faces with known answers for the trace tests: full sphere, finite cylinder, torus, square
// plane and the paraboloid z = x^2 + y^2 as an exact degree-2 patch.
#pragma once

#include <BRepBuilderAPI_MakeFace.hxx>
#include <Geom_CylindricalSurface.hxx>
#include <Geom_SphericalSurface.hxx>
#include <Precision.hxx>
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

// z = x^2 + y^2 on [-1, 1]^2 (scenarios::makeParaboloidFace).
inline Surface paraboloidFace() { return Surface::fromFace(scenarios::makeParaboloidFace()); }

}  // namespace tracer::tracetest
