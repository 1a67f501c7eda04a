// Scenarios with exact triple points, for the triple tests.
//
// ThreeSpheres: A (centre 0, r 1) and B (centre (1.2,0,0), r 1) are static and meet in the circle
// x = 0.6, radius rho = 0.8. C (r 0.5) translates in the plane x = 0.75 (h0 = 0.15 off the
// circle's plane) along a line through the circle's axis: its centre is
// (0.75, 0, 0) + (-1.6 + 2.4 t) (0, cos a, sin a). With d = |-1.6 + 2.4 t| the distance of C's
// centre from the axis, the sphere C meets the circle in 2 points iff
// (d - rho)^2 + h0^2 < r^2 < (d + rho)^2 + h0^2, so pair events are at d = rho +- sqrt(r^2 - h0^2):
// t = (1.6 - d) / 2.4 or (1.6 + d) / 2.4. In [0,1]: create, annihilate, create.
//
// ThreePlanes: static planes A (z = 0) and B, and a plane C translating by U: one triple point,
// the solution of a 3x3 linear system that is affine in t (a straight path).
#pragma once

#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepPrimAPI_MakeSphere.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <gp_Ax2.hxx>
#include <gp_Ax3.hxx>
#include <gp_Pln.hxx>

#include <Eigen/Dense>
#include <cmath>
#include <memory>
#include <vector>

#include "tracer/geometry/deforming_surface.h"

namespace tracer::triple_test {

inline TopoDS_Face sphereFace(const Vec3& centre, const Vec3& axis, double r) {
  const gp_Ax2 ax(gp_Pnt(centre.x(), centre.y(), centre.z()), gp_Dir(axis.x(), axis.y(), axis.z()));
  TopExp_Explorer it(BRepPrimAPI_MakeSphere(ax, r).Shape(), TopAbs_FACE);
  return TopoDS::Face(it.Current());
}

// A square face of half-width `half` centred at `centre` in the plane with normal `normal`.
inline TopoDS_Face planeFace(const Vec3& centre, const Vec3& normal, double half) {
  const gp_Pln pln(gp_Ax3(gp_Pnt(centre.x(), centre.y(), centre.z()), gp_Dir(normal.x(), normal.y(), normal.z())));
  return BRepBuilderAPI_MakeFace(pln, -half, half, -half, half).Face();
}

struct ThreeSpheres {
  static constexpr double rho = 0.8, h0 = 0.15, rC = 0.5, alpha = 0.5;
  Vec3 direction() const { return Vec3(0, std::cos(alpha), std::sin(alpha)); }
  Vec3 centreC(double t) const { return Vec3(0.75, 0, 0) + (-1.6 + 2.4 * t) * direction(); }
  std::shared_ptr<const DeformingSurface> a() const {
    return std::make_shared<DeformingSurface>(Surface::fromFace(sphereFace(Vec3(0, 0, 0), Vec3(0.1, 0.2, 1).normalized(), 1)),
                                              makeStaticField());
  }
  std::shared_ptr<const DeformingSurface> b() const {
    return std::make_shared<DeformingSurface>(
        Surface::fromFace(sphereFace(Vec3(1.2, 0, 0), Vec3(0, 0.3, 1).normalized(), 1)), makeStaticField());
  }
  std::shared_ptr<const DeformingSurface> c() const {
    return std::make_shared<DeformingSurface>(Surface::fromFace(sphereFace(centreC(0), Vec3(1, 0, 0), rC)),
                                              makeTranslationField(2.4 * direction()));
  }
  // The exact triple points at time t (0 or 2).
  std::vector<Vec3> points(double t) const {
    const Vec3 c = centreC(t);
    const double qy = c.y(), qz = c.z(), q = std::hypot(qy, qz);
    const double cosine = (h0 * h0 + rho * rho + q * q - rC * rC) / (2 * rho * q);
    if (std::abs(cosine) >= 1) return {};
    const double beta = std::atan2(qz, qy), phi = std::acos(cosine);
    return {Vec3(0.6, rho * std::cos(beta + phi), rho * std::sin(beta + phi)),
            Vec3(0.6, rho * std::cos(beta - phi), rho * std::sin(beta - phi))};
  }
  // The exact event times in [0, 1]: create, annihilate, create.
  static std::vector<double> eventTimes() {
    const double w = std::sqrt(rC * rC - h0 * h0);
    return {(1.6 - (rho + w)) / 2.4, (1.6 - (rho - w)) / 2.4, (1.6 + (rho - w)) / 2.4};
  }
};

struct ThreePlanes {
  Vec3 nA = Vec3(0, 0, 1), nB = Vec3(1, 0.3, 0.2).normalized(), nC = Vec3(0.2, 1, -0.3).normalized();
  Vec3 pA = Vec3(0, 0, 0), pB = Vec3(0.1, 0, 0), pC = Vec3(0, -0.5, 0);
  Vec3 U = Vec3(0.1, 1.0, 0.2);
  static constexpr double half = 4;
  std::shared_ptr<const DeformingSurface> a() const {
    return std::make_shared<DeformingSurface>(Surface::fromFace(planeFace(pA, nA, half)), makeStaticField());
  }
  std::shared_ptr<const DeformingSurface> b() const {
    return std::make_shared<DeformingSurface>(Surface::fromFace(planeFace(pB, nB, half)), makeStaticField());
  }
  std::shared_ptr<const DeformingSurface> c() const {
    return std::make_shared<DeformingSurface>(Surface::fromFace(planeFace(pC, nC, half)), makeTranslationField(U));
  }
  Vec3 point(double t) const {
    Eigen::Matrix3d M;
    M << nA.transpose(), nB.transpose(), nC.transpose();
    return M.partialPivLu().solve(Vec3(nA.dot(pA), nB.dot(pB), nC.dot(pC + t * U)));
  }
};

}  // namespace tracer::triple_test
