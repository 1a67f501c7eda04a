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

}  // namespace
}  // namespace tracer
