// Triple points under a rigid motion: a plate turning about the z axis through a static sphere
// and the static plane z = 0. The sphere (centre C = (1.2, 0, 0), radius 0.5) meets z = 0 in
// the circle |p - C| = 0.5; the plate covers the half-plane of e = (-sin theta, cos theta, 0)
// >= 0 in the plane of normal (cos theta, sin theta, 0), theta = 2 pi t. The triple points are
// lambda e with lambda = C.e +- sqrt((C.e)^2 - 1.19), real where |C.e| >= sqrt(1.19), i.e.
// |cos theta| <= 5/12, and on the plate where C.e > 0 (theta in (pi, 2 pi)): a pair is created
// at theta = pi + acos(5/12) and annihilated at 2 pi - acos(5/12).
#include <gtest/gtest.h>

#include <BRepBuilderAPI_MakeFace.hxx>
#include <gp_Ax3.hxx>
#include <gp_Pln.hxx>

#include <cmath>

#include "scenarios.h"
#include "tracer/triple/triple_tracker.h"

namespace tracer {
namespace {

TEST(TripleRigid, PlateTurningThroughASphereAndAPlane) {
  const gp_Pln pln(gp_Ax3(gp_Pnt(0, 0, -1), gp_Dir(1, 0, 0), gp_Dir(0, 1, 0)));
  const TopoDS_Face plate = BRepBuilderAPI_MakeFace(pln, 0, 2, 0, 2).Face();
  const Vec3 C(1.2, 0, 0);
  auto a = std::make_shared<DeformingSurface>(Surface::fromFace(plate), makeStaticField(),
                                              makeRotationMotion(Vec3::Zero(), Vec3::UnitZ(), 2 * M_PI, 0, 1));
  auto b = std::make_shared<DeformingSurface>(Surface::fromFace(scenarios::makeSphereFace(C, 0.5)), makeStaticField());
  auto c = std::make_shared<DeformingSurface>(Surface::fromFace(scenarios::makeSquarePlaneFace(3, 0)), makeStaticField());
  std::vector<double> times;
  for (int i = 0; i <= 40; ++i) times.push_back(0.5 + 0.5 * i / 40);
  const TripleTrackResult res = TripleTracker(a, b, c).run(times);
  const double tc = (M_PI + std::acos(5.0 / 12)) / (2 * M_PI), ta = (2 * M_PI - std::acos(5.0 / 12)) / (2 * M_PI);
  ASSERT_EQ(res.events.size(), 2u);
  EXPECT_EQ(res.events[0].kind, "triple_create");
  EXPECT_NEAR(res.events[0].time, tc, 1e-9);
  EXPECT_EQ(res.events[1].kind, "triple_annihilate");
  EXPECT_NEAR(res.events[1].time, ta, 1e-9);
  for (const TripleFrame& f : res.frames) {
    const double th = 2 * M_PI * f.time;
    const Vec3 e(-std::sin(th), std::cos(th), 0);
    const double ce = C.dot(e), disc = ce * ce - 1.19;
    std::vector<Vec3> exact;
    if (ce > 0 && disc > 0)
      for (double sg : {-1.0, 1.0}) exact.push_back((ce + sg * std::sqrt(disc)) * e);
    ASSERT_EQ(f.points.size(), exact.size()) << f.time;
    for (const TriplePoint& p : f.points) {
      double best = 1e300;
      for (const Vec3& q : exact) best = std::min(best, (p.point - q).norm());
      EXPECT_LT(best, 1e-9) << f.time;
    }
  }
}

}  // namespace
}  // namespace tracer
