// Contact points of static faces (contact_points.h), each configuration built so that its
// contacts are known exactly: a plane tangent to a sphere (at a generic point and at the pole),
// a paraboloid on its tangent plane, a saddle on its tangent plane (two crossing curves), an
// edge touching a plane, two patches that meet only at two corners, two ruled patches that
// cross along a line and meet at a corner, and faces that only cross (no contacts).
#include "tracer/trace/contact_points.h"

#include <gtest/gtest.h>

#include <cmath>

#include "static_faces.h"
#include "trace_test_faces.h"

namespace tracer {
namespace {

using contacttest::graphFace;
using contacttest::planeSquare;

// The one contact near `exact`, within 1e-9 of it on both faces.
const ContactPoint& expectContact(const std::vector<ContactPoint>& found, const Surface& a, const Surface& b,
                                  const Vec3& exact) {
  const ContactPoint* best = nullptr;
  for (const ContactPoint& c : found)
    if (!best || (c.point - exact).norm() < (best->point - exact).norm()) best = &c;
  static const ContactPoint none;
  if (!best) {
    ADD_FAILURE() << "no contact near " << exact.transpose();
    return none;
  }
  EXPECT_LT((best->point - exact).norm(), 1e-9) << exact.transpose();
  EXPECT_LT((a.point(best->uvA) - exact).norm(), 1e-9);
  EXPECT_LT((b.point(best->uvB) - exact).norm(), 1e-9);
  return *best;
}

TEST(TraceContactPoints, PlaneTangentToASphere) {
  const Vec3 c(0.2, -0.1, 0.4);
  const double R = 1.3;
  const Surface sphere = tracetest::sphereFace(c, R);
  for (const Vec3& d : {Vec3(Vec3(0.3, -0.5, 0.8).normalized()), Vec3(Vec3::UnitZ()), Vec3(-Vec3::UnitZ())}) {
    SCOPED_TRACE(d.transpose());
    const Vec3 q = c + R * d;  // d = +-z: a pole of the sphere
    const Surface plane = Surface::fromFace(planeSquare(q, d, 0.6));
    for (int order = 0; order < 2; ++order) {
      const auto found = order == 0 ? findContactPoints(sphere, plane) : findContactPoints(plane, sphere);
      ASSERT_EQ(found.size(), 1u);
      const ContactPoint& p = order == 0 ? expectContact(found, sphere, plane, q) : expectContact(found, plane, sphere, q);
      EXPECT_TRUE(p.isolated);
      EXPECT_TRUE(p.branches.empty());
      if (std::abs(d.z()) < 0.9) {
        EXPECT_EQ(p.place, ContactPlace::Interior);
        EXPECT_TRUE(p.tangent);
      } else {
        // The sphere's pole: a corner-like point of its domain, classified by the ring probe.
        EXPECT_EQ(p.place, order == 0 ? ContactPlace::CornerA : ContactPlace::CornerB);
      }
    }
  }
}

TEST(TraceContactPoints, ParaboloidOnItsTangentPlaneAndASaddleOnItsTangentPlane) {
  const Surface paraboloid = tracetest::paraboloidFace();  // z = x^2 + y^2 on [-1, 1]^2
  const Surface plane = Surface::fromFace(planeSquare(Vec3::Zero(), Vec3::UnitZ(), 0.7));
  const auto found = findContactPoints(paraboloid, plane);
  ASSERT_EQ(found.size(), 1u);
  const ContactPoint& p = expectContact(found, paraboloid, plane, Vec3::Zero());
  EXPECT_TRUE(p.isolated);
  EXPECT_TRUE(p.tangent);
  // z = x^2 - y^2: tangent to z = 0 at the origin, where two curves cross (y = +-x).
  const Surface saddle = Surface::fromFace(graphFace(2, 2, -1, 1, -1, 1, [](double x, double y) { return x * x - y * y; }));
  // (The curves also run through the plane square's corners (+-0.7, +-0.7): curve points, no
  // contacts.)
  const auto crossing = findContactPoints(saddle, plane);
  ASSERT_EQ(crossing.size(), 1u);
  const ContactPoint& s = expectContact(crossing, saddle, plane, Vec3::Zero());
  EXPECT_FALSE(s.isolated);
  EXPECT_TRUE(s.tangent);
  ASSERT_EQ(s.branches.size(), 4u);
  for (const VecX& x : s.branches) {
    const Vec3 q = saddle.point(x.head<2>());
    EXPECT_NEAR(std::abs(q.x()), std::abs(q.y()), 1e-9);  // on y = +-x
    EXPECT_NEAR(q.z(), 0, 1e-12);
  }
}

TEST(TraceContactPoints, AnEdgeTouchingAPlane) {
  const Surface plane = Surface::fromFace(planeSquare(Vec3::Zero(), Vec3::UnitZ(), 2));
  // z = x^2 + y^2 + x on [0, 1] x [-1, 1]: z = 0 only at the origin, on the edge x = 0 (the
  // extended surfaces meet along a circle in x <= 0): an isolated contact on A's edge.
  const Surface outside = Surface::fromFace(graphFace(2, 2, 0, 1, -1, 1, [](double x, double y) { return x * x + y * y + x; }));
  const auto found = findContactPoints(outside, plane);
  ASSERT_EQ(found.size(), 1u);
  const ContactPoint& p = expectContact(found, outside, plane, Vec3::Zero());
  EXPECT_EQ(p.place, ContactPlace::EdgeA);
  EXPECT_EQ(p.boundaryA, "u0");
  EXPECT_TRUE(p.isolated);
  EXPECT_FALSE(p.tangent);
  // z = x^2 + y^2 - x: the circle x^2 + y^2 = x lies inside, tangent to the edges x = 0 at the
  // origin and x = 1 at (1, 0): contacts on curves, with the curve's two branches each.
  const Surface inside = Surface::fromFace(graphFace(2, 2, 0, 1, -1, 1, [](double x, double y) { return x * x + y * y - x; }));
  const auto onCurve = findContactPoints(inside, plane);
  ASSERT_EQ(onCurve.size(), 2u);
  for (const Vec3& exact : {Vec3(0, 0, 0), Vec3(1, 0, 0)}) {
    const ContactPoint& q = expectContact(onCurve, inside, plane, exact);
    EXPECT_FALSE(q.isolated);
    EXPECT_EQ(q.place, ContactPlace::EdgeA);
    EXPECT_EQ(q.branches.size(), 2u);
  }
}

TEST(TraceContactPoints, TwoPatchesThatMeetOnlyAtTwoCorners) {
  // z = x + y - 2xy over the unit square is zero only at (0, 0) and (1, 1), and positive between.
  const Surface roof = Surface::fromFace(graphFace(1, 1, 0, 1, 0, 1, [](double x, double y) { return x + y - 2 * x * y; }));
  // The plane z = 0 on the same square (the corners coincide), and on a larger one (the roof's
  // corners lie inside it).
  const Surface same = Surface::fromFace(graphFace(1, 1, 0, 1, 0, 1, [](double, double) { return 0.0; }));
  const Surface large = Surface::fromFace(planeSquare(Vec3(0.5, 0.5, 0), Vec3::UnitZ(), 1.5));
  for (const Surface* plane : {&same, &large}) {
    const auto found = findContactPoints(roof, *plane);
    ASSERT_EQ(found.size(), 2u);
    for (const Vec3& exact : {Vec3(0, 0, 0), Vec3(1, 1, 0)}) {
      const ContactPoint& p = expectContact(found, roof, *plane, exact);
      EXPECT_TRUE(p.isolated);
      EXPECT_EQ(p.place, ContactPlace::CornerA);
      EXPECT_EQ(p.boundaryB.size(), plane == &same ? 4u : 0u);  // "u0v0" on the same square
    }
  }
}

TEST(TraceContactPoints, RuledPatchesThatCrossAlongALineAndMeetAtACorner) {
  // A: z = xy on [-1, 1]^2; B: z = xy + (x - 0.5)(x + y - 1.4) on [0, 0.8] x [-0.5, 0.6], ruled
  // along x = const. They meet along x = 0.5 (a curve, no contact point) and along the line
  // x + y = 1.4, which touches B's domain only at its corner (0.8, 0.6): an isolated point.
  const Surface a = Surface::fromFace(graphFace(1, 1, -1, 1, -1, 1, [](double x, double y) { return x * y; }));
  const Surface b = Surface::fromFace(graphFace(2, 1, 0, 0.8, -0.5, 0.6, [](double x, double y) {
    return x * y + (x - 0.5) * (x + y - 1.4);
  }));
  const auto found = findContactPoints(a, b);
  int isolated = 0;
  for (const ContactPoint& c : found) isolated += c.isolated;
  EXPECT_EQ(isolated, 1);
  const ContactPoint& p = expectContact(found, a, b, Vec3(0.8, 0.6, 0.48));
  EXPECT_TRUE(p.isolated);
  EXPECT_EQ(p.place, ContactPlace::CornerB);
  EXPECT_EQ(p.boundaryB, "u1v1");
  // The line x = 0.5 ends on B's edges: curve ends, no contacts.
  EXPECT_EQ(found.size(), 1u);
}

// Limit: contacts along a curve (a torus lying flat on a plane) or over an area (coplanar
// squares) are root sets of positive dimension; they are not reported, but the search says it
// is incomplete, and the points it found on them (the squares' corners on each other) are
// marked unresolved.
TEST(TraceContactPoints, ContactSetsAreFlaggedNotReported) {
  ContactStats torusStats;
  const auto onTorus = findContactPoints(tracetest::torusFace(2.0, 0.7), tracetest::planeFace(3.0, -0.7), {}, &torusStats);
  EXPECT_GT(torusStats.overBudget, 0);
  for (const ContactPoint& p : onTorus) EXPECT_TRUE(p.unresolved);
  ContactStats planeStats;
  const auto coplanar = findContactPoints(tracetest::planeFace(1.0, 0.0),
                                          Surface::fromFace(planeSquare(Vec3(0.5, 0.3, 0), Vec3::UnitZ(), 0.8)), {}, &planeStats);
  EXPECT_GT(planeStats.overBudget, 0);
  EXPECT_FALSE(coplanar.empty());  // corners on the other square
  for (const ContactPoint& p : coplanar) EXPECT_TRUE(p.unresolved);
}

TEST(TraceContactPoints, FacesThatOnlyCrossHaveNoIsolatedContacts) {
  const Vec3 c(0.35, 0.65, 1.3);
  const Surface cone = Surface::fromFace(tracetest::clampedConeFace(3, 0.7, true));
  const Surface sphere = tracetest::sphereFace(c, 0.8);
  ContactStats stats;
  const auto found = findContactPoints(cone, sphere, {}, &stats);
  for (const ContactPoint& p : found) EXPECT_FALSE(p.isolated) << p.point.transpose();
  EXPECT_EQ(stats.overBudget, 0);
  std::cout << "cone/sphere: " << found.size() << " contacts, " << stats.systems << " systems, "
            << stats.roots << " roots, " << stats.cpuSeconds << " s\n";
}

}  // namespace
}  // namespace tracer
