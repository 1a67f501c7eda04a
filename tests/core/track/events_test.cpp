// Tracking through topological events, against exact answers: the torus through the plane
// over [0, 1] (forwards and backwards, frames 1e-5 from each event), a torus at a small tilt
// (a loop splits into two concentric loops), and two spheres passing through each other.
#include <gtest/gtest.h>

#include <BRepPrimAPI_MakeSphere.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>

#include <algorithm>
#include <cmath>

#include "scenarios.h"
#include "tracer/track/tracker.h"

namespace tracer {
namespace {

using scenarios::TorusThroughPlane;

bool nearAny(double t, const std::vector<double>& events) {
  return std::any_of(events.begin(), events.end(), [&](double e) { return std::abs(t - e) < 1e-9; });
}

// 1001 frames on [0,1] and frames 1e-5 either side of every event, in the run's direction.
std::vector<double> framesWithEvents(const std::vector<double>& events, bool forward) {
  std::vector<double> times;
  for (int i = 0; i <= 1000; ++i) times.push_back(i / 1000.0);
  for (double e : events)
    for (double d : {-1e-5, 1e-5}) times.push_back(e + d);
  std::sort(times.begin(), times.end());
  if (!forward) std::reverse(times.begin(), times.end());
  return times;
}

void checkTorusRun(bool forward) {
  const TorusThroughPlane sc;
  const std::vector<double> exact = {0.075, 0.425, 0.575, 0.925};
  Tracker tracker(sc.torus(), sc.plane(), forward ? 0.0 : 1.0, forward ? 1.0 : 0.0);
  const TrackResult res = tracker.run(framesWithEvents(exact, forward));
  const std::vector<std::string> kinds = forward ? std::vector<std::string>{"create", "split", "merge", "annihilate"}
                                                 : std::vector<std::string>{"create", "split", "merge", "annihilate"};
  ASSERT_EQ(res.events.size(), 4u);
  for (int k = 0; k < 4; ++k) {
    const int i = forward ? k : 3 - k;
    EXPECT_NEAR(res.events[k].time, exact[i], 1e-9);
    EXPECT_EQ(res.events[k].kind, kinds[k]) << "event " << k;
  }
  double worst = 0;
  for (const Frame& f : res.frames) {
    if (!nearAny(f.time, exact))
      EXPECT_EQ(static_cast<int>(f.loops.size()), TorusThroughPlane::loopCount(f.time)) << "t=" << f.time;
    const scenarios::Torus torus = sc.torusAt(f.sampleTime);
    for (const Loop& l : f.loops) {
      EXPECT_TRUE(l.closed);
      for (const Sample& q : l.samples) worst = std::max({worst, torus.distance(q.p), std::abs(q.p.z())});
    }
  }
  EXPECT_LE(worst, 1e-7);
}

TEST(TrackEvents, TorusThroughPlaneForwards) { checkTorusRun(true); }
TEST(TrackEvents, TorusThroughPlaneBackwardsMirrorsTheEvents) { checkTorusRun(false); }

TEST(TrackEvents, RunsThatStartOrEndAtAnEvent) {
  // Seeding at an event's time is degenerate: the run seeds just before and applies the event
  // first; a frame at a creation's or an annihilation's very time shows the contact point (in
  // Frame::points) and no loop.
  const TorusThroughPlane sc;
  struct Case {
    double t0, t1;
    std::vector<std::string> kinds;
    size_t firstLoops, lastLoops;
  };
  for (const Case& c : {Case{0.075, 0.5, {"create", "split"}, 0, 2}, Case{0.0, 0.925, {"create", "split", "merge", "annihilate"}, 0, 0},
                        Case{0.925, 0.2, {"create", "split", "merge"}, 0, 1}}) {
    Tracker tracker(sc.torus(), sc.plane(), c.t0, c.t1);
    const TrackResult res = tracker.run(tracker.evenTimes(11));
    std::vector<std::string> kinds;
    for (const Event& e : res.events) kinds.push_back(e.kind);
    EXPECT_EQ(kinds, c.kinds) << c.t0 << " -> " << c.t1;
    EXPECT_EQ(res.frames.front().loops.size(), c.firstLoops);
    EXPECT_EQ(res.frames.back().loops.size(), c.lastLoops);
    // The run's ends at 0.075 and 0.925 are events: their frames hold the contact point.
    for (const Frame* f : {&res.frames.front(), &res.frames.back()}) {
      const bool atEvent = std::abs(f->time - 0.075) < 1e-12 || std::abs(f->time - 0.925) < 1e-12;
      EXPECT_EQ(f->points.size(), atEvent ? 1u : 0u) << f->time;
      EXPECT_EQ(f->sampleTime, f->time);
    }
    for (const Frame& f : res.frames) {
      const scenarios::Torus torus = sc.torusAt(f.sampleTime);
      for (const Loop& l : f.loops)
        for (const Sample& q : l.samples) ASSERT_LE(torus.distance(q.p), 1e-7);
    }
  }
}

TEST(TrackEvents, SmallTiltSplitsIntoConcentricLoops) {
  // Tilt 5 degrees: R sin a = 0.1743 < r, so between the saddles the section is two loops, one
  // inside the other. Critical heights -R sin a - r, R sin a - r, -R sin a + r, R sin a + r.
  const double a = 5 * M_PI / 180, R = 2, r = 0.7;
  const Vec3 axis(0, -std::sin(a), std::cos(a));
  auto torus = std::make_shared<DeformingSurface>(
      Surface::fromFace(scenarios::makeTorusFace(Vec3(0, 0, 2), axis, R, r)), makeTranslationField(Vec3(0, 0, -4)));
  auto plane = std::make_shared<DeformingSurface>(Surface::fromFace(scenarios::makeSquarePlaneFace(4, 0)),
                                                  makeStaticField());
  std::vector<double> exact;
  for (double h : {-R * std::sin(a) - r, R * std::sin(a) - r, -R * std::sin(a) + r, R * std::sin(a) + r})
    exact.push_back((2 + h) / 4);
  Tracker tracker(torus, plane, 0.0, 1.0);
  const TrackResult res = tracker.run(framesWithEvents(exact, true));
  ASSERT_EQ(res.events.size(), 4u);
  const char* kinds[4] = {"create", "split", "merge", "annihilate"};
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR(res.events[k].time, exact[k], 1e-9);
    EXPECT_EQ(res.events[k].kind, kinds[k]);
  }
  for (const Frame& f : res.frames) {
    if (nearAny(f.time, exact)) continue;
    const int expected = f.time < exact[0] || f.time > exact[3] ? 0 : (f.time > exact[1] && f.time < exact[2] ? 2 : 1);
    ASSERT_EQ(static_cast<int>(f.loops.size()), expected) << "t=" << f.time;
    if (expected == 2) {
      // Concentric: one loop's samples all lie inside the other's radius about the axis.
      double rmax[2] = {0, 0}, rmin[2] = {1e9, 1e9};
      for (int k = 0; k < 2; ++k) {
        for (const Sample& q : f.loops[k].samples) {
          const double rho = std::hypot(q.p.x(), q.p.y());
          rmax[k] = std::max(rmax[k], rho);
          rmin[k] = std::min(rmin[k], rho);
        }
      }
      EXPECT_TRUE(rmax[0] < rmin[1] || rmax[1] < rmin[0]) << "t=" << f.time;
    }
    const scenarios::Torus exactTorus{Vec3(0, 0, 2 - 4 * f.sampleTime), axis, R, r};
    for (const Loop& l : f.loops)
      for (const Sample& q : l.samples) ASSERT_LE(exactTorus.distance(q.p), 1e-7);
  }
}

TEST(TrackEvents, SteepTiltStartsWithALoopAndSplits) {
  // Tilt 60 degrees: the critical heights are -R sin a -+ r = -2.432, -1.032 and 1.032, 2.432
  // relative to the centre; the plane sweeps -2..2, so a loop exists at t = 0 (seeded by IntSS),
  // splits at -1.032 and merges at +1.032, and one loop is left at t = 1.
  const double a = 60 * M_PI / 180, R = 2, r = 0.7;
  const Vec3 axis(0, -std::sin(a), std::cos(a));
  auto torus = std::make_shared<DeformingSurface>(
      Surface::fromFace(scenarios::makeTorusFace(Vec3(0, 0, 2), axis, R, r)), makeTranslationField(Vec3(0, 0, -4)));
  auto plane = std::make_shared<DeformingSurface>(Surface::fromFace(scenarios::makeSquarePlaneFace(4, 0)),
                                                  makeStaticField());
  const std::vector<double> exact = {(2 - R * std::sin(a) + r) / 4, (2 + R * std::sin(a) - r) / 4};
  Tracker tracker(torus, plane, 0.0, 1.0);
  const TrackResult res = tracker.run(framesWithEvents(exact, true));
  ASSERT_EQ(res.events.size(), 2u);
  EXPECT_EQ(res.events[0].kind, "split");
  EXPECT_EQ(res.events[1].kind, "merge");
  for (int k = 0; k < 2; ++k) EXPECT_NEAR(res.events[k].time, exact[k], 1e-9);
  for (const Frame& f : res.frames) {
    if (nearAny(f.time, exact)) continue;
    EXPECT_EQ(f.loops.size(), (f.time > exact[0] && f.time < exact[1]) ? 2u : 1u) << "t=" << f.time;
    const scenarios::Torus exactTorus{Vec3(0, 0, 2 - 4 * f.sampleTime), axis, R, r};
    for (const Loop& l : f.loops)
      for (const Sample& q : l.samples) ASSERT_LE(exactTorus.distance(q.p), 1e-7);
  }
}

TEST(TrackEvents, PlaneMorphingUpThroughAStaticTorus) {
  // The plane z = 0 morphs into z = 4 (same square) through the static torus of the scenario
  // at its t = 0 position: it meets the torus at relative height 4t - 2, so the events come at
  // the scenario's times, in the same order.
  const TorusThroughPlane sc;
  const Surface lower = Surface::fromFace(scenarios::makeSquarePlaneFace(4, 0));
  const Surface upper = Surface::fromFace(scenarios::makeSquarePlaneFace(4, 4));
  auto plane = std::make_shared<DeformingSurface>(lower, makeMorphField(lower, upper));
  auto torus = std::make_shared<DeformingSurface>(Surface::fromFace(sc.torusFace()), makeStaticField());
  const std::vector<double> exact = {0.075, 0.425, 0.575, 0.925};
  Tracker tracker(plane, torus, 0.0, 1.0);
  const TrackResult res = tracker.run(framesWithEvents(exact, true));
  ASSERT_EQ(res.events.size(), 4u);
  const char* kinds[4] = {"create", "split", "merge", "annihilate"};
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR(res.events[k].time, exact[k], 1e-9);
    EXPECT_EQ(res.events[k].kind, kinds[k]);
  }
  const scenarios::Torus still = sc.torusAt(0);
  for (const Frame& f : res.frames) {
    if (!nearAny(f.time, exact))
      EXPECT_EQ(static_cast<int>(f.loops.size()), TorusThroughPlane::loopCount(f.time)) << "t=" << f.time;
    for (const Loop& l : f.loops) {
      for (const Sample& q : l.samples) {
        ASSERT_LE(still.distance(q.p), 1e-7);
        ASSERT_NEAR(q.p.z(), 4 * f.sampleTime, 1e-7);
      }
    }
  }
}

TEST(TrackEvents, TwoSpheresPassingThroughEachOther) {
  // A static unit sphere at the origin; a sphere of radius 0.5 moves from (-2,0,0) to (2,0,0).
  // Centre distance d(t) = |4t - 2|: external tangency at d = 1.5, internal at d = 0.5.
  auto sphere = [](const Vec3& c, double r) {
    BRepPrimAPI_MakeSphere mk(gp_Pnt(c.x(), c.y(), c.z()), r);
    TopExp_Explorer it(mk.Shape(), TopAbs_FACE);
    return Surface::fromFace(TopoDS::Face(it.Current()));
  };
  auto a = std::make_shared<DeformingSurface>(sphere(Vec3::Zero(), 1.0), makeStaticField());
  auto b = std::make_shared<DeformingSurface>(sphere(Vec3(-2, 0, 0), 0.5), makeTranslationField(Vec3(4, 0, 0)));
  const std::vector<double> exact = {(2 - 1.5) / 4, (2 - 0.5) / 4, (2 + 0.5) / 4, (2 + 1.5) / 4};
  Tracker tracker(a, b, 0.0, 1.0);
  std::vector<double> times;
  for (int i = 0; i <= 200; ++i) times.push_back(i / 200.0);
  for (double e : exact) times.push_back(e + 1e-5);
  std::sort(times.begin(), times.end());
  const TrackResult res = tracker.run(times);
  ASSERT_EQ(res.events.size(), 4u);
  const char* kinds[4] = {"create", "annihilate", "create", "annihilate"};
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR(res.events[k].time, exact[k], 1e-9);
    EXPECT_EQ(res.events[k].kind, kinds[k]);
  }
  for (const Frame& f : res.frames) {
    if (nearAny(f.time, exact)) continue;
    const double d = std::abs(4 * f.time - 2);
    EXPECT_EQ(f.loops.size(), (d > 0.5 && d < 1.5) ? 1u : 0u) << "t=" << f.time;
    const Vec3 cb(-2 + 4 * f.sampleTime, 0, 0);
    for (const Loop& l : f.loops) {
      for (const Sample& q : l.samples) {
        EXPECT_NEAR(q.p.norm(), 1.0, 1e-7);
        EXPECT_NEAR((q.p - cb).norm(), 0.5, 1e-7);
      }
    }
  }
}

}  // namespace
}  // namespace tracer
