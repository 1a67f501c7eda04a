// A degenerate triple-point event: the planes z = 0 and y = 0 meet in the x axis, and the cubic
// cylinder z = x^3 - t crosses it at x = t^(1/3): one triple point at every time, whose path is
// tangent to the time level t = 0 with an inflexion there ([N N^ N~] = 3 x^2 and its derivative
// along the path both vanish). The tracker must report a 'degenerate' event at t = 0 and keep
// the one point on both sides.
#include <gtest/gtest.h>

#include <BRepBuilderAPI_MakeFace.hxx>
#include <Geom_BSplineSurface.hxx>
#include <TColStd_Array1OfInteger.hxx>
#include <TColStd_Array1OfReal.hxx>
#include <TColgp_Array2OfPnt.hxx>
#include <algorithm>
#include <cmath>

#include "tracer/triple/triple_tracker.h"
#include "triple_scenarios.h"

namespace tracer {
namespace {

// (u, v, u^3) over [-0.8, 1.2] x [-1, 1], exactly: with u = -0.8 + 2s the Bernstein
// coefficients of u are (-0.8, -0.8 + 2/3, -0.8 + 4/3, 1.2) and those of u^3 its blossom's
// values (-0.8^3, 0.8^2 1.2, -0.8 1.2^2, 1.2^3). The inflexion (u = 0, s = 0.4) is kept off the
// solver's dyadic split planes, where rounding could exclude a double root that only touches
// zero.
TopoDS_Face cubicCylinderFace() {
  TColgp_Array2OfPnt poles(1, 4, 1, 2);
  const double x[4] = {-0.8, -0.8 + 2.0 / 3, -0.8 + 4.0 / 3, 1.2}, z[4] = {-0.512, 0.768, -1.152, 1.728};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 2; ++j) poles(i + 1, j + 1) = gp_Pnt(x[i], j == 0 ? -1 : 1, z[i]);
  TColStd_Array1OfReal knots(1, 2);
  knots(1) = 0;
  knots(2) = 1;
  TColStd_Array1OfInteger mu(1, 2), mv(1, 2);
  mu(1) = mu(2) = 4;
  mv(1) = mv(2) = 2;
  Handle(Geom_BSplineSurface) s = new Geom_BSplineSurface(poles, knots, knots, mu, mv, 3, 1);
  return BRepBuilderAPI_MakeFace(s, 1e-7).Face();
}

TEST(TripleDegenerate, CubicCrossingALineIsReportedAndTheOnePointKept) {
  using triple_test::planeFace;
  auto a = std::make_shared<DeformingSurface>(Surface::fromFace(planeFace(Vec3::Zero(), Vec3(0, 0, 1), 2)),
                                              makeStaticField());
  auto b = std::make_shared<DeformingSurface>(Surface::fromFace(planeFace(Vec3::Zero(), Vec3(0, 1, 0), 2)),
                                              makeStaticField());
  auto c = std::make_shared<DeformingSurface>(Surface::fromFace(cubicCylinderFace()),
                                              makeTranslationField(Vec3(0, 0, -1)));
  std::vector<double> times;
  for (int k = 0; k <= 15; ++k) times.push_back(-0.29 + 0.05 * k);
  times.push_back(0.0);  // a frame at the event itself
  std::sort(times.begin(), times.end());
  const TripleTrackResult res = TripleTracker(a, b, c).run(times);
  ASSERT_EQ(res.events.size(), 1u);
  const TripleTrackEvent& e = res.events[0];
  EXPECT_EQ(e.kind, "degenerate");
  EXPECT_NEAR(e.time, 0, 1e-9);
  EXPECT_LT(e.point.point.norm(), 1e-3);  // a double root in x: located to about sqrt(tolerance)
  ASSERT_EQ(res.frames.size(), times.size());
  for (const TripleFrame& f : res.frames) {
    ASSERT_EQ(f.points.size(), 1u) << "t=" << f.time;
    if (std::abs(f.time) < 1e-5) continue;  // a frame at the event shows the point just after it
    const Vec3 exact(std::cbrt(f.time), 0, 0);
    EXPECT_LT((f.points[0].point - exact).norm(), 1e-9) << "t=" << f.time;
  }
}

}  // namespace
}  // namespace tracer
