// Transitions at a pole of a parametrisation (issue 24): a sphere in OCCT's default orientation
// (poles on its z axis) and a half-ellipse revolved about z (a B-spline-converted revolution
// closed on its axis), moving along z through a static horizontal plane, touch it first and
// last with a pole. The times are closed form (the pole's height reaches the plane's), the
// curves at every frame are circles of known radius (sqrt(r^2 - z^2) for the sphere, a sqrt(1 -
// (z/c)^2) for the ellipsoid), so the check needs no tracker code: the count (0 or 1) and every
// sample's distance to the circle. Before the pole search, no event was found and the frames
// between were empty, marked verified.
#include <gtest/gtest.h>

#include <BRepBuilderAPI_MakeEdge.hxx>
#include <BRepBuilderAPI_MakeFace.hxx>
#include <gp_Pln.hxx>
#include <BRepPrimAPI_MakeRevol.hxx>
#include <GC_MakeArcOfEllipse.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Edge.hxx>
#include <TopoDS_Face.hxx>
#include <gp_Elips.hxx>
#include <algorithm>
#include <cmath>
#include <ostream>

#include "event_checks.h"
#include "scenarios.h"
#include "tracer/track/pole_transition.h"
#include "tracer/track/tracker.h"

namespace tracer {
namespace {

// The half-ellipse x = a cos(phi), z = c sin(phi), phi in [-pi/2, pi/2], revolved about z:
// the ellipsoid x^2/a^2 + y^2/a^2 + z^2/c^2 = 1 centred at `centre`.
TopoDS_Face makeEllipsoidFace(const Vec3& centre, double a, double c) {
  const gp_Pnt o(centre.x(), centre.y(), centre.z());
  // gp_Elips needs major >= minor: the major axis along z where c > a.
  const gp_Ax2 ax = c >= a ? gp_Ax2(o, gp::DY(), gp::DZ()) : gp_Ax2(o, gp::DY(), gp::DX());
  const gp_Elips e(ax, std::max(a, c), std::min(a, c));
  const gp_Pnt top(centre.x(), centre.y(), centre.z() + c), bottom(centre.x(), centre.y(), centre.z() - c);
  const TopoDS_Edge arc = BRepBuilderAPI_MakeEdge(GC_MakeArcOfEllipse(e, bottom, top, true).Value()).Edge();
  const TopoDS_Shape solid = BRepPrimAPI_MakeRevol(arc, gp_Ax1(o, gp::DZ())).Shape();
  for (TopExp_Explorer it(solid, TopAbs_FACE); it.More(); it.Next()) return TopoDS::Face(it.Current());
  return {};
}

struct PoleCase {
  const char* name;
  double a, c;      // semi-axes: across (x, y) and along z; a == c: a sphere
  bool forward;     // run from 0 to 1 (else from 1 to 0)
};

void PrintTo(const PoleCase& p, std::ostream* os) {
  *os << p.name << " (a " << p.a << ", c " << p.c << (p.forward ? ", forward)" : ", backward)");
}

class PoleTransitions : public ::testing::TestWithParam<PoleCase> {};

// The body's centre rises from z = -1 at t = 0 at speed 2 through the plane z = 0 (a square of
// half side 3): its north pole touches at t = (1 - c) / 2 (a loop is born there), its south pole
// leaves at t = (1 + c) / 2 (the loop dies).
TEST_P(PoleTransitions, BodyOfRevolutionThroughAPlaneTouchesWithItsPoles) {
  const PoleCase pc = GetParam();
  const Vec3 c0(0.15, -0.2, -1), v(0, 0, 2);
  const TopoDS_Face face = pc.a == pc.c ? scenarios::makeSphereFace(c0, pc.a) : makeEllipsoidFace(c0, pc.a, pc.c);
  ASSERT_FALSE(face.IsNull());
  const Surface body = Surface::fromFace(face);
  ASSERT_TRUE(body.pole(1, 0) || body.pole(0, 0)) << "the revolution has no pole row";
  const auto moving = std::make_shared<DeformingSurface>(body, makeTranslationField(v));
  const auto plane = std::make_shared<DeformingSurface>(Surface::fromFace(scenarios::makeSquarePlaneFace(3, 0)),
                                                        makeStaticField());
  const double tIn = (1 - pc.c) / 2, tOut = (1 + pc.c) / 2;
  Tracker tracker(plane, moving, pc.forward ? 0 : 1, pc.forward ? 1 : 0);
  std::vector<double> times = withFramesAround(tracker.evenTimes(21), {tIn, tOut});
  if (!pc.forward) std::reverse(times.begin(), times.end());
  const TrackResult res = tracker.run(times);
  ASSERT_EQ(res.events.size(), 2u);
  const Event& first = res.events[0];
  const Event& last = res.events[1];
  EXPECT_NEAR(first.time, pc.forward ? tIn : tOut, 1e-9);
  EXPECT_NEAR(last.time, pc.forward ? tOut : tIn, 1e-9);
  EXPECT_EQ(first.kind, "create");
  EXPECT_EQ(last.kind, "annihilate");
  EXPECT_FALSE(first.reseeded);
  EXPECT_FALSE(last.reseeded);
  EXPECT_EQ(res.stats.fallbacks, 0);
  EXPECT_EQ(res.stats.evolutionReseeds, 0);
  // The pole points themselves, at the plane.
  for (const Event& e : res.events) {
    const double z = c0.z() + v.z() * e.time;
    EXPECT_NEAR((e.point - Vec3(c0.x(), c0.y(), 0)).norm(), 0, 1e-9) << e.time << " centre z " << z;
  }
  double worst = 0;
  for (const Frame& f : res.frames) {
    EXPECT_TRUE(f.verified) << f.time;
    const double z = c0.z() + v.z() * f.sampleTime;  // the plane's height in the body's frame: -z
    if (std::abs(f.time - tIn) < 1e-12 || std::abs(f.time - tOut) < 1e-12) {
      // A frame at the event's very time (the oblate body's tOut = 0.7 is one of the 21): the
      // pole point itself, and no loop.
      EXPECT_TRUE(f.loops.empty()) << "t=" << f.time;
      ASSERT_EQ(f.points.size(), 1u) << "t=" << f.time;
      EXPECT_LE((f.points[0] - Vec3(c0.x(), c0.y(), 0)).norm(), 1e-9);
      continue;
    }
    EXPECT_TRUE(f.points.empty());
    const bool inside = std::abs(z) < pc.c;
    ASSERT_EQ(f.loops.size(), inside ? 1u : 0u) << "t=" << f.time;
    if (!inside) continue;
    const double radius = pc.a * std::sqrt(1 - (z / pc.c) * (z / pc.c));
    EXPECT_TRUE(f.loops[0].closed);
    for (const Sample& q : f.loops[0].samples) {
      worst = std::max(worst, std::abs(q.p.z()));
      worst = std::max(worst, std::abs(std::hypot(q.p.x() - c0.x(), q.p.y() - c0.y()) - radius));
    }
  }
  EXPECT_LE(worst, 1e-7);
}

INSTANTIATE_TEST_SUITE_P(Pole, PoleTransitions,
                         ::testing::Values(PoleCase{"sphere", 0.5, 0.5, true}, PoleCase{"sphere", 0.5, 0.5, false},
                                           PoleCase{"oblate", 0.7, 0.4, true},
                                           PoleCase{"prolate", 0.3, 0.6, false}),
                         [](const ::testing::TestParamInfo<PoleCase>& i) {
                           return std::string(i.param.name) + (i.param.forward ? "Forward" : "Backward");
                         });

// The pole search alone, on the sphere: its Hessian against the closed form. At the north pole
// of a sphere of radius r rising at speed w through a static plane, t - t_p = |x|^2 / (2 r w):
// M = I / (r w), a Minimum. A sphere moving sideways through a vertical plane x = 0 carries its
// poles through it transversally: no transition there, two passes.
TEST(PoleSearch, SphereHessianIsTheClosedFormAndSidewaysPolesPass) {
  const double r = 0.5, w = 2;
  const auto sphere = std::make_shared<DeformingSurface>(Surface::fromFace(scenarios::makeSphereFace(Vec3(0, 0, -1), r)),
                                                         makeTranslationField(Vec3(0, 0, w)));
  const auto plane = std::make_shared<DeformingSurface>(Surface::fromFace(scenarios::makeSquarePlaneFace(3, 0)),
                                                        makeStaticField());
  {
    const IntersectionPair pair(plane, sphere);
    PoleStats st;
    const std::vector<TransitionPoint> pts = findPoleTransitions(pair, 0, 1, {}, &st);
    ASSERT_EQ(pts.size(), 2u);
    EXPECT_EQ(st.passes, 0);
    EXPECT_NEAR(pts[0].t, 0.25, 1e-12);
    EXPECT_EQ(pts[0].type, TransitionType::Minimum);
    EXPECT_EQ(pts[1].type, TransitionType::Maximum);
    EXPECT_EQ(pts[0].poleSide, 1);
    const Eigen::Matrix2d expected = Eigen::Matrix2d::Identity() / (r * w);
    EXPECT_LE((pts[0].hessian - expected).norm(), 1e-9 * expected.norm()) << pts[0].hessian;
    EXPECT_LE((pts[1].hessian + expected).norm(), 1e-9 * expected.norm()) << pts[1].hessian;
  }
  const auto sideways = std::make_shared<DeformingSurface>(Surface::fromFace(scenarios::makeSphereFace(Vec3(-1, 0, 0), r)),
                                                           makeTranslationField(Vec3(w, 0, 0)));
  const gp_Pln vertical(gp_Ax3(gp::Origin(), gp::DX(), gp::DY()));
  const auto wall = std::make_shared<DeformingSurface>(Surface::fromFace(BRepBuilderAPI_MakeFace(vertical, -3, 3, -3, 3).Face()),
                                                       makeStaticField());
  const IntersectionPair pair(wall, sideways);
  PoleStats st;
  EXPECT_TRUE(findPoleTransitions(pair, 0, 1, {}, &st).empty());
  EXPECT_EQ(st.passes, 2);
}

}  // namespace
}  // namespace tracer

namespace tracer {
namespace {

// A pole on a pole: two spheres in the default orientation, B (radius 0.3) lowered along the z
// axis onto A (radius 0.5) and through it. B's south pole meets A's north pole at t = 0.6 (a
// loop is born), B's north pole meets A's north pole from inside at t = 0.9 (B inside A: the
// loop dies). Between, the circle of two spheres at centre distance d = 2 - 2t: at height
// (d^2 + rA^2 - rB^2) / (2 d) above A's centre, radius sqrt(rA^2 - that^2).
TEST(PoleTransitions2, SphereLoweredOntoASpherePoleToPole) {
  const double rA = 0.5, rB = 0.3;
  const auto a = std::make_shared<DeformingSurface>(Surface::fromFace(scenarios::makeSphereFace(Vec3(0, 0, 0), rA)),
                                                    makeStaticField());
  const auto b = std::make_shared<DeformingSurface>(Surface::fromFace(scenarios::makeSphereFace(Vec3(0, 0, 2), rB)),
                                                    makeTranslationField(Vec3(0, 0, -2)));
  Tracker tracker(a, b, 0, 1);
  const TrackResult res = tracker.run(tracker.evenTimes(21));
  ASSERT_EQ(res.events.size(), 2u);
  EXPECT_EQ(res.events[0].kind, "create");
  EXPECT_NEAR(res.events[0].time, 0.6, 1e-9);
  EXPECT_EQ(res.events[1].kind, "annihilate");
  EXPECT_NEAR(res.events[1].time, 0.9, 1e-9);
  EXPECT_EQ(res.stats.fallbacks, 0);
  double worst = 0;
  for (const Frame& f : res.frames) {
    const double d = 2 - 2 * f.sampleTime;
    const bool inside = d > rA - rB + 1e-12 && d < rA + rB - 1e-12;
    if (std::abs(f.time - 0.6) < 1e-12 || std::abs(f.time - 0.9) < 1e-12) {
      EXPECT_TRUE(f.loops.empty()) << f.time;
      EXPECT_EQ(f.points.size(), 1u) << f.time;
      continue;
    }
    ASSERT_EQ(f.loops.size(), inside ? 1u : 0u) << "t=" << f.time;
    if (!inside) continue;
    const double h = (d * d + rA * rA - rB * rB) / (2 * d), radius = std::sqrt(rA * rA - h * h);
    for (const Sample& q : f.loops[0].samples)
      worst = std::max({worst, std::abs(q.p.z() - h), std::abs(std::hypot(q.p.x(), q.p.y()) - radius)});
  }
  EXPECT_LE(worst, 1e-7);
}

}  // namespace
}  // namespace tracer
