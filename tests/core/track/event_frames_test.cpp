// Frames at an event's very time (issue 24, case 3). Such a frame used to show the curves just
// after the event (sampleTime = time + offset), off both surfaces at the frame's own time by up
// to 1e-3. Now every frame's samples lie on both surfaces at the frame's time: at a creation or
// annihilation the curve is the contact point itself (Frame::points, no loop), at a split or a
// merge the curves pass through the saddle point. The truth is closed form: the torus-through-
// plane scenario's four event times and exact distances to both surfaces.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "scenarios.h"
#include "tracer/track/tracker.h"

namespace tracer {
namespace {

TEST(EventFrames, TorusThroughPlaneAtItsExactEventTimes) {
  const scenarios::TorusThroughPlane sc;
  const std::vector<double> events = {0.075, 0.425, 0.575, 0.925};  // create, split, merge, annihilate
  for (bool forward : {true, false}) {
    Tracker tracker(sc.plane(), sc.torus(), forward ? 0 : 1, forward ? 1 : 0);
    std::vector<double> times = tracker.evenTimes(11);
    times.insert(times.end(), events.begin(), events.end());
    std::sort(times.begin(), times.end());
    if (!forward) std::reverse(times.begin(), times.end());
    const TrackResult res = tracker.run(times);
    ASSERT_EQ(res.events.size(), 4u);
    EXPECT_EQ(res.stats.fallbacks, 0);
    for (const Frame& f : res.frames) {
      SCOPED_TRACE("t=" + std::to_string(f.time) + (forward ? " forward" : " backward"));
      EXPECT_TRUE(f.verified);
      EXPECT_EQ(f.sampleTime, f.time);
      double worst = 0;
      for (const Loop& l : f.loops)
        for (const Sample& q : l.samples)
          worst = std::max({worst, sc.planeDistance(q.p), sc.torusAt(f.time).distance(q.p)});
      EXPECT_LE(worst, 1e-7);
      const auto at = std::find_if(events.begin(), events.end(), [&](double e) { return std::abs(e - f.time) < 1e-12; });
      if (at == events.end()) {
        EXPECT_TRUE(f.points.empty());
        EXPECT_EQ(static_cast<int>(f.loops.size()), scenarios::TorusThroughPlane::loopCount(f.time));
        continue;
      }
      const Event& e = *std::min_element(res.events.begin(), res.events.end(), [&](const Event& a, const Event& b) {
        return std::abs(a.time - f.time) < std::abs(b.time - f.time);
      });
      ASSERT_NEAR(e.time, f.time, 1e-9);
      if (e.kind == "create" || e.kind == "annihilate") {
        // The contact point, and no loop (the torus's lowest or highest point on the plane).
        EXPECT_TRUE(f.loops.empty());
        ASSERT_EQ(f.points.size(), 1u);
        EXPECT_LE((f.points[0] - e.point).norm(), 1e-9);
        EXPECT_LE(std::abs(f.points[0].z()), 1e-9);
        EXPECT_LE(sc.torusAt(f.time).distance(f.points[0]), 1e-9);
      } else {
        // The curves pass through the saddle point: a sample next to it (the resampling's
        // spacing there), and both arcs' neighbours (the loops before and after) accounted for.
        EXPECT_TRUE(f.points.empty());
        ASSERT_FALSE(f.loops.empty());
        double nearest = 1e300;
        for (const Loop& l : f.loops)
          for (const Sample& q : l.samples) nearest = std::min(nearest, (q.p - e.point).norm());
        EXPECT_LE(nearest, 0.05);
      }
    }
  }
}

// Boundary events at frame times: the plane through the cylinder segment's vertex, merge and
// annihilation events (PlaneThroughCylinder): every frame on both surfaces at its own time.
TEST(EventFrames, BoundaryEventsAtFrameTimesStayOnBothSurfaces) {
  const scenarios::PlaneThroughCylinder sc;
  Tracker tracker(sc.cylinder(), sc.plane(), 0, 1);
  std::vector<double> times = tracker.evenTimes(11);
  const std::vector<double> events = scenarios::PlaneThroughCylinder::eventTimes();
  times.insert(times.end(), events.begin(), events.end());
  std::sort(times.begin(), times.end());
  const TrackResult res = tracker.run(times);
  EXPECT_EQ(res.stats.fallbacks, 0);
  for (const Frame& f : res.frames) {
    SCOPED_TRACE("t=" + std::to_string(f.time));
    EXPECT_TRUE(f.verified);
    EXPECT_EQ(f.sampleTime, f.time);
    for (const Loop& l : f.loops)
      for (const Sample& q : l.samples) {
        const IntersectionPair& pair = tracker.pair();
        EXPECT_LE((pair.a().point(q.s, f.sampleTime) - q.p).norm(), 1e-7);
        EXPECT_LE((pair.b().point(q.sh, f.sampleTime) - q.p).norm(), 1e-7);
      }
  }
}

}  // namespace
}  // namespace tracer
