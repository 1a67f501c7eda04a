// Frames at an event's very time (issue 24, case 3). Such a frame used to show the curves just
// after the event (sampleTime = time + offset), off both surfaces at the frame's own time by up
// to 1e-3. Now every frame's samples lie on both surfaces at the frame's time: at a creation or
// annihilation the curve is the contact point itself (Frame::points, no loop), at a split or a
// merge the curves pass through the saddle point. The truth is closed form: the torus-through-
// plane scenario's four event times and exact distances to both surfaces.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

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

// Frames a hair's breadth from a creation or an annihilation, on the side where the loop
// exists (issue 24, F1: a frame 3e-11 after a creation lost the new loop, its surgery and its
// evolution stalling where the surfaces are nearly tangent all along it, and the contact began
// at the next event). The loop at depth h = 4 dt below the plane is the ellipse of the torus's
// principal radii at its lowest point: the tube's r = 0.7 and (R + r cos phi) / cos phi = 4.7
// (phi = -60 degrees on a torus tilted by 30), so its semi-axes are sqrt(2 h 0.7) and
// sqrt(2 h 4.7). Both run directions, so that each side is once a creation and once an
// annihilation.
TEST(EventFrames, FramesJustAfterACreationOrBeforeAnAnnihilationHoldTheTinyLoop) {
  const scenarios::TorusThroughPlane sc;
  const double create = 0.075, annihilate = 0.925;
  for (double dt : {3e-12, 1e-11, 1e-10, 1e-9, 1e-8, 1e-6}) {
    for (bool forward : {true, false}) {
      std::ostringstream name;
      name << "dt=" << dt << (forward ? " forward" : " backward");
      SCOPED_TRACE(name.str());
      Tracker tracker(sc.plane(), sc.torus(), forward ? 0 : 1, forward ? 1 : 0);
      std::vector<double> times = tracker.evenTimes(11);
      times.push_back(create + dt);
      times.push_back(annihilate - dt);
      std::sort(times.begin(), times.end());
      if (!forward) std::reverse(times.begin(), times.end());
      const TrackResult res = tracker.run(times);
      EXPECT_EQ(res.events.size(), 4u);
      EXPECT_EQ(res.stats.fallbacks, 0);
      EXPECT_EQ(res.stats.evolutionReseeds, 0);
      for (const Frame& f : res.frames) {
        std::ostringstream at;
        at << std::setprecision(15) << "t=" << f.time;
        SCOPED_TRACE(at.str());
        EXPECT_TRUE(f.verified);
        EXPECT_EQ(f.sampleTime, f.time);
        EXPECT_EQ(static_cast<int>(f.loops.size()), scenarios::TorusThroughPlane::loopCount(f.time));
        for (const Loop& l : f.loops)
          for (const Sample& q : l.samples) {
            EXPECT_LE(sc.planeDistance(q.p), 1e-7);
            EXPECT_LE(sc.torusAt(f.time).distance(q.p), 1e-7);
          }
        // Near the contact point the torus stands y^2/1.4 + x^2/9.4 above the plane (its
        // meridian, of radius 0.7, runs along y there; its parallel, of radius 4.7, along x),
        // lowered by 4 dt: a point within 1e-7 of both surfaces has that height within 2e-7 of
        // the depth (up to cubic terms, 3e-10 at these sizes), and the loop goes round the point.
        // (Where the surfaces are this close to tangent, being within the tolerance of both
        // leaves a point free to slide across the curve: the shape is checked no closer.)
        const double depth = 4 * std::min(f.time - create, annihilate - f.time);
        if (depth > 4.1e-8 || f.loops.size() != 1) continue;
        const Loop& l = f.loops.front();
        EXPECT_TRUE(l.closed);
        const Event& e = *std::min_element(res.events.begin(), res.events.end(), [&](const Event& a, const Event& b) {
          return std::abs(a.time - f.time) < std::abs(b.time - f.time);
        });
        std::vector<double> angles;
        for (const Sample& q : l.samples) {
          const Vec3 d = q.p - e.point;
          EXPECT_NEAR(d.y() * d.y() / 1.4 + d.x() * d.x() / 9.4, depth, 2.5e-7);
          angles.push_back(std::atan2(d.y() * std::sqrt(4.7 / 0.7), d.x()));
        }
        std::sort(angles.begin(), angles.end());
        double gap = angles.front() + 2 * M_PI - angles.back();
        for (size_t k = 1; k < angles.size(); ++k) gap = std::max(gap, angles[k] - angles[k - 1]);
        // (A loop this small keeps the fewest samples the spacing allows, SpacingOptions::
        // minSamples = 8: at most a quarter turn between neighbours. Below a depth of 4e-10 the
        // loop's neighbours are closer than the resampling's floor, kKinkGap times the size:
        // they count as one point, and which of them stay is not the spacing's choice.)
        if (depth >= 4e-10) EXPECT_LT(gap, M_PI / 2) << l.samples.size() << " samples";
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
