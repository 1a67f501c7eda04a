// Open faces, against exact answers: a tilted plane sliding through a bounded cylinder patch
// (scenarios.h, plane-through-cylinder: segments born at corners, merged on an edge, ends jumping
// across corners, a segment dying on an edge; every end point on its edge), a sphere moving off a
// plane patch's edge (a loop opens into a segment and the segment dies; backwards: born, then
// closes), and the local shape at a boundary tangency against finite differences.
#include <gtest/gtest.h>

#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepPrimAPI_MakeSphere.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <cmath>
#include <gp_Pln.hxx>

#include "event_checks.h"
#include "scenarios.h"
#include "tracer/track/boundary_end.h"
#include "tracer/track/boundary_transition.h"
#include "tracer/track/tracker.h"

namespace tracer {
namespace {

using scenarios::PlaneThroughCylinder;

double angleOf(const Vec3& p) { return std::atan2(p.y(), p.x()); }

TEST(Boundary, PlaneThroughCylinderPatch) {
  const PlaneThroughCylinder sc;
  const std::vector<double> exact = PlaneThroughCylinder::eventTimes();
  const std::vector<std::string> kinds = PlaneThroughCylinder::eventKinds();
  const std::vector<std::string> names = {"u0v0", "u1v0", "v0", "u0v1", "u1v1", "v1"};
  Tracker tracker(sc.cylinder(), sc.plane(), 0, 1);
  std::vector<double> times;
  for (int i = 0; i <= 200; ++i) times.push_back(i / 200.0);
  const TrackResult res = tracker.run(withFramesAround(times, exact));
  expectEvents(res, exact, kinds);
  for (size_t k = 0; k < res.events.size(); ++k) {
    EXPECT_EQ(res.events[k].boundary, names[k]) << k;
    EXPECT_EQ(res.events[k].side, 0) << k;
  }
  double worst = 0, worstEnd = 0;
  for (const Frame& f : res.frames) {
    bool atEvent = false;
    for (double e : exact) atEvent |= std::abs(f.time - e) < 1e-9;
    if (!atEvent)
      EXPECT_EQ(static_cast<int>(f.loops.size()), sc.segments(f.time)) << "t=" << f.time;
    const double c = sc.c(f.sampleTime);
    for (const Loop& l : f.loops) {
      EXPECT_FALSE(l.closed);
      for (const Sample& q : l.samples)
        worst = std::max({worst, std::abs(std::hypot(q.p.x(), q.p.y()) - 1),
                          std::abs(q.p.x() + q.p.z() - c) / M_SQRT2});
      for (int e = 0; e < 2; ++e) {
        const Sample& q = e == 0 ? l.samples.front() : l.samples.back();
        ASSERT_EQ(l.ends[e].side, 0);
        const ParamBox& box = tracker.pair().a().base().box();
        const double bound[4] = {box.u0, box.u1, box.v0, box.v1};
        EXPECT_EQ(q.s[l.ends[e].curve / 2], bound[l.ends[e].curve]);  // exactly on the iso-line
        // Each end on its edge: u0/u1 are theta = th0/th1, v0/v1 are z = 0/2.
        const double th = angleOf(q.p);
        double off = 0;
        switch (l.ends[e].curve) {
          case 0:
            off = std::abs(th - sc.th0);
            break;
          case 1:
            off = std::abs(th - sc.th1);
            break;
          case 2:
            off = std::abs(q.p.z());
            break;
          case 3:
            off = std::abs(q.p.z() - 2);
            break;
          default:
            ADD_FAILURE() << "no such edge";
        }
        worstEnd = std::max(worstEnd, off);
      }
    }
  }
  EXPECT_LE(worst, 1e-7);
  EXPECT_LE(worstEnd, 1e-7);
}

// Seeding just after a segment is born across a corner: at t0 = t_e + 1e-6 the segment is a
// few 1e-5 long, and the boundary curves' own intersections with the other face seed it.
TEST(Boundary, SeedsAShortSegmentAcrossACorner) {
  const PlaneThroughCylinder sc;
  const double te = PlaneThroughCylinder::eventTimes()[0];
  Tracker tracker(sc.cylinder(), sc.plane(), te + 1e-6, 0.1);
  const TrackResult res = tracker.run({te + 1e-6, 0.1});
  ASSERT_EQ(res.frames[0].loops.size(), 1u);
  const Loop& l = res.frames[0].loops[0];
  EXPECT_FALSE(l.closed);
  EXPECT_LT(l.polygonLength(), 1e-3);
  // One end on u0 (theta = -pi/3), one on v0 (z = 0), meeting at the corner u0v0.
  std::vector<int> curves = {l.ends[0].curve, l.ends[1].curve};
  std::sort(curves.begin(), curves.end());
  EXPECT_EQ(curves, (std::vector<int>{0, 2}));
  EXPECT_EQ(res.frames[1].loops.size(), 1u);
}

// The plane z = 0 on [-2, 1] x [-2, 2] (static, A; u = x, v = y) and the unit sphere centred
// (-0.5 + 3 t, 0, 0.5) (B). The section is the circle of radius rho = sqrt(3)/2 about the
// centre's foot; it touches the edge x = 1 when the centre is at 1 - rho (the loop opens into
// a segment with both ends on u1) and shrinks into the edge when it is at 1 + rho.
struct SphereOffPlaneEdge {
  static constexpr double rho = 0.86602540378443865;
  static double timeOf(double xc) { return (xc + 0.5) / 3; }
  std::shared_ptr<const DeformingSurface> plane() const {
    const gp_Pln pln(gp_Ax3(gp::Origin(), gp::DZ(), gp::DX()));
    return std::make_shared<DeformingSurface>(
        Surface::fromFace(BRepBuilderAPI_MakeFace(pln, -2, 1, -2, 2).Face()), makeStaticField());
  }
  std::shared_ptr<const DeformingSurface> sphere() const {
    BRepPrimAPI_MakeSphere mk(gp_Pnt(-0.5, 0, 0.5), 1.0);
    TopExp_Explorer it(mk.Shape(), TopAbs_FACE);
    return std::make_shared<DeformingSurface>(Surface::fromFace(TopoDS::Face(it.Current())),
                                              makeTranslationField(Vec3(3, 0, 0)));
  }
};

void checkSphereOffEdge(bool forward) {
  const SphereOffPlaneEdge sc;
  const double tOpen = sc.timeOf(1 - sc.rho), tGone = sc.timeOf(1 + sc.rho);
  Tracker tracker(sc.plane(), sc.sphere(), forward ? 0 : 1, forward ? 1 : 0);
  std::vector<double> times;
  for (int i = 0; i <= 100; ++i) times.push_back(i / 100.0);
  for (double e : {tOpen, tGone})
    for (double d : {-1e-5, 1e-5}) times.push_back(e + d);
  std::sort(times.begin(), times.end());
  if (!forward) std::reverse(times.begin(), times.end());
  const TrackResult res = tracker.run(times);
  ASSERT_EQ(res.events.size(), 2u);
  const std::vector<std::string> kinds =
      forward ? std::vector<std::string>{"loop_opens", "boundary_annihilate"}
              : std::vector<std::string>{"boundary_create", "segment_closes"};
  for (int k = 0; k < 2; ++k) {
    EXPECT_NEAR(res.events[k].time, forward ? (k == 0 ? tOpen : tGone) : (k == 0 ? tGone : tOpen),
                1e-9);
    EXPECT_EQ(res.events[k].kind, kinds[k]);
    EXPECT_EQ(res.events[k].boundary, "u1");
  }
  double worst = 0;
  for (const Frame& f : res.frames) {
    const Vec3 centre(-0.5 + 3 * f.sampleTime, 0, 0.5);
    if (std::abs(f.time - tOpen) < 1e-9 || std::abs(f.time - tGone) < 1e-9) continue;
    if (f.time > tGone) {
      EXPECT_TRUE(f.loops.empty()) << f.time;
      continue;
    }
    ASSERT_EQ(f.loops.size(), 1u) << f.time;
    const Loop& l = f.loops[0];
    EXPECT_EQ(l.closed, f.time < tOpen) << f.time;
    for (const Sample& q : l.samples)
      worst = std::max({worst, std::abs(q.p.z()), std::abs((q.p - centre).norm() - 1)});
    if (!l.closed) {
      for (int e = 0; e < 2; ++e) {
        EXPECT_EQ(l.ends[e].side, 0);
        EXPECT_EQ(l.ends[e].curve, 1);  // u1: x = 1
        const Sample& q = e == 0 ? l.samples.front() : l.samples.back();
        EXPECT_EQ(q.s.x(), 1.0);  // exactly on the edge's iso-line
        EXPECT_NEAR(q.p.x(), 1.0, 1e-7);
      }
    }
  }
  EXPECT_LE(worst, 1e-7);
}

TEST(Boundary, SphereOffPlaneEdgeForward) { checkSphereOffEdge(true); }
TEST(Boundary, SphereOffPlaneEdgeBackward) { checkSphereOffEdge(false); }

// Two plane patches whose boundaries cross: A is z = 0 on [0, 2]^2 (static, u = x, v = y); B
// is the vertical plane x = c + y / 2, c = -1 + 3 t, bounded to y in [0.5, 1.5] (its u0 and
// u1) and |z| <= 1. The section is the segment x = c + y / 2, y in [0.5, 1.5], inside A where
// 0 <= x <= 2: its B-end at y = 1.5 enters A across x = 0 at c = -3/4 (a segment born where
// A's u0 crosses B's u1), the other B-end follows at c = -1/4 (A's end jumps onto B's u0); at
// c = 5/4 the first reaches x = 2 (B's end jumps onto A's u1), at c = 7/4 the segment dies.
TEST(Boundary, TwoFacesWhoseBoundariesCross) {
  const gp_Pln plnA(gp_Ax3(gp::Origin(), gp::DZ(), gp::DX()));
  const auto a = std::make_shared<DeformingSurface>(
      Surface::fromFace(BRepBuilderAPI_MakeFace(plnA, 0, 2, 0, 2).Face()), makeStaticField());
  const double k = std::sqrt(1.25);  // B's u is arc length along (0.5, 1, 0) / k: y = u / k
  const gp_Pln plnB(gp_Ax3(gp_Pnt(-1, 0, 0), gp_Dir(1, -0.5, 0), gp_Dir(0.5, 1, 0)));
  const auto b = std::make_shared<DeformingSurface>(
      Surface::fromFace(BRepBuilderAPI_MakeFace(plnB, 0.5 * k, 1.5 * k, -1, 1).Face()),
      makeTranslationField(Vec3(3, 0, 0)));
  auto timeOf = [](double c) { return (c + 1) / 3; };
  const std::vector<double> exact = {timeOf(-0.75), timeOf(-0.25), timeOf(1.25), timeOf(1.75)};
  const std::vector<std::string> kinds = {"vertex_create", "vertex_jump", "vertex_jump",
                                          "vertex_annihilate"};
  const std::vector<std::string> names = {"u0/u1", "u0/u0", "u1/u1", "u1/u0"};
  Tracker tracker(a, b, 0, 1);
  std::vector<double> times = tracker.evenTimes(61);
  for (double e : exact)
    for (double d : {-1e-5, 1e-5}) times.push_back(e + d);
  std::sort(times.begin(), times.end());
  const TrackResult res = tracker.run(times);
  ASSERT_EQ(res.events.size(), 4u);
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(res.events[i].time, exact[i], 1e-9) << i;
    EXPECT_EQ(res.events[i].kind, kinds[i]) << i;
    EXPECT_EQ(res.events[i].boundary, names[i]) << i;
    EXPECT_EQ(res.events[i].side, 2) << i;
  }
  for (const Frame& f : res.frames) {
    const double c = -1 + 3 * f.sampleTime;
    if (std::any_of(exact.begin(), exact.end(),
                    [&](double e) { return std::abs(f.time - e) < 1e-9; }))
      continue;
    const bool present = c > -0.75 && c < 1.75;
    ASSERT_EQ(f.loops.size(), present ? 1u : 0u) << f.time;
    if (!present) continue;
    const Loop& l = f.loops[0];
    ASSERT_FALSE(l.closed);
    // Which face's boundary each end is on: A's below c = -1/4 and above 5/4 (one end), B's else.
    int onA = 0;
    for (const CurveEnd& e : l.ends) onA += e.side == 0;
    EXPECT_EQ(onA, (c < -0.25 || c > 1.25) ? 1 : 0) << f.time;
    for (const Sample& q : l.samples) {
      EXPECT_NEAR(q.p.z(), 0, 1e-7);
      EXPECT_NEAR(q.p.x(), c + q.p.y() / 2, 1e-7);
      EXPECT_GE(q.p.y(), 0.5 - 1e-7);
      EXPECT_LE(q.p.y(), 1.5 + 1e-7);
      EXPECT_GE(q.p.x(), -1e-7);
      EXPECT_LE(q.p.x(), 2 + 1e-7);
    }
  }
}

// Solves X_A(c(w), t) = X_B(s^, t) for (s^, t) at fixed w on A's boundary curve (Newton).
bool pointAtW(const IntersectionPair& pair, const BoundaryCurve& c, double w, Vec2& sh, double& t) {
  for (int it = 0; it < 30; ++it) {
    const DeformedD1 x = pair.a().d1(c.point(w), t), y = pair.b().d1(sh, t);
    const Vec3 F = y.X - x.X;
    if (F.norm() < 1e-14) return true;
    Eigen::Matrix3d J;
    J << y.X0, y.X1, y.U - x.U;
    const Vec3 d = J.partialPivLu().solve(-F);
    sh += Vec2(d(0), d(1));
    t += d(2);
  }
  return false;
}

// The tangency point's curvature d2t/dw2 and inward slope against finite differences of exact
// points on I's boundary; the end velocity against finite differences of solved end points and
// against the tangent field T_0 of FORMULATION §4 (on an iso-line s1 = c1 of A the boundary
// curve of I is that iso-curve).
TEST(Boundary, LocalShapeAgainstFiniteDifferences) {
  const SphereOffPlaneEdge sc;
  IntersectionPair pair(sc.plane(), sc.sphere());
  const std::vector<BoundaryPoint> pts = findBoundaryPoints(pair, 0, 1);
  ASSERT_EQ(pts.size(), 2u);
  for (const BoundaryPoint& p : pts) {
    ASSERT_EQ(p.kind, BoundaryPointKind::Tangency);
    const BoundaryCurve c = endCurve(pair, {0, p.curve});
    const double wp = p.s[c.running()], h = 1e-3;
    double tt[2];
    for (int k = 0; k < 2; ++k) {
      Vec2 sh = p.sh;
      tt[k] = p.t;
      ASSERT_TRUE(pointAtW(pair, c, wp + (k ? h : -h), sh, tt[k]));
    }
    EXPECT_NEAR((tt[0] + tt[1] - 2 * p.t) / (h * h), p.curvature, 1e-5 * std::abs(p.curvature));
    // Inward slope: the point of I at parameter step e along the inward normal.
    const DeformedD1 y = pair.b().d1(p.sh, p.t);
    Sample q;
    q.s = p.s + 1e-6 * c.inward(c.parameterOf(p.s));
    q.sh = p.sh;
    double t1 = p.t;
    for (int it = 0; it < 30; ++it) {
      const DeformedD1 x = pair.a().d1(q.s, t1), z = pair.b().d1(q.sh, t1);
      Eigen::Matrix3d J;
      J << z.X0, z.X1, z.U - x.U;
      const Vec3 d = J.partialPivLu().solve(x.X - z.X);
      q.sh += Vec2(d(0), d(1));
      t1 += d(2);
    }
    (void)y;
    EXPECT_NEAR((t1 - p.t) / 1e-6, p.inwardSlope, 1e-4 * std::abs(p.inwardSlope));
  }
  // End velocity at t = 0.5 (a segment with ends on u1): finite differences and T_0.
  const double t = 0.5;
  const BoundaryCurve c = endCurve(pair, {0, 1});
  Sample q;
  q.s = Vec2(1, 0.5);
  q.sh = Vec2(0.3, -0.2);
  // Start from a point of the analytic circle on x = 1: y = sqrt(rho^2 - (1 - xc)^2).
  const double xc = -0.5 + 3 * t, y0 = std::sqrt(sc.rho * sc.rho - (1 - xc) * (1 - xc));
  q.s = Vec2(1, y0);
  ASSERT_TRUE(pair.projectOnto(1, Vec3(1, y0, 0), t, q.sh));
  ASSERT_TRUE(solveEnd(pair, t, {0, 1}, q, 1e-13));
  EXPECT_NEAR(q.s.y(), y0, 1e-9);
  double dw;
  Vec2 dsh;
  ASSERT_TRUE(endVelocity(pair, t, {0, 1}, q, dw, dsh));
  Sample qa = q, qb = q;
  const double h = 1e-5;
  ASSERT_TRUE(solveEnd(pair, t + h, {0, 1}, qa, 1e-14));
  ASSERT_TRUE(solveEnd(pair, t - h, {0, 1}, qb, 1e-14));
  EXPECT_NEAR((qa.s.y() - qb.s.y()) / (2 * h), dw, 1e-6 * (1 + std::abs(dw)));
  EXPECT_NEAR((qa.sh - qb.sh).x() / (2 * h), dsh.x(), 1e-6 * (1 + dsh.norm()));
  // Analytic: y = sqrt(rho^2 - (1 - xc)^2), dy/dt = 3 (1 - xc) / y.
  EXPECT_NEAR(dw, 3 * (1 - xc) / y0, 1e-9);
  // T_0-type field on the iso-line u = 1 (running along v = s1): the s0-iso curve's tangent
  // T_1 = (0, T^{0^1^d}, T^{11^d}, -T^{10^d}, T^{10^1^}): dw/dt = T^{0^1^d} / T^{10^1^}.
  const DeformedD1 x = pair.a().d1(q.s, t), z = pair.b().d1(q.sh, t);
  const Vec3 dU = z.U - x.U;
  auto triple = [](const Vec3& a, const Vec3& b, const Vec3& cc) { return a.dot(b.cross(cc)); };
  EXPECT_NEAR(triple(z.X0, z.X1, dU) / triple(x.X1, z.X0, z.X1), dw, 1e-9 * (1 + std::abs(dw)));
  (void)c;
}

}  // namespace
}  // namespace tracer
