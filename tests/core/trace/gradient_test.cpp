// Gradient curves (steepest descent of height) and the closest point by gradient flow against
// the analytic answer and GeomAPI_ProjectPointOnSurf.
#include "tracer/trace/gradient.h"

#include <gtest/gtest.h>

#include <GeomAPI_ProjectPointOnSurf.hxx>
#include <cmath>
#include <random>

#include "trace_test_faces.h"
#include "tracer/core/error.h"

namespace tracer {
namespace {

// The torus R = 2, r = 0.7 about z: the nearest point to q is on the ray from the nearest
// point of the core circle through q.
Vec3 torusClosest(const Vec3& q, double R, double r) {
  const Vec3 c = R * Vec3(q.x(), q.y(), 0).normalized();
  return c + r * (q - c).normalized();
}

TEST(TraceClosestPoint, TorusMatchesTheAnalyticPoint) {
  const double R = 2.0, r = 0.7;
  const Surface torus = tracetest::torusFace(R, r);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-3.5, 3.5);
  int n = 0;
  while (n < 40) {
    const Vec3 q(u(rng), u(rng), u(rng));
    if (std::hypot(q.x(), q.y()) < 0.3) continue;  // near the axis the answer is a whole circle
    const Vec3 exact = torusClosest(q, R, r);
    const ClosestPoint cp = closestPoint(torus, q);
    EXPECT_LT((cp.point - exact).norm(), 1e-9) << q.transpose();
    EXPECT_NEAR(cp.distance, (exact - q).norm(), 1e-9);
    GeomAPI_ProjectPointOnSurf occt(gp_Pnt(q.x(), q.y(), q.z()), torus.bspline());
    ASSERT_GT(occt.NbPoints(), 0);
    EXPECT_LE(cp.distance, occt.LowerDistance() + 1e-9);
    ++n;
  }
}

TEST(TraceClosestPoint, OnTheBoundaryOfAFace) {
  const Surface plane = tracetest::planeFace(1.0, 0.0);  // [-1, 1]^2
  const ClosestPoint cp = closestPoint(plane, Vec3(3, 0.5, 2));
  EXPECT_TRUE(cp.onBoundary);
  EXPECT_LT((cp.point - Vec3(1, 0.5, 0)).norm(), 1e-10);
  EXPECT_THROW(closestPoint(plane, Vec3(NAN, 0, 0)), InvalidInput);
}

TEST(TraceGradient, SteepestDescentOnASphereFollowsTheMeridian) {
  const Surface sphere = tracetest::sphereFace(Vec3::Zero(), 1.0);
  const double lon = 0.7, lat = 0.5;
  const Vec3 p0(std::cos(lat) * std::cos(lon), std::cos(lat) * std::sin(lon), std::sin(lat));
  TraceOptions downhill;
  downhill.bothDirections = false;
  const TracedCurve c =
      gradientCurve(sphere, Vec3(0, 0, -1), closestPoint(sphere, p0).uv, downhill);
  ASSERT_GT(c.points.size(), 5u);
  for (const Vec3& p : c.points) {
    EXPECT_NEAR(p.norm(), 1.0, 1e-9);
    // In the meridian plane of longitude lon.
    EXPECT_NEAR(p.dot(Vec3(-std::sin(lon), std::cos(lon), 0)), 0.0, 1e-7);
  }
  EXPECT_LT(c.points.back().z(), -0.999);  // down to the south pole
  EXPECT_TRUE(c.stop == StopReason::Stationary || c.stop == StopReason::Singular);
}

TEST(TraceGradient, WaterDropOnAParaboloidRunsToTheBottom) {
  const Surface bowl = tracetest::paraboloidFace();
  const Vec3 p0(0.6, -0.3, 0.45);
  // Two-sided: uphill to the face's boundary, downhill to the bottom.
  const TracedCurve c = gradientCurve(bowl, Vec3(0, 0, -1), closestPoint(bowl, p0).uv);
  EXPECT_EQ(c.startStop, StopReason::Boundary);
  EXPECT_EQ(c.stop, StopReason::Stationary);
  for (const Vec3& p : c.points) EXPECT_NEAR(p.x() * -0.3 - p.y() * 0.6, 0.0, 1e-8);  // radial
  EXPECT_LT(c.points.back().norm(), 1e-5);
}

TEST(TraceGradient, DirectionAlongTheNormal) {
  const Surface plane = tracetest::planeFace(1.0, 0.0);
  EXPECT_THROW(gradientCurve(plane, Vec3(0, 0, -1), Vec2(0.5, 0.5)), DegenerateGeometry);
  EXPECT_THROW(gradientCurve(plane, Vec3::Zero(), Vec2(0.5, 0.5)), InvalidInput);
}

}  // namespace
}  // namespace tracer
