// Plane sections against exact answers: sphere circles, torus component counts, Villarceau
// circles, closing and boundary ends, uv arc length, bad input.
#include "tracer/trace/section.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "trace_test_faces.h"
#include "tracer/core/error.h"

namespace tracer {
namespace {

using tracetest::planeFace;
using tracetest::sphereFace;
using tracetest::torusFace;

TEST(TraceSection, SphereByPlaneIsTheKnownCircle) {
  const Surface sphere = sphereFace(Vec3(1, 2, 3), 2.0);
  const double h = 0.7;  // plane z = 3 + h: circle radius sqrt(4 - h^2) about (1, 2, 3 + h)
  const auto curves = planeSection(sphere, Vec3(0, 0, 3 + h), Vec3(0, 0, 1));
  ASSERT_EQ(curves.size(), 1u);
  const TracedCurve& c = curves[0];
  EXPECT_TRUE(c.closed);
  EXPECT_EQ(c.stop, StopReason::Closed);
  EXPECT_EQ((c.points.front() - c.points.back()).norm(), 0.0);
  const double radius = std::sqrt(4 - h * h);
  for (const Vec3& p : c.points) {
    EXPECT_NEAR(p.z(), 3 + h, 1e-7 * radius);
    EXPECT_NEAR((p - Vec3(1, 2, 3 + h)).norm(), radius, 1e-7 * radius);
  }
  EXPECT_NEAR(c.length, 2 * M_PI * radius, 1e-7 * radius);
  ASSERT_EQ(c.uv.size(), c.points.size());
  EXPECT_LT((sphere.point(c.uv[5]) - c.points[5]).norm(), 1e-12);
}

TEST(TraceSection, ImplicitSphereByPlaneIsTheKnownCircle) {
  const auto sphere = makeImplicitSphere(Vec3(1, 2, 3), 2.0);
  const auto curves = planeSection(sphere, Vec3(0, 0, 2.5), Vec3(0.0, 0.0, -3.0));
  ASSERT_EQ(curves.size(), 1u);
  const double radius = std::sqrt(4 - 0.25);
  EXPECT_TRUE(curves[0].closed);
  for (const Vec3& p : curves[0].points) {
    EXPECT_NEAR(p.z(), 2.5, 1e-7 * radius);
    EXPECT_NEAR((p - Vec3(1, 2, 2.5)).norm(), radius, 1e-7 * radius);
  }
  EXPECT_NEAR(curves[0].length, 2 * M_PI * radius, 1e-7 * radius);
}

TEST(TraceSection, ArcLengthInTheUvPlane) {
  const Surface sphere = sphereFace(Vec3::Zero(), 1.0);
  SectionOptions o;
  o.uvArcLength = true;
  const auto curves = planeSection(sphere, Vec3(0, 0, 0.4), Vec3(0, 0, 1), o);
  ASSERT_EQ(curves.size(), 1u);
  EXPECT_TRUE(curves[0].closed);
  const double radius = std::sqrt(1 - 0.16);
  for (const Vec3& p : curves[0].points) EXPECT_NEAR(p.norm(), 1.0, 1e-9);
  for (const Vec3& p : curves[0].points) EXPECT_NEAR(p.z(), 0.4, 1e-9);
  // The 3D length comes by quadrature of the dense output.
  EXPECT_NEAR(curves[0].length, 2 * M_PI * radius, 1e-7 * radius);
}

// Torus R = 2, r = 0.7, axis z: z = c (|c| < r) and x = c (|c| < R - r) cut 2 loops,
// x = c with R - r < |c| < R + r one, |c| > R + r none.
struct TorusCut {
  Vec3 normal;
  double offset;
  size_t components;
};

class TraceSectionTorus : public ::testing::TestWithParam<TorusCut> {};

TEST_P(TraceSectionTorus, ComponentCount) {
  const TorusCut cut = GetParam();
  const Surface torus = torusFace(2.0, 0.7);
  const auto curves = planeSection(torus, cut.offset * cut.normal, cut.normal);
  EXPECT_EQ(curves.size(), cut.components);
  const auto implicitTorus = makeImplicitTorus(Vec3::Zero(), Vec3::UnitZ(), 2.0, 0.7);
  const auto implicitCurves = planeSection(implicitTorus, cut.offset * cut.normal, cut.normal);
  EXPECT_EQ(implicitCurves.size(), cut.components);
  for (const auto* set : {&curves, &implicitCurves})
    for (const TracedCurve& c : *set) {
      EXPECT_TRUE(c.closed);
      for (const Vec3& p : c.points) {
        EXPECT_NEAR(p.dot(cut.normal), cut.offset, 1e-9);
        const double core = std::hypot(std::hypot(p.x(), p.y()) - 2.0, p.z());
        EXPECT_NEAR(core, 0.7, 1e-8);
      }
    }
}

INSTANTIATE_TEST_SUITE_P(
    Cuts, TraceSectionTorus,
    ::testing::Values(TorusCut{Vec3::UnitZ(), 0.0, 2}, TorusCut{Vec3::UnitZ(), 0.3, 2},
                      TorusCut{Vec3::UnitX(), 0.0, 2}, TorusCut{Vec3::UnitX(), 0.5, 2},
                      TorusCut{Vec3::UnitX(), 1.8, 1}, TorusCut{Vec3::UnitX(), 2.9, 0}),
    // Readable names: the plane's normal axis, its offset in tenths, the expected count, e.g.
    // "NormalX_Offset18_1Curves".
    [](const ::testing::TestParamInfo<TorusCut>& info) {
      const TorusCut& c = info.param;
      const char* axis = c.normal.x() != 0 ? "X" : c.normal.y() != 0 ? "Y" : "Z";
      return std::string("Normal") + axis + "_Offset" + std::to_string(std::lround(10 * c.offset)) + "_" +
             std::to_string(c.components) + "Curves";
    });

TEST(TraceSection, VillarceauCircles) {
  const double R = 2.0, r = 0.7, a = std::asin(r / R);
  // The bitangent plane z = x tan(a) through the centre: two circles of radius R about (0, +-r, 0).
  const Vec3 n(-std::sin(a), 0, std::cos(a));
  const Vec3 c1(0, r, 0), c2(0, -r, 0);
  auto check = [&](const std::vector<TracedCurve>& curves) {
    ASSERT_EQ(curves.size(), 2u);
    int onFirst[2] = {0, 0};
    for (int k = 0; k < 2; ++k) {
      EXPECT_TRUE(curves[k].closed);
      for (const Vec3& p : curves[k].points) {
        EXPECT_NEAR(p.dot(n), 0, 1e-9);
        const double e1 = std::abs((p - c1).norm() - R), e2 = std::abs((p - c2).norm() - R);
        EXPECT_LT(std::min(e1, e2), 1e-7 * R);
        onFirst[k] += e1 < e2;
      }
      EXPECT_NEAR(curves[k].length, 2 * M_PI * R, 1e-6 * R);
    }
    // One circle each.
    EXPECT_TRUE((onFirst[0] > 0.8 * curves[0].points.size()) !=
                (onFirst[1] > 0.8 * curves[1].points.size()));
  };
  check(planeSection(torusFace(R, r), Vec3::Zero(), n));
  check(planeSection(makeImplicitTorus(Vec3::Zero(), Vec3::UnitZ(), R, r), Vec3::Zero(), n));
}

TEST(TraceSection, OpenCurveEndsExactlyOnTheBoundary) {
  const Surface plane = planeFace(4.0, 0.0);  // [-4, 4]^2 at z = 0
  const auto curves = planeSection(plane, Vec3(1, 0, 0), Vec3(1, 0.2, 0));
  ASSERT_EQ(curves.size(), 1u);
  const TracedCurve& c = curves[0];
  EXPECT_FALSE(c.closed);
  EXPECT_EQ(c.stop, StopReason::Boundary);
  EXPECT_EQ(c.startStop, StopReason::Boundary);
  // x + 0.2 y = 1 meets y = +-4 at x = 1 -+ 0.8.
  const Vec3 a = c.points.front(), b = c.points.back();
  EXPECT_NEAR(std::abs(a.y()), 4.0, 1e-12);
  EXPECT_NEAR(std::abs(b.y()), 4.0, 1e-12);
  EXPECT_NEAR(a.x() + 0.2 * a.y(), 1.0, 1e-12);
  EXPECT_NEAR(b.x() + 0.2 * b.y(), 1.0, 1e-12);
  EXPECT_NEAR(c.length, 8 * std::sqrt(1 + 0.04), 1e-9);
  const ParamBox& box = plane.box();
  for (const Vec2& uv : {c.uv.front(), c.uv.back()}) {
    const double d = std::min({std::abs(uv.x() - box.u0), std::abs(uv.x() - box.u1),
                               std::abs(uv.y() - box.v0), std::abs(uv.y() - box.v1)});
    EXPECT_EQ(d, 0.0);
  }
}

TEST(TraceSection, FromAStartAndUserStop) {
  const Surface sphere = sphereFace(Vec3::Zero(), 1.0);
  SectionOptions o;
  o.trace.stop = [](const Vec3& p) { return p.y(); };  // stop where y = 0 (half the circle)
  o.trace.bothDirections = false;
  // The start: the point (0, -1, 0)'s parameters, on the plane z = 0.
  const auto all = planeSection(sphere, Vec3::Zero(), Vec3::UnitZ());
  ASSERT_EQ(all.size(), 1u);
  size_t far = 0;  // the point of largest |y|
  for (size_t i = 0; i < all[0].points.size(); ++i)
    if (std::abs(all[0].points[i].y()) > std::abs(all[0].points[far].y())) far = i;
  const Vec2 start = all[0].uv[far];
  const auto curves = planeSection(sphere, Vec3::Zero(), Vec3::UnitZ(), o, start);
  ASSERT_EQ(curves.size(), 1u);
  EXPECT_EQ(curves[0].stop, StopReason::Event);
  EXPECT_NEAR(curves[0].points.back().y(), 0.0, 1e-10);
  EXPECT_NEAR(std::abs(curves[0].points.back().x()), 1.0, 1e-9);
}

TEST(TraceSection, LengthStop) {
  const Surface sphere = sphereFace(Vec3::Zero(), 1.0);
  SectionOptions o;
  o.trace.maxLength = 1.25;
  o.trace.bothDirections = false;
  const auto all = planeSection(sphere, Vec3::Zero(), Vec3::UnitZ());
  const auto curves = planeSection(sphere, Vec3::Zero(), Vec3::UnitZ(), o, all[0].uv[0]);
  ASSERT_EQ(curves.size(), 1u);
  EXPECT_EQ(curves[0].stop, StopReason::Length);
  EXPECT_NEAR(curves[0].length, 1.25, 1e-12);
  // On the unit circle the chord between the ends of an arc of length 1.25 is 2 sin(0.625).
  EXPECT_NEAR((curves[0].points.back() - curves[0].points.front()).norm(), 2 * std::sin(0.625),
              1e-8);
}

TEST(TraceSection, BadInput) {
  const Surface sphere = sphereFace(Vec3::Zero(), 1.0);
  EXPECT_THROW(planeSection(sphere, Vec3::Zero(), Vec3::Zero()), InvalidInput);
  EXPECT_THROW(planeSection(sphere, Vec3(NAN, 0, 0), Vec3::UnitZ()), InvalidInput);
  // A start far from the plane z = 0.9 (the plane hits only a small cap).
  const auto all = planeSection(sphere, Vec3::Zero(), Vec3::UnitZ());
  EXPECT_THROW(planeSection(sphere, Vec3(0, 0, 0.9), Vec3::UnitZ(), {}, all[0].uv[0]),
               InvalidInput);
  const auto implicitSphere = makeImplicitSphere(Vec3::Zero(), 1.0);
  EXPECT_THROW(planeSection(implicitSphere, Vec3::Zero(), Vec3::UnitZ(), {}, Vec3(2, 0, 0)),
               InvalidInput);
  // Unbounded implicit surface without a box.
  EXPECT_THROW(
      planeSection(makeImplicitPlane(Vec3::Zero(), Vec3::UnitX()), Vec3::Zero(), Vec3::UnitZ()),
      InvalidInput);
  // The plane z = 1 is tangent to the sphere at its start (0, 0, 1).
  EXPECT_THROW(planeSection(implicitSphere, Vec3(0, 0, 1), Vec3::UnitZ(), {}, Vec3(0, 0, 1)),
               DegenerateGeometry);
  EXPECT_THROW(makeImplicitSphere(Vec3::Zero(), -1), InvalidInput);
  EXPECT_THROW(makeImplicitTorus(Vec3::Zero(), Vec3::UnitZ(), 1, 2), InvalidInput);
}

}  // namespace
}  // namespace tracer
