// Seeds on every component (intersection_seeds.h): a small loop inside one cell pair is seeded
// at its four extremes of u and v; a loop round a sphere's pole at its seam crossings; an open
// curve at its ends on the boundary. Every seed lies on both surfaces.
#include "tracer/trace/intersection_seeds.h"

#include <gtest/gtest.h>

#include <cmath>

#include "static_faces.h"
#include "trace_test_faces.h"

namespace tracer {
namespace {

using contacttest::planeSquare;

void expectOnBoth(const std::vector<VecX>& seeds, const Surface& a, const Surface& b) {
  for (const VecX& x : seeds) {
    EXPECT_LT((a.point(x.head<2>()) - b.point(x.tail<2>())).norm(), 1e-9 * std::max(a.size(), b.size()));
    EXPECT_TRUE(a.contains(x.head<2>(), 1e-9) && b.contains(x.tail<2>(), 1e-9));
  }
}

TEST(TraceIntersectionSeeds, ALoopInsideOneCellPairAtItsExtremes) {
  // z = x^2 + y^2 (one cell) and the plane z = 1e-4 (one cell): the circle of radius 1e-2 about
  // the origin crosses no boundary; A's u and v are extreme at (+-r, 0) and (0, +-r).
  const Surface paraboloid = tracetest::paraboloidFace();
  const Surface plane = Surface::fromFace(planeSquare(Vec3(0, 0, 1e-4), Vec3::UnitZ(), 0.5));
  SeedStats stats;
  const std::vector<VecX> seeds = intersectionSeeds(paraboloid, plane, {}, &stats);
  expectOnBoth(seeds, paraboloid, plane);
  EXPECT_EQ(stats.overBudget, 0);
  int extremes[4] = {0, 0, 0, 0};
  for (const VecX& x : seeds) {
    const Vec3 p = paraboloid.point(x.head<2>());
    EXPECT_NEAR(std::hypot(p.x(), p.y()), 1e-2, 1e-9);
    extremes[0] += std::abs(p.x() - 1e-2) < 1e-9;
    extremes[1] += std::abs(p.x() + 1e-2) < 1e-9;
    extremes[2] += std::abs(p.y() - 1e-2) < 1e-9;
    extremes[3] += std::abs(p.y() + 1e-2) < 1e-9;
  }
  for (int e : extremes) EXPECT_GE(e, 1);
}

TEST(TraceIntersectionSeeds, ALoopRoundAPoleAtItsSeamCrossing) {
  // The sphere's north pole inside a loop of radius ~1.5e-3: it crosses the seam u = u0.
  const Surface sphere = tracetest::sphereFace(Vec3::Zero(), 1.0);
  const Surface plane = Surface::fromFace(planeSquare(Vec3(0, 0, 1 - 1e-6), Vec3::UnitZ(), 0.5));
  const std::vector<VecX> seeds = intersectionSeeds(sphere, plane);
  expectOnBoth(seeds, sphere, plane);
  bool seam = false;
  for (const VecX& x : seeds) seam = seam || std::abs(x(0) - sphere.box().u0) < 1e-12;
  EXPECT_TRUE(seam);
}

TEST(TraceIntersectionSeeds, AnOpenCurveAtItsEnds) {
  // The plane x = 0.3 cuts z = x^2 + y^2 on [-1, 1]^2 along a parabola ending on y = +-1.
  const Surface paraboloid = tracetest::paraboloidFace();
  const Surface plane = Surface::fromFace(planeSquare(Vec3(0.3, 0, 1), Vec3::UnitX(), 1.5));
  const std::vector<VecX> seeds = intersectionSeeds(paraboloid, plane);
  expectOnBoth(seeds, paraboloid, plane);
  int ends = 0;
  for (const VecX& x : seeds) {
    const Vec3 p = paraboloid.point(x.head<2>());
    EXPECT_NEAR(p.x(), 0.3, 1e-12);
    ends += std::abs(std::abs(p.y()) - 1) < 1e-12;
  }
  EXPECT_GE(ends, 2);
}

}  // namespace
}  // namespace tracer
