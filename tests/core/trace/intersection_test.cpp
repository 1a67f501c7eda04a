// Surface-surface intersections by ODE in every representation pairing: cylinder/sphere and
// sphere/plane, each against the exact equations and against the other pairings.
#include "tracer/trace/intersection.h"

#include <gtest/gtest.h>

#include <cmath>

#include "trace_test_faces.h"
#include "tracer/core/error.h"
#include "tracer/trace/initial_points.h"

namespace tracer {
namespace {

// Cylinder x^2 + y^2 = 1 (z in [-2, 2]) and the sphere about (0.5, 0, 0) of radius 1.2: one
// closed curve, z^2 = 0.19 + cos(theta).
const Vec3 kCentre(0.5, 0, 0);
constexpr double kRadius = 1.2;

void expectOnCylinderAndSphere(const std::vector<TracedCurve>& curves) {
  ASSERT_EQ(curves.size(), 1u);
  EXPECT_TRUE(curves[0].closed);
  for (const Vec3& p : curves[0].points) {
    EXPECT_NEAR(std::hypot(p.x(), p.y()), 1.0, 1e-9);
    EXPECT_NEAR((p - kCentre).norm(), kRadius, 1e-9);
  }
}

TEST(TraceIntersection, CylinderSphereInEveryPairing) {
  const Surface cyl = tracetest::cylinderFace(1.0, -2, 2);
  const Surface sph = tracetest::sphereFace(kCentre, kRadius);
  const auto icyl = makeImplicitCylinder(Vec3::Zero(), Vec3::UnitZ(), 1.0);
  const auto isph = makeImplicitSphere(kCentre, kRadius);
  const std::vector<std::vector<TracedCurve>> all = {intersect(icyl, isph), intersect(cyl, isph),
                                                     intersect(sph, icyl), intersect(cyl, sph),
                                                     intersect(sph, cyl)};
  for (const auto& curves : all) expectOnCylinderAndSphere(curves);
  // The same curve: the same length in every pairing, and every point of one on the others.
  const double length = all[0][0].length;
  for (const auto& curves : all) EXPECT_NEAR(curves[0].length, length, 1e-7 * length);
  // Exact length by quadrature of z^2 = 0.19 + cos t over the half |t| < acos(-0.19), in
  // the regular parameter z: a point (cos t, sin t, z) with cos t = z^2 - 0.19 moves by
  // sqrt(1 + (dt/dz)^2) dz, dt/dz = 2z / sin t.
  double exact = 0;
  const int n = 200000;
  const double zmax = std::sqrt(1.19);
  for (int i = 0; i < n; ++i) {
    // Midpoint rule in z = zmax sin(w) to soften the end where sin t -> 0 is regular anyway.
    const double w0 = -M_PI / 2 + M_PI * i / n, w1 = -M_PI / 2 + M_PI * (i + 1) / n;
    const double w = 0.5 * (w0 + w1), z = zmax * std::sin(w), dz = zmax * std::cos(w) * (w1 - w0);
    const double c = z * z - 0.19, s = std::sqrt(std::max(0.0, 1 - c * c));
    exact += std::sqrt(1 + std::pow(2 * z / s, 2)) * dz;
  }
  exact *= 2;  // both halves t > 0 and t < 0
  EXPECT_NEAR(length, exact, 1e-6 * exact);
}

TEST(TraceIntersection, SpherePlaneInEveryPairing) {
  const Surface sph = tracetest::sphereFace(Vec3::Zero(), 1.0);
  const Surface pln = tracetest::planeFace(2.0, 0.3);
  const auto isph = makeImplicitSphere(Vec3::Zero(), 1.0);
  const auto ipln = makeImplicitPlane(Vec3(0, 0, 0.3), Vec3::UnitZ());
  const double radius = std::sqrt(1 - 0.09);
  for (const auto& curves : {intersect(isph, ipln), intersect(sph, ipln), intersect(pln, isph),
                             intersect(sph, pln), intersect(pln, sph)}) {
    ASSERT_EQ(curves.size(), 1u);
    EXPECT_TRUE(curves[0].closed);
    for (const Vec3& p : curves[0].points) {
      EXPECT_NEAR(p.z(), 0.3, 1e-9);
      EXPECT_NEAR(p.norm(), 1.0, 1e-9);
    }
    EXPECT_NEAR(curves[0].length, 2 * M_PI * radius, 1e-7 * radius);
  }
}

TEST(TraceIntersection, FromStartsByGradientFlow) {
  const Surface cyl = tracetest::cylinderFace(1.0, -2, 2);
  const Surface sph = tracetest::sphereFace(kCentre, kRadius);
  const auto icyl = makeImplicitCylinder(Vec3::Zero(), Vec3::UnitZ(), 1.0);
  const auto isph = makeImplicitSphere(kCentre, kRadius);
  IntersectionStart start;
  start.point = Vec3(1.3, 0.4, 0.9);  // near the curve, on neither surface
  expectOnCylinderAndSphere(intersect(icyl, isph, {}, start));
  expectOnCylinderAndSphere(intersect(cyl, isph, {}, start));
  expectOnCylinderAndSphere(intersect(cyl, sph, {}, start));
  // The initial points themselves.
  const Vec3 p = implicitInitialPoint(*icyl, *isph, Vec3(1.3, 0.4, 0.9));
  EXPECT_NEAR(std::hypot(p.x(), p.y()), 1.0, 1e-10);
  EXPECT_NEAR((p - kCentre).norm(), kRadius, 1e-10);
  VecX x(4);
  x << cyl.box().u0 + 0.1, 0.5, sph.box().u0 + 0.2, 0.3;
  const VecX y = pairInitialPoint(cyl, sph, x);
  EXPECT_LT((cyl.point(y.head<2>()) - sph.point(y.tail<2>())).norm(), 1e-10);
  EXPECT_NEAR((cyl.point(y.head<2>()) - kCentre).norm(), kRadius, 1e-10);
}

TEST(TraceIntersection, NoSolution) {
  const auto a = makeImplicitSphere(Vec3::Zero(), 1.0);
  const auto b = makeImplicitSphere(Vec3(5, 0, 0), 1.0);
  EXPECT_TRUE(intersect(a, b).empty());
  IntersectionStart start;
  start.point = Vec3(2.5, 0, 0);
  EXPECT_THROW(intersect(a, b, {}, start), NotConverged);
  const Surface sa = tracetest::sphereFace(Vec3::Zero(), 1.0);
  const Surface sb = tracetest::sphereFace(Vec3(5, 0, 0), 1.0);
  EXPECT_TRUE(intersect(sa, sb).empty());
  EXPECT_THROW(intersect(sa, sb, {}, start), NotConverged);
  EXPECT_THROW(intersect(makeImplicitPlane(Vec3::Zero(), Vec3::UnitZ()),
                         makeImplicitPlane(Vec3::Zero(), Vec3::UnitX())),
               InvalidInput);  // unbounded, no box
}

}  // namespace
}  // namespace tracer
