// Silhouettes against known circles: a sphere from a viewpoint and along a direction
// (parametric and implicit), and the paraboloid z = x^2 + y^2 from a point on its axis.
#include "tracer/trace/silhouette.h"

#include <gtest/gtest.h>

#include <cmath>

#include "trace_test_faces.h"
#include "tracer/core/error.h"

namespace tracer {
namespace {

// From Q outside the unit sphere the contour is where (p - Q) . p = 0, i.e. p . Q = 1: a circle
// of radius sqrt(1 - 1/|Q|^2).
void expectCentralSphereContour(const std::vector<TracedCurve>& curves, const Vec3& q) {
  ASSERT_EQ(curves.size(), 1u);
  EXPECT_TRUE(curves[0].closed);
  const double radius = std::sqrt(1 - 1 / q.squaredNorm());
  for (const Vec3& p : curves[0].points) {
    EXPECT_NEAR(p.norm(), 1.0, 1e-9);
    EXPECT_NEAR(p.dot(q), 1.0, 1e-8);
  }
  EXPECT_NEAR(curves[0].length, 2 * M_PI * radius, 1e-7 * radius);
}

TEST(TraceSilhouette, SphereFromAViewpoint) {
  const Vec3 q(3, 1, 2);
  View view;
  view.eye = q;
  expectCentralSphereContour(silhouette(tracetest::sphereFace(Vec3::Zero(), 1.0), view), q);
  expectCentralSphereContour(silhouette(makeImplicitSphere(Vec3::Zero(), 1.0), view), q);
}

TEST(TraceSilhouette, SphereAlongADirection) {
  const Vec3 d = Vec3(1, 1, 1).normalized();
  View view;
  view.direction = d;
  for (const auto& curves : {silhouette(tracetest::sphereFace(Vec3::Zero(), 1.0), view),
                             silhouette(makeImplicitSphere(Vec3::Zero(), 1.0), view)}) {
    ASSERT_EQ(curves.size(), 1u);
    EXPECT_TRUE(curves[0].closed);
    for (const Vec3& p : curves[0].points) {
      EXPECT_NEAR(p.norm(), 1.0, 1e-9);
      EXPECT_NEAR(p.dot(d), 0.0, 1e-9);
    }
    EXPECT_NEAR(curves[0].length, 2 * M_PI, 1e-7);
  }
}

TEST(TraceSilhouette, ParaboloidFromItsAxis) {
  // From Q = (0, 0, -1/4): (p - Q) . (-2x, -2y, 1) = 0 gives x^2 + y^2 = 1/4, z = 1/4.
  View view;
  view.eye = Vec3(0, 0, -0.25);
  const auto curves = silhouette(tracetest::paraboloidFace(), view);
  ASSERT_EQ(curves.size(), 1u);
  EXPECT_TRUE(curves[0].closed);
  for (const Vec3& p : curves[0].points) {
    EXPECT_NEAR(p.z(), 0.25, 1e-9);
    EXPECT_NEAR(std::hypot(p.x(), p.y()), 0.5, 1e-9);
  }
  EXPECT_NEAR(curves[0].length, M_PI, 1e-7);
}

TEST(TraceSilhouette, TorusAlongItsAxisHasTwoComponents) {
  // Viewed along its axis a torus shows its outer and inner equators (radii R + r, R - r).
  View view;
  view.direction = Vec3::UnitZ();
  const auto curves = silhouette(tracetest::torusFace(2.0, 0.7), view);
  ASSERT_EQ(curves.size(), 2u);
  for (const TracedCurve& c : curves) {
    EXPECT_TRUE(c.closed);
    const double rho = std::hypot(c.points[0].x(), c.points[0].y());
    const double expected = rho > 2 ? 2.7 : 1.3;
    for (const Vec3& p : c.points) {
      EXPECT_NEAR(p.z(), 0.0, 1e-9);
      EXPECT_NEAR(std::hypot(p.x(), p.y()), expected, 1e-9);
    }
  }
}

TEST(TraceSilhouette, BadInput) {
  View none;
  EXPECT_THROW(silhouette(makeImplicitSphere(Vec3::Zero(), 1.0), none), InvalidInput);
  View both;
  both.eye = Vec3(3, 0, 0);
  both.direction = Vec3(1, 0, 0);
  EXPECT_THROW(silhouette(makeImplicitSphere(Vec3::Zero(), 1.0), both), InvalidInput);
  View zero;
  zero.direction = Vec3::Zero();
  EXPECT_THROW(silhouette(tracetest::sphereFace(Vec3::Zero(), 1.0), zero), InvalidInput);
}

}  // namespace
}  // namespace tracer
