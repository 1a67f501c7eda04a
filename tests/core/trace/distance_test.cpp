// Curves at a distance: geodesic and normal-section parallels on a sphere lie on the small
// circle; iso-distance curves around a pole; geodesics themselves.
#include <gtest/gtest.h>

#include <cmath>

#include "trace_test_faces.h"
#include "tracer/core/error.h"
#include "tracer/trace/geodesic.h"
#include "tracer/trace/gradient.h"
#include "tracer/trace/parallel.h"

namespace tracer {
namespace {

// uv of points of the latitude circle at `lat` on the unit sphere, eastward.
std::vector<Vec2> latitudeCircle(const Surface& sphere, double lat, int n, double span) {
  std::vector<Vec2> uv;
  for (int i = 0; i < n; ++i) {
    const double t = span * i / (n - 1);
    uv.push_back(closestPoint(sphere, Vec3(std::cos(lat) * std::cos(t), std::cos(lat) * std::sin(t),
                                           std::sin(lat)))
                     .uv);
  }
  return uv;
}

TEST(TraceDistance, GeodesicParallelOnASphereIsItsSmallCircle) {
  const Surface sphere = tracetest::sphereFace(Vec3::Zero(), 1.0);
  const double lat = 0.3, L = 0.25;
  // The whole circle, closed (first point = last): central differences are exact tangents.
  const auto base = latitudeCircle(sphere, lat, 41, 2 * M_PI);
  for (DistanceMethod method : {DistanceMethod::Geodesic, DistanceMethod::NormalSection}) {
    DistanceOptions o;
    o.method = method;
    const TracedCurve c = parallelCurve(sphere, base, L, o);
    ASSERT_EQ(c.points.size(), base.size());
    // Eastward base, normal outward: N x T points north, so the parallel is at lat + L
    // (for normal sections too: on a sphere they are great circles, i.e. geodesics).
    for (const Vec3& p : c.points) {
      EXPECT_NEAR(p.norm(), 1.0, 1e-9);
      EXPECT_NEAR(std::asin(p.z()), lat + L, 1e-7);
    }
    EXPECT_TRUE(c.closed);
    const TracedCurve south = parallelCurve(sphere, base, -L, o);
    for (const Vec3& p : south.points) EXPECT_NEAR(std::asin(p.z()), lat - L, 1e-7);
    // An open arc: second-order tangents at its ends.
    const TracedCurve arc = parallelCurve(sphere, latitudeCircle(sphere, lat, 200, 2.0), L, o);
    for (const Vec3& p : arc.points) EXPECT_NEAR(std::asin(p.z()), lat + L, 1e-6);
  }
}

TEST(TraceDistance, IsoDistanceCurveAroundAPole) {
  const Surface sphere = tracetest::sphereFace(Vec3::Zero(), 1.0);
  const Vec3 pole = Vec3(1, 1, 0.5).normalized();
  const Vec2 poleUv = closestPoint(sphere, pole).uv;
  const double L = 0.6;
  for (DistanceMethod method : {DistanceMethod::Geodesic, DistanceMethod::NormalSection}) {
    DistanceOptions o;
    o.method = method;
    o.samples = 48;
    const TracedCurve c = isoDistanceCurve(sphere, poleUv, L, o);
    EXPECT_TRUE(c.closed);
    ASSERT_EQ(c.points.size(), 49u);
    // Geodesic distance L on the unit sphere: p . pole = cos L.
    for (const Vec3& p : c.points)
      EXPECT_NEAR(std::acos(std::clamp(p.dot(pole), -1.0, 1.0)), L, 1e-7);
  }
}

TEST(TraceDistance, GeodesicOnACylinderIsAHelixOrLine) {
  // Unrolled, a cylinder's geodesics are straight: from (1, 0, 0) at angle a to the axis the
  // height grows by s cos(a) and the angle by s sin(a).
  const Surface cyl = tracetest::cylinderFace(1.0, -5, 5);
  const Vec2 uv = closestPoint(cyl, Vec3(1, 0, 0)).uv;
  const double a = 0.7, s = 4.0;
  const TracedCurve c = geodesic(cyl, uv, Vec3(0, std::sin(a), std::cos(a)), s);
  EXPECT_EQ(c.stop, StopReason::Length);
  const Vec3 end = c.points.back();
  EXPECT_NEAR(end.z(), s * std::cos(a), 1e-7);
  EXPECT_NEAR(std::remainder(std::atan2(end.y(), end.x()) - s * std::sin(a), 2 * M_PI), 0, 1e-7);
}

TEST(TraceDistance, BadInput) {
  const Surface sphere = tracetest::sphereFace(Vec3::Zero(), 1.0);
  const Vec2 uv = closestPoint(sphere, Vec3(1, 0, 0)).uv;
  EXPECT_THROW(parallelCurve(sphere, {uv}, 0.1), InvalidInput);
  EXPECT_THROW(parallelCurve(sphere, {uv, uv}, 0.0), InvalidInput);
  EXPECT_THROW(isoDistanceCurve(sphere, uv, -1.0), InvalidInput);
  EXPECT_THROW(geodesic(sphere, uv, Vec3(1, 0, 0), 1.0), DegenerateGeometry);  // along the normal
}

}  // namespace
}  // namespace tracer
