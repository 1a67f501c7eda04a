// Helices at a constant angle: on a cylinder the exact circular helix (parametric and
// implicit); on a sphere the curve stops where the discriminant vanishes.
#include "tracer/trace/helix.h"

#include <gtest/gtest.h>

#include <cmath>

#include "trace_test_faces.h"
#include "tracer/core/error.h"
#include "tracer/trace/gradient.h"

namespace tracer {
namespace {

// The exact helix on x^2 + y^2 = r^2 at angle phi to z from p0: after arc length s the height
// has grown by s cos(phi) and the polar angle by +-s sin(phi) / r.
void expectExactHelix(const TracedCurve& c, const Vec3& p0, double r, double phi, double length) {
  EXPECT_EQ(c.stop, StopReason::Length);
  EXPECT_NEAR(c.length, length, 1e-12);
  ASSERT_GT(c.points.size(), 10u);
  EXPECT_LT((c.points.front() - p0).norm(), 1e-12);
  double theta = 0, last = std::atan2(p0.y(), p0.x());
  const double handed = 1 / std::tan(phi) * r;
  int sign = 0;
  for (const Vec3& p : c.points) {
    EXPECT_NEAR(std::hypot(p.x(), p.y()), r, 1e-9);
    const double a = std::atan2(p.y(), p.x());
    theta += std::remainder(a - last, 2 * M_PI);
    last = a;
    if (sign == 0 && std::abs(theta) > 1e-3) sign = theta > 0 ? 1 : -1;
    EXPECT_NEAR(p.z() - p0.z(), sign * theta * handed, 1e-7 * length);
  }
  EXPECT_NEAR(c.points.back().z() - p0.z(), length * std::cos(phi), 1e-7 * length);
  EXPECT_NEAR(std::abs(theta), length * std::sin(phi) / r, 1e-7 * length / r);
}

TEST(TraceHelix, CylinderMatchesTheExactHelix) {
  const double r = 1.5, phi = M_PI / 3, length = 12;
  const Surface cyl = tracetest::cylinderFace(r, 0, 20);
  HelixOptions o;
  o.trace.maxLength = length;
  o.trace.bothDirections = false;
  const Vec2 start = closestPoint(cyl, Vec3(r, 0, 1)).uv;
  expectExactHelix(helix(cyl, start, Vec3::UnitZ(), phi, o), Vec3(r, 0, 1), r, phi, length);
  const auto icyl = makeImplicitCylinder(Vec3::Zero(), Vec3::UnitZ(), r);
  expectExactHelix(helix(icyl, Vec3(r, 0, 1), Vec3::UnitZ(), phi, o), Vec3(r, 0, 1), r, phi,
                   length);
  o.sign = -1;  // the other helix
  expectExactHelix(helix(icyl, Vec3(r, 0, 1), Vec3::UnitZ(), phi, o), Vec3(r, 0, 1), r, phi,
                   length);
}

TEST(TraceHelix, SphereStopsWhereNoHelixExists) {
  // On the unit sphere |D_t| = cos(latitude) for D = z: at 60 degrees to z (cos = 1/2) a helix
  // exists up to latitude 60 degrees (z = sqrt(3)/2), where the discriminant is zero.
  const Surface sphere = tracetest::sphereFace(Vec3::Zero(), 1.0);
  HelixOptions o;
  o.trace.bothDirections = false;
  const Vec2 start = closestPoint(sphere, Vec3(1, 0, 0)).uv;
  const TracedCurve c = helix(sphere, start, Vec3::UnitZ(), M_PI / 3, o);
  EXPECT_EQ(c.stop, StopReason::NoHelix);
  EXPECT_NEAR(c.points.back().z(), std::sqrt(3.0) / 2, 1e-7);
  for (const Vec3& p : c.points) EXPECT_NEAR(p.norm(), 1.0, 1e-9);
  const TracedCurve ci =
      helix(makeImplicitSphere(Vec3::Zero(), 1.0), Vec3(1, 0, 0), Vec3::UnitZ(), M_PI / 3, o);
  EXPECT_EQ(ci.stop, StopReason::NoHelix);
  EXPECT_NEAR(ci.points.back().z(), std::sqrt(3.0) / 2, 1e-7);
}

TEST(TraceHelix, BadInput) {
  const auto sphere = makeImplicitSphere(Vec3::Zero(), 1.0);
  const double lat = 1.2;  // above latitude 60 degrees: no helix at 60 degrees to z
  EXPECT_THROW(helix(sphere, Vec3(std::cos(lat), 0, std::sin(lat)), Vec3::UnitZ(), M_PI / 3),
               DegenerateGeometry);
  // The direction parallel to the normal at the start.
  EXPECT_THROW(helix(sphere, Vec3(0, 0, 1), Vec3::UnitZ(), M_PI / 4), DegenerateGeometry);
  EXPECT_THROW(helix(sphere, Vec3(2, 0, 0), Vec3::UnitZ(), M_PI / 3), InvalidInput);  // off
  EXPECT_THROW(helix(sphere, Vec3(1, 0, 0), Vec3::Zero(), M_PI / 3), InvalidInput);
  EXPECT_THROW(helix(sphere, Vec3(1, 0, 0), Vec3::UnitZ(), 4.0), InvalidInput);
}

}  // namespace
}  // namespace tracer
