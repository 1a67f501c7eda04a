// Seeds at fixed times and the 7x7 pair events of three spheres against the exact answers.
#include "tracer/triple/triple_events.h"

#include <gtest/gtest.h>

#include <chrono>

#include "tracer/triple/triple_seed.h"
#include "triple_scenarios.h"

namespace tracer {
namespace {

using triple_test::ThreeSpheres;

// Largest distance from each found point to the nearest exact one (and the counts must match).
double matchError(const std::vector<TriplePoint>& found, const std::vector<Vec3>& exact) {
  double worst = 0;
  for (const TriplePoint& p : found) {
    double best = 1e300;
    for (const Vec3& q : exact) best = std::min(best, (p.point - q).norm());
    worst = std::max(worst, best);
  }
  return worst;
}

TEST(TripleSeed, ThreeSpheresAtFixedTimes) {
  const ThreeSpheres sc;
  const TripleSurfaces s(sc.a(), sc.b(), sc.c());
  for (double t : {0.0, 0.1, 0.2, 0.35, 0.5, 0.6, 0.7, 0.9, 1.0}) {
    TripleSolveStats st;
    const auto found = findTriplePoints(s, t, {}, &st);
    const auto exact = sc.points(t);
    ASSERT_EQ(found.size(), exact.size()) << "t = " << t;
    EXPECT_LT(matchError(found, exact), 1e-12) << "t = " << t;
    for (const TriplePoint& p : found) {
      EXPECT_LT((s.a().point(p.uvA, t) - p.point).norm(), 1e-12);
      EXPECT_LT((s.b().point(p.uvB, t) - p.point).norm(), 1e-12);
      EXPECT_LT((s.c().point(p.uvC, t) - p.point).norm(), 1e-12);
    }
  }
}

TEST(TripleEvents, ThreeSpheresEventTimesAreExact) {
  const ThreeSpheres sc;
  const TripleSurfaces s(sc.a(), sc.b(), sc.c());
  TripleSolveStats st;
  const auto start = std::chrono::steady_clock::now();
  const auto events = findTripleEvents(s, 0.0, 1.0, {}, &st);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const std::vector<double> exact = ThreeSpheres::eventTimes();
  ASSERT_EQ(events.size(), exact.size());
  for (size_t k = 0; k < exact.size(); ++k) {
    EXPECT_NEAR(events[k].point.t, exact[k], 1e-9) << "event " << k;
    EXPECT_EQ(events[k].createsForward(), k != 1) << "event " << k;
    // At the event the single triple point lies on the circle, nearest C's centre.
    const auto q = sc.centreC(exact[k]);
    const double beta = std::atan2(q.z(), q.y());
    const Vec3 p(0.6, ThreeSpheres::rho * std::cos(beta), ThreeSpheres::rho * std::sin(beta));
    EXPECT_LT((events[k].point.point - p).norm(), 1e-8) << "event " << k;
  }
  RecordProperty("seconds", std::to_string(seconds));
  std::printf("events: %.3f s; cell triples %ld, bounding boxes meet %ld, 7x7 solved %ld; %ld boxes\n", seconds,
              st.cellTriples, st.triplesSolved, st.triplesEvent, st.solver.boxes);
}

}  // namespace
}  // namespace tracer
