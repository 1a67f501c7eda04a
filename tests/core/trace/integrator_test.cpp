// The integrator's behaviour across seams and poles, on 4D pair curves, and its guards.
#include <gtest/gtest.h>

#include <cmath>

#include "trace_test_faces.h"
#include "tracer/core/error.h"
#include "tracer/trace/intersection.h"
#include "tracer/trace/section.h"

namespace tracer {
namespace {

TEST(TraceIntegrator, SectionThroughBothPolesOfASphere) {
  // The plane x = 0 cuts the great circle through both poles, where the uv form is singular.
  const Surface sphere = tracetest::sphereFace(Vec3::Zero(), 1.0);
  // The curve jumps across each pole and closes.
  const auto curves = planeSection(sphere, Vec3::Zero(), Vec3(1, 0, 0.0));
  ASSERT_EQ(curves.size(), 1u);
  EXPECT_TRUE(curves[0].closed);
  for (const Vec3& p : curves[0].points) {
    EXPECT_NEAR(p.x(), 0, 1e-9);
    EXPECT_NEAR(p.norm(), 1, 1e-9);
  }
  // Each pole is approached to 1e-4 of the size and jumped across on planes normal to the
  // curve: chords that short are as long as the arcs to rounding.
  EXPECT_NEAR(curves[0].length, 2 * M_PI, 1e-8);
}

TEST(TraceIntegrator, PairCurveParametersLieOnBothSurfaces) {
  // Two coplanar tori whose core circles cross twice; the thinner tube pierces the thicker
  // one at each crossing: 4 loops. The pair curve's uv and uv_b give the same points.
  const Surface a = tracetest::torusFace(2.0, 0.7);
  const Surface b =
      Surface::fromFace(scenarios::makeTorusFace(Vec3(2.5, 0, 0), Vec3::UnitZ(), 2.0, 0.5));
  const auto curves = intersect(a, b);
  ASSERT_FALSE(curves.empty());
  const auto ia = makeImplicitTorus(Vec3::Zero(), Vec3::UnitZ(), 2.0, 0.7);
  const auto ib = makeImplicitTorus(Vec3(2.5, 0, 0), Vec3::UnitZ(), 2.0, 0.5);
  const auto implicitCurves = intersect(ia, ib);
  EXPECT_EQ(curves.size(), 4u);
  EXPECT_EQ(implicitCurves.size(), 4u);
  for (const TracedCurve& c : curves) {
    EXPECT_TRUE(c.closed);
    ASSERT_EQ(c.uvB.size(), c.points.size());
    for (size_t i = 0; i < c.points.size(); ++i) {
      EXPECT_LT((a.point(c.uv[i]) - c.points[i]).norm(), 1e-12);
      EXPECT_LT((b.point(c.uvB[i]) - c.points[i]).norm(), 1e-9);
      const Vec3 p = c.points[i], q = p - Vec3(2.5, 0, 0);
      EXPECT_NEAR(std::hypot(std::hypot(p.x(), p.y()) - 2.0, p.z()), 0.7, 1e-9);
      EXPECT_NEAR(std::hypot(std::hypot(q.x(), q.y()) - 2.0, q.z()), 0.5, 1e-9);
    }
  }
}

TEST(TraceIntegrator, StepGuard) {
  const Surface sphere = tracetest::sphereFace(Vec3::Zero(), 1.0);
  const auto full = planeSection(sphere, Vec3(0, 0, 0.2), Vec3::UnitZ());
  SectionOptions o;
  o.trace.maxSteps = 3;
  o.trace.bothDirections = false;
  const auto curves = planeSection(sphere, Vec3(0, 0, 0.2), Vec3::UnitZ(), o, full[0].uv[0]);
  ASSERT_EQ(curves.size(), 1u);
  EXPECT_EQ(curves[0].stop, StopReason::MaxSteps);
  EXPECT_FALSE(curves[0].closed);
  EXPECT_EQ(std::string(stopName(StopReason::NoHelix)), "no_helix");
}

}  // namespace
}  // namespace tracer
