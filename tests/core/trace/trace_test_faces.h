// Faces with known answers for the trace tests: full sphere, finite cylinder, torus, square
// plane and the paraboloid z = x^2 + y^2 as an exact degree-2 patch.
#pragma once

#include <BRepBuilderAPI_MakeFace.hxx>
#include <Geom_BSplineSurface.hxx>
#include <Geom_CylindricalSurface.hxx>
#include <Geom_SphericalSurface.hxx>
#include <Precision.hxx>
#include <TColStd_Array1OfInteger.hxx>
#include <TColStd_Array1OfReal.hxx>
#include <TColStd_Array2OfReal.hxx>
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

// The lateral face of a cone about the z axis, height h, base radius r, apex included, as a
// clamped (not periodic) rational B-spline surface of revolution: u runs around the axis over
// three 120-degree quadratic arcs (7 poles, knots 0, 1, 2, 3 with end multiplicity 3), v along
// the generatrix from the apex (v = 0) to the base circle (v = 1), linear. The apex is at
// z = h (base at z = 0) when apexTop, else at the origin (base at z = h). Its first and last
// pole rows coincide: the surface closes on itself in u although the B-spline is not periodic.
inline TopoDS_Face clampedConeFace(double h, double r, bool apexTop) {
  TColgp_Array2OfPnt poles(1, 7, 1, 2);
  TColStd_Array2OfReal weights(1, 7, 1, 2);
  const double za = apexTop ? h : 0, zb = apexTop ? 0 : h;
  for (int i = 0; i < 7; ++i) {
    const double a = i * M_PI / 3, rho = (i % 2) ? 2 * r : r;  // odd poles at r / cos(60)
    poles(i + 1, 1) = gp_Pnt(0, 0, za);
    poles(i + 1, 2) = gp_Pnt(rho * std::cos(a), rho * std::sin(a), zb);
    weights(i + 1, 1) = weights(i + 1, 2) = (i % 2) ? 0.5 : 1.0;
  }
  TColStd_Array1OfReal uk(1, 4), vk(1, 2);
  TColStd_Array1OfInteger um(1, 4), vm(1, 2);
  for (int i = 0; i < 4; ++i) {
    uk(i + 1) = i;
    um(i + 1) = (i == 0 || i == 3) ? 3 : 2;
  }
  vk(1) = 0;
  vk(2) = 1;
  vm(1) = vm(2) = 2;
  Handle(Geom_BSplineSurface) s = new Geom_BSplineSurface(poles, weights, uk, vk, um, vm, 2, 1);
  return BRepBuilderAPI_MakeFace(s, Precision::Confusion());
}

// A sphere face whose polar axis is `axis` (its poles at c +- r axis / |axis|).
inline Surface sphereFace(const Vec3& c, double r, const Vec3& axis) {
  Handle(Geom_SphericalSurface) s = new Geom_SphericalSurface(
      gp_Ax3(gp_Pnt(c.x(), c.y(), c.z()), gp_Dir(axis.x(), axis.y(), axis.z())), r);
  return Surface::fromFace(
      BRepBuilderAPI_MakeFace(s, 0, 2 * M_PI, -M_PI / 2, M_PI / 2, Precision::Confusion()));
}

// z = x^2 + y^2 on [-1, 1]^2 (scenarios::makeParaboloidFace).
inline Surface paraboloidFace() { return Surface::fromFace(scenarios::makeParaboloidFace()); }

}  // namespace tracer::tracetest
