// Seeding at one time: every curve, including those OCCT's GeomAPI_IntSS misses, against
// answers known from the construction.
#include "tracer/track/seed.h"

#include <gtest/gtest.h>

#include <BRepBuilderAPI_MakeFace.hxx>
#include <Geom_BSplineSurface.hxx>
#include <TColStd_Array1OfInteger.hxx>
#include <TColStd_Array1OfReal.hxx>
#include <TColgp_Array2OfPnt.hxx>

#include <cmath>
#include <functional>

#include "tracer/geometry/deforming_surface.h"
#include "tracer/track/intersection_pair.h"

namespace tracer {
namespace {

// A bicubic 5 x 5 patch over [0, 4]^2 with heights h(i, j) at its poles.
Handle(Geom_BSplineSurface) bicubic(const std::function<double(int, int)>& h) {
  TColgp_Array2OfPnt poles(1, 5, 1, 5);
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j) poles.SetValue(i + 1, j + 1, gp_Pnt(i, j, h(i, j)));
  TColStd_Array1OfReal knots(1, 3);
  TColStd_Array1OfInteger mults(1, 3);
  for (int k = 1; k <= 3; ++k) knots.SetValue(k, k - 1);
  mults.SetValue(1, 4);
  mults.SetValue(2, 1);
  mults.SetValue(3, 4);
  return new Geom_BSplineSurface(poles, knots, knots, mults, mults, 3, 3);
}

std::shared_ptr<const DeformingSurface> still(const Handle(Geom_BSplineSurface)& s) {
  return std::make_shared<DeformingSurface>(
      Surface::fromFace(BRepBuilderAPI_MakeFace(s, 1e-7).Face()), makeStaticField());
}

// Four bumps (poles (1,1), (1,3), (3,1), (3,3) raised) cut by a flat patch just below their
// top: four small loops, one round each top (the bumps are congruent by symmetry). The loops
// are narrow (about 0.07 across) and lie between GeomAPI_IntSS's sample points.
TEST(TrackSeed, FindsEveryOneOfFourSmallLoops) {
  const auto bumps = bicubic([](int i, int j) { return (i == 1 || i == 3) && (j == 1 || j == 3) ? 1.0 : 0.0; });
  // The top of a bump, by a fine grid (a lower bound of the maximum: the cut stays below it).
  double top = 0;
  for (int i = 0; i <= 400; ++i)
    for (int j = 0; j <= 400; ++j) top = std::max(top, bumps->Value(2.0 * i / 400, 2.0 * j / 400).Z());
  const double level = 0.999 * top;
  const auto flat = bicubic([level](int, int) { return level; });
  const IntersectionPair pair(still(bumps), still(flat));
  MarchOptions march;
  march.spacing = {0.02, 0.002, 0.2, 8};
  march.tolerance = 1e-8;
  SeedReport report;
  const std::vector<Loop> loops = seedLoops(pair, 0.0, march, {}, &report);
  ASSERT_EQ(loops.size(), 4u);
  EXPECT_TRUE(report.complete());
  // One loop round each top, each closed and on both surfaces.
  int quadrant[4] = {0, 0, 0, 0};
  for (const Loop& l : loops) {
    EXPECT_TRUE(l.closed);
    Vec3 centre = Vec3::Zero();
    for (const Sample& q : l.samples) {
      EXPECT_NEAR(q.p.z(), level, 1e-7);
      const gp_Pnt on = bumps->Value(q.s.x(), q.s.y());
      EXPECT_LE((Vec3(on.X(), on.Y(), on.Z()) - q.p).norm(), 1e-7);
      centre += q.p / double(l.samples.size());
    }
    ++quadrant[(centre.x() > 2 ? 1 : 0) + (centre.y() > 2 ? 2 : 0)];
  }
  for (int k = 0; k < 4; ++k) EXPECT_EQ(quadrant[k], 1) << "quadrant " << k;
}

// Coverage of a point by a curve is exact, not a bound from the samples. The plane z = 0 cuts
// the graph z = y - G(x), G a cubic Bezier in x = 4u with control values (0, 1, -1, 0), in the
// S-curve y = G(x) (exactly: x(u) = 4u, y = G(u) = 3u(1-u)^2 - 3u^2(1-u)). A loop of just its
// two ends (tangents parallel: G'(0) = G'(1) = 3, no turning, so a sagitta bound of 0) must
// cover the curve's point at u = 1/4, (1, 0.28125, 0), off the chord by 0.28, and must not
// cover the chord's own point (1, 0, 0), 0.28 off the curve, nor points 1e-3 beside the curve.
// The sagitta bound once got both wrong: a seed on a curve 1.4e-3 off a chord of its first
// march was marched again (a duplicate segment, bicubic_sheet seed 36 of the fuzz harness).
TEST(TrackSeed, CoverageOfAPointIsExactBetweenSamples) {
  TColgp_Array2OfPnt poles(1, 4, 1, 2);
  const double g[4] = {0, 1, -1, 0};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 2; ++j) {
      const double y = j == 0 ? -2.0 : 2.0;
      poles.SetValue(i + 1, j + 1, gp_Pnt(4.0 * i / 3, y, y - g[i]));
    }
  TColStd_Array1OfReal knots(1, 2);
  knots.SetValue(1, 0);
  knots.SetValue(2, 1);
  TColStd_Array1OfInteger mu(1, 2), mv(1, 2);
  mu.SetValue(1, 4);
  mu.SetValue(2, 4);
  mv.SetValue(1, 2);
  mv.SetValue(2, 2);
  const Handle(Geom_BSplineSurface) graph = new Geom_BSplineSurface(poles, knots, knots, mu, mv, 3, 1);
  TColgp_Array2OfPnt flat(1, 2, 1, 2);
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) flat.SetValue(i + 1, j + 1, gp_Pnt(i == 0 ? -1.0 : 5.0, j == 0 ? -3.0 : 3.0, 0));
  TColStd_Array1OfInteger m2(1, 2);
  m2.SetValue(1, 2);
  m2.SetValue(2, 2);
  const IntersectionPair pair(still(graph), still(new Geom_BSplineSurface(flat, knots, knots, m2, m2, 1, 1)));
  // The curve's two ends, x = 0 and x = 4 (y = 0), refined onto the intersection.
  Loop loop;
  loop.closed = false;
  for (double u : {0.0, 1.0}) {
    Sample q;
    q.s = Vec2(u, 0.5);                      // y = 0 on the graph: v = 1/2
    q.sh = Vec2(4 * u / 6 + 1.0 / 6, 0.5);  // (x, y) = (4u, 0) on the flat patch
    ASSERT_TRUE(pair.refine(q, 0.0, 1e-12, 20).converged);
    ASSERT_NEAR((q.p - Vec3(4 * u, 0, 0)).norm(), 0, 1e-9);
    loop.samples.push_back(q);
  }
  const double tol = 1e-4;
  const double u = 0.25, Gu = 3 * u * (1 - u) * (1 - u) - 3 * u * u * (1 - u);  // 0.28125
  ASSERT_NEAR(Gu, 0.28125, 1e-15);
  EXPECT_TRUE(loopCovers(pair, 0.0, loop, Vec3(4 * u, Gu, 0), tol));
  EXPECT_FALSE(loopCovers(pair, 0.0, loop, Vec3(4 * u, 0, 0), tol));           // on the chord
  EXPECT_FALSE(loopCovers(pair, 0.0, loop, Vec3(4 * u, Gu + 1e-3, 0), tol));   // beside the curve
  EXPECT_FALSE(loopCovers(pair, 0.0, loop, Vec3(4 * u, Gu, 1e-3), tol));
  // The ends themselves, and points along the curve at other u.
  EXPECT_TRUE(loopCovers(pair, 0.0, loop, Vec3(0, 0, 0), tol));
  for (double w : {0.1, 0.5, 0.6, 0.9}) {
    const double y = 3 * w * (1 - w) * (1 - w) - 3 * w * w * (1 - w);
    EXPECT_TRUE(loopCovers(pair, 0.0, loop, Vec3(4 * w, y, 0), tol)) << "u = " << w;
  }
}

}  // namespace
}  // namespace tracer
