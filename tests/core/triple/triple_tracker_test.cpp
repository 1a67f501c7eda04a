// TripleTracker runs against exact answers: three spheres whose triple points appear and vanish
// (every frame against the analytic points, frames close to the events included, forward and
// backward), and three planes with one moving (one triple point on a straight path).
#include "tracer/triple/triple_tracker.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>

#include "tracer/core/error.h"

#include "triple_scenarios.h"

namespace tracer {
namespace {

using triple_test::ThreePlanes;
using triple_test::ThreeSpheres;

// Largest distance of a found point to the nearest exact one; also each exact one must be found.
double frameError(const TripleFrame& f, const std::vector<Vec3>& exact) {
  double worst = 0;
  for (const TriplePoint& p : f.points) {
    double best = 1e300;
    for (const Vec3& q : exact) best = std::min(best, (p.point - q).norm());
    worst = std::max(worst, best);
  }
  for (const Vec3& q : exact) {
    double best = 1e300;
    for (const TriplePoint& p : f.points) best = std::min(best, (p.point - q).norm());
    worst = std::max(worst, best);
  }
  return worst;
}

std::vector<double> evenTimes(double t0, double t1, int n) {
  std::vector<double> r;
  for (int i = 0; i < n; ++i) r.push_back(t0 + (t1 - t0) * i / (n - 1));
  return r;
}

TEST(TripleTracker, ThreeSpheresEveryFrameMatchesTheAnalyticPoints) {
  const ThreeSpheres sc;
  const std::vector<double> ev = ThreeSpheres::eventTimes();
  std::vector<double> times = evenTimes(0, 1, 101);
  // Frames close to each event, on both sides.
  for (double te : ev)
    for (double d : {-1e-4, -1e-6, 1e-6, 1e-4}) times.push_back(te + d);
  std::sort(times.begin(), times.end());
  const auto start = std::chrono::steady_clock::now();
  const TripleTrackResult res = trackTriplePoints(sc.a(), sc.b(), sc.c(), times);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_EQ(res.frames.size(), times.size());
  double worst = 0;
  for (const TripleFrame& f : res.frames) {
    const auto exact = sc.points(f.time);
    ASSERT_EQ(f.points.size(), exact.size()) << "t = " << f.time;
    const double e = frameError(f, exact);
    // Near an event the pair's position is ill-conditioned in t (it moves like sqrt(t - te)):
    // the exact formula itself loses digits there.
    const bool nearEvent = std::any_of(ev.begin(), ev.end(), [&](double te) { return std::abs(f.time - te) < 1e-3; });
    EXPECT_LT(e, nearEvent ? 1e-7 : 1e-10) << "t = " << f.time;
    if (!nearEvent) worst = std::max(worst, e);
  }
  ASSERT_EQ(res.events.size(), 3u);
  const char* kinds[3] = {"triple_create", "triple_annihilate", "triple_create"};
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(res.events[k].kind, kinds[k]);
    EXPECT_NEAR(res.events[k].time, ev[k], 1e-9);
  }
  // The pair annihilated is the pair created first (the same ids).
  EXPECT_EQ(res.events[0].ids[0], res.events[1].ids[0] == res.events[0].ids[0] ? res.events[1].ids[0] : res.events[1].ids[1]);
  std::printf("spheres: %zu frames in %.2f s (events %.2f s, seeds %.2f s, marching %.3f s, %ld steps, %ld rejected); "
              "worst frame error away from events %.2e\n",
              times.size(), seconds, res.stats.eventSeconds, res.stats.seedSeconds, res.stats.marchSeconds,
              res.stats.march.steps, res.stats.march.rejected, worst);
}

TEST(TripleTracker, ThreeSpheresBackwardReportsTheMirrorEvent) {
  const ThreeSpheres sc;
  const double te = ThreeSpheres::eventTimes()[1];  // annihilation forward, creation backward
  const std::vector<double> times = evenTimes(0.6, 0.45, 31);
  const TripleTrackResult res = trackTriplePoints(sc.a(), sc.b(), sc.c(), times);
  for (const TripleFrame& f : res.frames) {
    const auto exact = sc.points(f.time);
    ASSERT_EQ(f.points.size(), exact.size()) << "t = " << f.time;
    EXPECT_LT(frameError(f, exact), 1e-9) << "t = " << f.time;
  }
  ASSERT_EQ(res.events.size(), 1u);
  EXPECT_EQ(res.events[0].kind, "triple_create");
  EXPECT_NEAR(res.events[0].time, te, 1e-9);
}

TEST(TripleTracker, ThreeSpheresRunStartingExactlyAtACreation) {
  // Seeding at an event time is ill-posed (a double root): the pair comes from the event.
  const ThreeSpheres sc;
  const double te = ThreeSpheres::eventTimes()[0];
  std::vector<double> times = {te, te + 1e-7, te + 1e-3};
  for (double t : evenTimes(te + 0.01, te + 0.05, 5)) times.push_back(t);
  const TripleTrackResult res = trackTriplePoints(sc.a(), sc.b(), sc.c(), times);
  ASSERT_GE(res.pairEvents.size(), 1u);
  EXPECT_NEAR(res.pairEvents[0].point.t, te, 1e-9);
  ASSERT_EQ(res.events.size(), 1u);
  EXPECT_EQ(res.events[0].kind, "triple_create");
  // At the event time itself: the new pair as two coincident points, or none if the computed
  // event time is a rounding error later than the exact one.
  const auto& first = res.frames[0].points;
  ASSERT_TRUE(first.empty() || first.size() == 2u);
  if (first.size() == 2u) EXPECT_LT((first[0].point - first[1].point).norm(), 1e-12);
  for (size_t i = 1; i < res.frames.size(); ++i) {
    const TripleFrame& f = res.frames[i];
    const auto exact = sc.points(f.time);
    ASSERT_EQ(f.points.size(), exact.size()) << "t = " << f.time;
    EXPECT_LT(frameError(f, exact), 1e-7) << "t = " << f.time;
  }
}

TEST(TripleTracker, ThreePlanesOnePointOnAStraightPath) {
  const ThreePlanes sc;
  const std::vector<double> times = evenTimes(0, 1, 51);
  const TripleTrackResult res = trackTriplePoints(sc.a(), sc.b(), sc.c(), times);
  EXPECT_TRUE(res.events.empty());
  EXPECT_TRUE(res.pairEvents.empty());
  int id = -2;
  for (const TripleFrame& f : res.frames) {
    ASSERT_EQ(f.points.size(), 1u) << "t = " << f.time;
    EXPECT_LT((f.points[0].point - sc.point(f.time)).norm(), 1e-12) << "t = " << f.time;
    if (id == -2) id = f.points[0].id;
    EXPECT_EQ(f.points[0].id, id);
  }
  // The exact path is a straight line: P(t) = P(0) + t (P(1) - P(0)).
  const Vec3 p0 = sc.point(0), p1 = sc.point(1);
  for (const TripleFrame& f : res.frames) EXPECT_LT((f.points[0].point - (p0 + f.time * (p1 - p0))).norm(), 1e-12);
}

TEST(TripleTracker, RejectsBadTimes) {
  const ThreePlanes sc;
  TripleTracker tracker(sc.a(), sc.b(), sc.c());
  EXPECT_THROW(tracker.run({}), InvalidInput);
  EXPECT_THROW(tracker.run({0, 0.5, 0.2}), InvalidInput);
  EXPECT_THROW(tracker.run({0, std::nan("")}), InvalidInput);
  EXPECT_THROW(TripleTracker(sc.a(), nullptr, sc.c()), InvalidInput);
}

TEST(TripleTracker, ProgressCanCancel) {
  const ThreePlanes sc;
  TripleTracker tracker(sc.a(), sc.b(), sc.c());
  int calls = 0;
  EXPECT_THROW(tracker.run(evenTimes(0, 1, 11), [&](int, int, double) { return ++calls < 3; }), Cancelled);
  EXPECT_EQ(calls, 3);
}

}  // namespace
}  // namespace tracer
