// Degenerate transitions (degenerate.h) against exact answers: a monkey saddle through a plane
// (three curves before and after, six branches at the event), a torus lowered flat onto a plane
// (a contact along a circle; two circles after it, of radii R -+ sqrt(r^2 - h^2)), a parabolic
// point (z = x^2 + y^4 against a rising plane: one loop born), and coplanar patches that touch
// over an area (a 'degenerate' event with its time and place, and no curves either side); a
// cylinder patch lowered onto a plane (a contact along a line whose ends are boundary
// tangencies at the same time: two segments after it).
#include <gtest/gtest.h>

#include <algorithm>

#include <BRepBuilderAPI_MakeFace.hxx>
#include <Geom_BezierSurface.hxx>
#include <Geom_CylindricalSurface.hxx>
#include <TColgp_Array2OfPnt.hxx>
#include <chrono>
#include <cmath>
#include <string>

#include "scenarios.h"
#include "tracer/track/degenerate.h"
#include "tracer/track/tracker.h"

namespace tracer {
namespace {

using scenarios::MonkeySaddleThroughPlane;
using scenarios::TorusFlatOnPlane;

double seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

const Event* onlyDegenerate(const TrackResult& res) {
  const Event* found = nullptr;
  int n = 0;
  for (const Event& e : res.events)
    if (e.kind == "degenerate") {
      found = &e;
      ++n;
    }
  return n == 1 ? found : nullptr;
}

// A degenerate point event at t = 0 with this detail, branch count and curves either side.
void expectPointEvent(const Event& e, const std::string& detail, int branches, int before, int after) {
  EXPECT_LT(std::abs(e.time), 1e-12);
  EXPECT_EQ(e.branches, branches);
  EXPECT_EQ(e.detail, detail);
  EXPECT_EQ(e.curvesBefore, before);
  EXPECT_EQ(e.curvesAfter, after);
}

TEST(TrackDegenerate, FacesAreTheExactPolynomials) {
  // The Bezier patches of the scenarios against their formulas.
  const Surface saddle = Surface::fromFace(scenarios::makeMonkeySaddleFace(1));
  const Surface valley = Surface::fromFace(scenarios::makeQuarticValleyFace(1));
  for (const Surface* s : {&saddle, &valley}) {
    const ParamBox& b = s->box();
    for (int i = 0; i <= 10; ++i)
      for (int j = 0; j <= 10; ++j) {
        const Vec3 p = s->point(Vec2(b.u0 + b.extent(0) * i / 10, b.v0 + b.extent(1) * j / 10));
        const double z = s == &saddle ? MonkeySaddleThroughPlane::f(p.x(), p.y())
                                      : p.x() * p.x() + std::pow(p.y(), 4);
        EXPECT_NEAR(p.z(), z, 1e-14);
      }
  }
}

TEST(TrackDegenerate, MonkeySaddleThroughPlane) {
  const MonkeySaddleThroughPlane sc;
  const auto start = std::chrono::steady_clock::now();
  Tracker tracker(sc.saddle(), sc.plane(), -1.0, 1.0);
  const std::vector<double> times = {-1.0, -0.5, -0.1, 0.0, 0.1, 0.5, 1.0};
  const TrackResult res = tracker.run(times);
  const double elapsed = seconds(start);
  // One transition point, degenerate, at the origin at t = 0.
  ASSERT_EQ(res.transitions.size(), 1u);
  const TransitionPoint& p = res.transitions[0];
  EXPECT_EQ(p.type, TransitionType::Degenerate);
  EXPECT_EQ(p.dimension, 0);
  EXPECT_LT(std::abs(p.t), 1e-12);
  EXPECT_LT(p.point.norm(), 1e-6);
  // Brute force: f = x^3 - 3xy^2 changes sign six times round any circle about the origin
  // (cos 3 theta); the point's branch count must say the same.
  int changes = 0;
  for (int k = 0; k < 360; ++k) {
    const double a = 2 * M_PI * (k + 0.5) / 360, b = 2 * M_PI * (k + 1.5) / 360;
    changes += MonkeySaddleThroughPlane::f(0.1 * std::cos(a), 0.1 * std::sin(a)) *
                           MonkeySaddleThroughPlane::f(0.1 * std::cos(b), 0.1 * std::sin(b)) < 0
                   ? 1
                   : 0;
  }
  EXPECT_EQ(changes, 6);
  EXPECT_EQ(p.branches, changes);
  // The event.
  const Event* e = onlyDegenerate(res);
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(res.events.size(), 1u);
  EXPECT_LT(std::abs(e->time), 1e-12);
  EXPECT_LT(e->point.norm(), 1e-6);
  EXPECT_EQ(e->detail, "monkey_saddle");
  EXPECT_EQ(e->branches, 6);
  EXPECT_EQ(e->dimension, 0);
  // Curves before and after against the section x^3 - 3xy^2 = t/2 on [-1,1]^2, counted on a grid.
  const scenarios::GridCount before = scenarios::countPlanarSection(
      [&](double x, double y) { return MonkeySaddleThroughPlane::f(x, y) - MonkeySaddleThroughPlane::height(-e->offset); }, 1, 801);
  const scenarios::GridCount after = scenarios::countPlanarSection(
      [&](double x, double y) { return MonkeySaddleThroughPlane::f(x, y) - MonkeySaddleThroughPlane::height(e->offset); }, 1, 801);
  ASSERT_TRUE(before.ok && after.ok);
  EXPECT_EQ(e->curvesBefore, before.loops + before.segments);
  EXPECT_EQ(e->curvesAfter, after.loops + after.segments);
  EXPECT_EQ(before.segments, 3);
  EXPECT_EQ(after.segments, 3);
  double worst = 0;
  for (const Frame& f : res.frames) {
    const double c = MonkeySaddleThroughPlane::height(f.sampleTime);
    const scenarios::GridCount g = scenarios::countPlanarSection(
        [&](double x, double y) { return MonkeySaddleThroughPlane::f(x, y) - c; }, 1, 801);
    ASSERT_TRUE(g.ok);
    int segments = 0, loops = 0;
    for (const Loop& l : f.loops) {
      (l.closed ? loops : segments) += 1;
      for (const Sample& q : l.samples)
        worst = std::max({worst, std::abs(q.p.z() - MonkeySaddleThroughPlane::f(q.p.x(), q.p.y())),
                          std::abs(q.p.z() - c)});
    }
    EXPECT_EQ(segments, g.segments) << "t=" << f.time;
    EXPECT_EQ(loops, g.loops) << "t=" << f.time;
  }
  EXPECT_LT(worst, 1e-7);
  std::printf("[ monkey saddle ] event t=%.3g at |p|=%.2g, offset %.3g, %d -> %d curves, %d branches; "
              "deviation %.2g; %.3f s\n",
              e->time, e->point.norm(), e->offset, e->curvesBefore, e->curvesAfter, e->branches, worst, elapsed);
}

TEST(TrackDegenerate, TorusFlatOnPlaneMakesTwoCircles) {
  const TorusFlatOnPlane sc;
  const auto start = std::chrono::steady_clock::now();
  Tracker tracker(sc.torus(), sc.plane(), 0.0, 0.5);
  const std::vector<double> times = {0.0, 0.1, 0.2, 0.25, 0.3, 0.4, 0.5};
  const TrackResult res = tracker.run(times);
  const double elapsed = seconds(start);
  const Event* e = onlyDegenerate(res);
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(res.events.size(), 1u);
  EXPECT_NEAR(e->time, TorusFlatOnPlane::contact, 1e-9);
  EXPECT_EQ(e->dimension, 1);
  EXPECT_EQ(e->detail, "contact_curve");
  EXPECT_EQ(e->curvesBefore, 0);
  EXPECT_EQ(e->curvesAfter, 2);
  // The representative point lies on the contact circle (radius R, z = 0), and the set's box
  // spans it.
  EXPECT_NEAR(std::hypot(e->point.x(), e->point.y()), TorusFlatOnPlane::R, 1e-7);
  EXPECT_NEAR(e->point.z(), 0, 1e-9);
  for (int k = 0; k < 2; ++k) {
    EXPECT_LT(e->extentLo[k], -0.9 * TorusFlatOnPlane::R);
    EXPECT_GT(e->extentHi[k], 0.9 * TorusFlatOnPlane::R);
  }
  double worstRel = 0;
  for (const Frame& f : res.frames) {
    if (std::abs(f.time - TorusFlatOnPlane::contact) < 1e-12) {
      // At the contact's very time the frame is the contact set: points of the circle of
      // radius R on the plane, no curve (issue 24, item 3; it used to show the two circles of a
      // later time). A point within 1e-7 of both surfaces lies within sqrt(2 r 2e-7) of the
      // circle across it (the tube's height over the plane there), 1e-7 above the plane.
      EXPECT_TRUE(f.verified);
      EXPECT_TRUE(f.loops.empty());
      EXPECT_GE(f.points.size(), 16u);
      std::vector<double> angles;
      for (const Vec3& q : f.points) {
        EXPECT_LE(std::abs(q.z()), 1e-7);
        EXPECT_LE(std::abs(std::hypot(q.x(), q.y()) - TorusFlatOnPlane::R), std::sqrt(4 * TorusFlatOnPlane::r * 1e-7));
        angles.push_back(std::atan2(q.y(), q.x()));
      }
      std::sort(angles.begin(), angles.end());
      double gap = angles.empty() ? 2 * M_PI : angles.front() + 2 * M_PI - angles.back();
      for (size_t k = 1; k < angles.size(); ++k) gap = std::max(gap, angles[k] - angles[k - 1]);
      EXPECT_LT(gap, M_PI / 4);  // round the whole circle
      continue;
    }
    if (f.sampleTime < TorusFlatOnPlane::contact) {
      EXPECT_TRUE(f.loops.empty()) << "t=" << f.time;
      continue;
    }
    ASSERT_EQ(f.loops.size(), 2u) << "t=" << f.time;
    int inner = 0, outer = 0;
    for (const Loop& l : f.loops) {
      EXPECT_TRUE(l.closed);
      const double rho0 = std::hypot(l.samples[0].p.x(), l.samples[0].p.y());
      const int which = rho0 < TorusFlatOnPlane::R ? -1 : 1;
      (which < 0 ? inner : outer) += 1;
      const double exact = TorusFlatOnPlane::radius(f.sampleTime, which);
      for (const Sample& q : l.samples) {
        worstRel = std::max(worstRel, std::abs(std::hypot(q.p.x(), q.p.y()) - exact) / exact);
        EXPECT_LT(std::abs(q.p.z()), 1e-7);
      }
    }
    EXPECT_EQ(inner, 1);
    EXPECT_EQ(outer, 1);
  }
  EXPECT_LT(worstRel, 1e-7);
  std::printf("[ torus flat ] event t=%.17g (error %.2g), offset %.3g, circle radii worst relative error %.2g; "
              "%.3f s\n",
              e->time, std::abs(e->time - TorusFlatOnPlane::contact), e->offset, worstRel, elapsed);
}

TEST(TrackDegenerate, ParabolicPointCreatesALoop) {
  // z = x^2 + y^4 against the plane z = t rising through it: at t = 0 a minimum whose Hessian
  // diag(2, 0) is singular; after it the loop x^2 + y^4 = t.
  auto valley = std::make_shared<DeformingSurface>(Surface::fromFace(scenarios::makeQuarticValleyFace(1)),
                                                   makeStaticField());
  auto plane = std::make_shared<DeformingSurface>(Surface::fromFace(scenarios::makeSquarePlaneFace(2, 0)),
                                                  makeTranslationField(Vec3(0, 0, 1)));
  const auto start = std::chrono::steady_clock::now();
  Tracker tracker(valley, plane, -0.5, 0.5);
  const TrackResult res = tracker.run({-0.5, -0.1, 0.1, 0.3, 0.5});
  const double elapsed = seconds(start);
  ASSERT_EQ(res.transitions.size(), 1u);
  EXPECT_EQ(res.transitions[0].type, TransitionType::Degenerate);
  const Event* e = onlyDegenerate(res);
  ASSERT_NE(e, nullptr);
  EXPECT_LT(e->point.norm(), 1e-4);
  expectPointEvent(*e, "create", 0, 0, 1);
  double worst = 0;
  for (const Frame& f : res.frames) {
    const double c = f.sampleTime;
    ASSERT_EQ(f.loops.size(), c > 0 ? 1u : 0u) << "t=" << f.time;
    for (const Loop& l : f.loops) {
      EXPECT_TRUE(l.closed);
      double xmax = 0, ymax = 0;
      for (const Sample& q : l.samples) {
        worst = std::max({worst, std::abs(q.p.x() * q.p.x() + std::pow(q.p.y(), 4) - c), std::abs(q.p.z() - c)});
        xmax = std::max(xmax, std::abs(q.p.x()));
        ymax = std::max(ymax, std::abs(q.p.y()));
      }
      // The loop goes round the origin: out to sqrt(c) in x and c^(1/4) in y (to the sampling).
      EXPECT_NEAR(xmax, std::sqrt(c), 0.05 * std::sqrt(c));
      EXPECT_NEAR(ymax, std::pow(c, 0.25), 0.05 * std::pow(c, 0.25));
    }
  }
  EXPECT_LT(worst, 1e-7);
  // Backwards in time the loop shrinks into the point.
  Tracker back(valley, plane, 0.5, -0.5);
  const TrackResult rb = back.run({0.5, 0.1, -0.1, -0.5});
  const Event* eb = onlyDegenerate(rb);
  ASSERT_NE(eb, nullptr);
  EXPECT_LT(std::abs(eb->time), 1e-12);
  EXPECT_EQ(eb->detail, "annihilate");
  EXPECT_EQ(eb->curvesBefore, 1);
  EXPECT_EQ(eb->curvesAfter, 0);
  for (const Frame& f : rb.frames) EXPECT_EQ(f.loops.size(), f.sampleTime > 0 ? 1u : 0u) << "t=" << f.time;
  std::printf("[ parabolic ] event t=%.3g at |p|=%.2g, offset %.3g, %d -> %d; deviation %.2g; %.3f s\n", e->time,
              e->point.norm(), e->offset, e->curvesBefore, e->curvesAfter, worst, elapsed);
}

TEST(TrackDegenerate, CuspOfTheHeightChangesNothing) {
  // z = x^2 + 2y^3 on [-1, 1]^2 (exact: a Bezier patch of degrees 2 and 3, poles the blossoms)
  // against the plane z = t: at t = 0 a parabolic point through which one arc passes; the
  // section is one segment on either side (counted on a grid), and no edge or corner of the
  // patch meets the plane at a tangency for |t| <= 0.5.
  TColgp_Array2OfPnt poles(1, 3, 1, 4);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 4; ++j)
      poles(i + 1, j + 1) = gp_Pnt(-1 + i, (2 * j - 3) / 3.0, (i == 1 ? -1 : 1) + 2.0 * ((3 - j) % 2 ? -1 : 1));
  Handle(Geom_BezierSurface) bez = new Geom_BezierSurface(poles);
  auto cusp = std::make_shared<DeformingSurface>(Surface::fromFace(BRepBuilderAPI_MakeFace(bez, 1e-9).Face()),
                                                 makeStaticField());
  auto plane = std::make_shared<DeformingSurface>(Surface::fromFace(scenarios::makeSquarePlaneFace(2, 0)),
                                                  makeTranslationField(Vec3(0, 0, 1)));
  auto f = [](double x, double y) { return x * x + 2 * y * y * y; };
  Tracker tracker(cusp, plane, -0.5, 0.5);
  const TrackResult res = tracker.run({-0.5, -0.1, 0.1, 0.5});
  ASSERT_EQ(res.transitions.size(), 1u);
  EXPECT_EQ(res.transitions[0].type, TransitionType::Degenerate);
  const Event* e = onlyDegenerate(res);
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(res.events.size(), 1u);
  EXPECT_LT(e->point.norm(), 1e-4);
  expectPointEvent(*e, "no_change", 2, 1, 1);
  double worst = 0;
  for (const Frame& fr : res.frames) {
    const double c = fr.sampleTime;
    const scenarios::GridCount g = scenarios::countPlanarSection([&](double x, double y) { return f(x, y) - c; }, 1, 801);
    ASSERT_TRUE(g.ok);
    int segments = 0, loops = 0;
    for (const Loop& l : fr.loops) {
      (l.closed ? loops : segments) += 1;
      for (const Sample& q : l.samples) worst = std::max({worst, std::abs(q.p.z() - f(q.p.x(), q.p.y())), std::abs(q.p.z() - c)});
    }
    EXPECT_EQ(segments, g.segments) << "t=" << fr.time;
    EXPECT_EQ(loops, g.loops) << "t=" << fr.time;
  }
  EXPECT_LT(worst, 1e-7);
}

TEST(TrackDegenerate, DegenerateSaddleSwitchesTwoArcs) {
  // z = x^2 - y^4 / 2 on [-1, 1]^2 (Bezier degrees 2 and 4) against the plane z = t: at t = 0 a
  // saddle whose Hessian diag(2, 0) is singular. Before it the section is two arcs opening up
  // and down, after it two arcs opening left and right (counted on a grid): a switch.
  TColgp_Array2OfPnt poles(1, 3, 1, 5);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 5; ++j)
      poles(i + 1, j + 1) = gp_Pnt(-1 + i, -1 + 0.5 * j, (i == 1 ? -1 : 1) - 0.5 * (j % 2 ? -1 : 1));
  Handle(Geom_BezierSurface) bez = new Geom_BezierSurface(poles);
  auto saddle = std::make_shared<DeformingSurface>(Surface::fromFace(BRepBuilderAPI_MakeFace(bez, 1e-9).Face()),
                                                   makeStaticField());
  auto plane = std::make_shared<DeformingSurface>(Surface::fromFace(scenarios::makeSquarePlaneFace(2, 0)),
                                                  makeTranslationField(Vec3(0, 0, 1)));
  auto f = [](double x, double y) { return x * x - 0.5 * std::pow(y, 4); };
  Tracker tracker(saddle, plane, -0.3, 0.3);
  const TrackResult res = tracker.run({-0.3, -0.05, 0.05, 0.3});
  ASSERT_EQ(res.transitions.size(), 1u);
  const Event* e = onlyDegenerate(res);
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(res.events.size(), 1u);
  expectPointEvent(*e, "switch", 4, 2, 2);
  double worst = 0;
  for (const Frame& fr : res.frames) {
    const double c = fr.sampleTime;
    const scenarios::GridCount g = scenarios::countPlanarSection([&](double x, double y) { return f(x, y) - c; }, 1, 801);
    ASSERT_TRUE(g.ok);
    EXPECT_EQ(g.segments, 2);
    int segments = 0, loops = 0;
    for (const Loop& l : fr.loops) {
      (l.closed ? loops : segments) += 1;
      // Before: each arc stays above or below y = 0; after: left or right of x = 0.
      double lo = 1e9, hi = -1e9;
      for (const Sample& q : l.samples) {
        worst = std::max({worst, std::abs(q.p.z() - f(q.p.x(), q.p.y())), std::abs(q.p.z() - c)});
        const double side = c < 0 ? q.p.y() : q.p.x();
        lo = std::min(lo, side);
        hi = std::max(hi, side);
      }
      EXPECT_GT(lo * hi, 0) << "t=" << fr.time;
    }
    EXPECT_EQ(segments, g.segments) << "t=" << fr.time;
    EXPECT_EQ(loops, g.loops) << "t=" << fr.time;
  }
  EXPECT_LT(worst, 1e-7);
}

TEST(TrackDegenerate, CoplanarPatchesReportAnAreaContact) {
  // A square [-1,1]^2 at z = 1 - t lowered onto the static [-0.5,1.5]^2 at z = 0: at t = 1 they
  // coincide over [-0.5,1]^2; before and after they do not meet.
  auto upper = std::make_shared<DeformingSurface>(
      Surface::fromFace(scenarios::makeRectPlaneFace(-1, 1, -1, 1, 1)), makeTranslationField(Vec3(0, 0, -1)));
  auto lower = std::make_shared<DeformingSurface>(
      Surface::fromFace(scenarios::makeRectPlaneFace(-0.5, 1.5, -0.5, 1.5, 0)), makeStaticField());
  const auto start = std::chrono::steady_clock::now();
  Tracker tracker(upper, lower, 0.0, 2.0);
  const TrackResult res = tracker.run({0.0, 0.5, 1.0, 1.5, 2.0});
  const double elapsed = seconds(start);
  const Event* e = onlyDegenerate(res);
  ASSERT_NE(e, nullptr);
  EXPECT_NEAR(e->time, 1.0, 1e-12);
  EXPECT_EQ(e->dimension, 2);
  EXPECT_EQ(e->detail, "contact_area");
  EXPECT_NEAR(e->point.z(), 0, 1e-12);
  // The location lies in the common area, and so does the set's box.
  for (int k = 0; k < 2; ++k) {
    EXPECT_GE(e->point[k], -0.5 - 1e-9);
    EXPECT_LE(e->point[k], 1 + 1e-9);
    EXPECT_GE(e->extentLo[k], -0.5 - 1e-9);
    EXPECT_LE(e->extentHi[k], 1 + 1e-9);
    EXPECT_GT(e->extentHi[k] - e->extentLo[k], 0.5);
  }
  for (const Frame& f : res.frames) EXPECT_TRUE(f.loops.empty()) << "t=" << f.time;
  std::printf("[ coplanar ] event t=%.17g at (%.3g, %.3g, %.3g), box (%.3g, %.3g)-(%.3g, %.3g); %.3f s\n", e->time,
              e->point.x(), e->point.y(), e->point.z(), e->extentLo.x(), e->extentLo.y(), e->extentHi.x(),
              e->extentHi.y(), elapsed);
}

TEST(TrackDegenerate, CylinderLoweredOntoAPlaneTouchesAlongALine) {
  // The cylinder x^2 + (z - 1.2 + t)^2 = 1 (axis along y, the patch theta in [pi/2 -+ 1] round
  // its bottom, y in [-1, 1]) lowered onto z = 0: at t = 0.2 it touches along the line x = 0,
  // whose ends are tangencies of the patch's edges y = -+1 at the same time; after it, two
  // segments x = -+sqrt(1 - (1.2 - t)^2) from y = -1 to y = 1.
  Handle(Geom_CylindricalSurface) c =
      new Geom_CylindricalSurface(gp_Ax3(gp_Pnt(0, 0, 1.2), gp::DY(), gp::DX()), 1.0);
  const TopoDS_Face face = BRepBuilderAPI_MakeFace(c, M_PI / 2 - 1, M_PI / 2 + 1, -1, 1, 1e-9).Face();
  auto cylinder = std::make_shared<DeformingSurface>(Surface::fromFace(face), makeTranslationField(Vec3(0, 0, -1)));
  auto plane = std::make_shared<DeformingSurface>(Surface::fromFace(scenarios::makeSquarePlaneFace(3, 0)),
                                                  makeStaticField());
  const auto start = std::chrono::steady_clock::now();
  Tracker tracker(cylinder, plane, 0.0, 0.5);
  const TrackResult res = tracker.run({0.0, 0.1, 0.3, 0.4, 0.5});
  const double elapsed = seconds(start);
  ASSERT_EQ(res.events.size(), 1u);  // the edges' tangencies are part of the contact
  const Event& e = res.events[0];
  EXPECT_EQ(e.kind, "degenerate");
  EXPECT_EQ(e.detail, "contact_curve");
  EXPECT_EQ(e.dimension, 1);
  EXPECT_NEAR(e.time, 0.2, 1e-12);
  EXPECT_NEAR(e.point.x(), 0, 1e-9);
  EXPECT_NEAR(e.point.z(), 0, 1e-9);
  EXPECT_EQ(e.curvesBefore, 0);
  EXPECT_EQ(e.curvesAfter, 2);
  double worst = 0;
  for (const Frame& f : res.frames) {
    if (f.sampleTime < 0.2) {
      EXPECT_TRUE(f.loops.empty());
      continue;
    }
    ASSERT_EQ(f.loops.size(), 2u) << "t=" << f.time;
    const double x = std::sqrt(1 - std::pow(1.2 - f.sampleTime, 2));
    double sides = 0;
    for (const Loop& l : f.loops) {
      EXPECT_FALSE(l.closed);
      sides += l.samples[0].p.x() > 0 ? 1 : -1;
      for (const Sample& q : l.samples) worst = std::max({worst, std::abs(std::abs(q.p.x()) - x), std::abs(q.p.z())});
      // From one edge of the patch to the other.
      EXPECT_NEAR(std::abs(l.samples.front().p.y()), 1, 1e-9);
      EXPECT_NEAR(std::abs(l.samples.back().p.y()), 1, 1e-9);
      EXPECT_LT(l.samples.front().p.y() * l.samples.back().p.y(), 0);
    }
    EXPECT_EQ(sides, 0);  // one on each side
  }
  EXPECT_LT(worst, 1e-7);
  std::printf("[ cylinder on plane ] event t=%.17g, offset %.3g; deviation %.2g; %.3f s\n", e.time, e.offset, worst,
              elapsed);
}

}  // namespace
}  // namespace tracer
