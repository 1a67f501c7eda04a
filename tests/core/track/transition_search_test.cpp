// The transition search's two methods and its threads: for translating surfaces, the four
// equations in (s, s^) with t eliminated (the default) against the general five equations in
// (s, s^, t) (a second method: TransitionOptions::eliminateTime false); and the same points, to
// the bit, whatever the number of TBB threads.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "scenarios.h"
#include "tracer/track/transition.h"

namespace tracer {
namespace {

struct Case {
  std::string name;
  std::shared_ptr<const DeformingSurface> a, b;
  double t0, t1;
  size_t points;  // how many the case has (independently known, or counted by both methods)
};

std::vector<Case> cases() {
  std::vector<Case> out;
  const scenarios::TorusThroughPlane torus;
  out.push_back({"torus through plane (4 exact events)", torus.torus(), torus.plane(), 0, 1, 4});
  // A torus tilted about an oblique axis, moving obliquely: no point on a knot or axis.
  const Vec3 axis = Vec3(0.3, -0.5, 0.8).normalized();
  out.push_back({"oblique torus",
                 std::make_shared<DeformingSurface>(
                     Surface::fromFace(scenarios::makeTorusFace(Vec3(0.2, 0.1, 2), axis, 2, 0.7)),
                     makeTranslationField(Vec3(0.3, -0.2, -4))),
                 torus.plane(), 0, 1, 4});
  // Two bicubic sheets, one translated through the other (saddles among the points), both
  // moving: only their relative motion matters.
  out.push_back({"bicubic sheets",
                 std::make_shared<DeformingSurface>(
                     Surface::fromFace(scenarios::makeBicubicSheet([](double x, double y) { return 0.3 * std::sin(x) * std::cos(y) + 0.75; })),
                     makeTranslationField(Vec3(0.1, 0, -1.0))),
                 std::make_shared<DeformingSurface>(
                     Surface::fromFace(scenarios::makeBicubicSheet([](double x, double y) { return 0.2 * std::cos(1.3 * x + 0.4) * std::sin(0.7 * y); })),
                     makeTranslationField(Vec3(0, 0.05, 0.5))),
                 0, 1, 0});
  const scenarios::MonkeySaddleThroughPlane monkey;
  out.push_back({"monkey saddle (degenerate)", monkey.saddle(), monkey.plane(), -1, 1, 1});
  return out;
}

TEST(TrackTransitionSearch, EliminatingTimeGivesTheGeneralSystemsPoints) {
  for (const Case& c : cases()) {
    SCOPED_TRACE(c.name);
    const IntersectionPair pair(c.a, c.b);
    TransitionOptions general;
    general.eliminateTime = false;
    TransitionStats se, sg;
    const std::vector<TransitionPoint> e = findTransitionPoints(pair, c.t0, c.t1, {}, &se);
    const std::vector<TransitionPoint> g = findTransitionPoints(pair, c.t0, c.t1, general, &sg);
    EXPECT_TRUE(se.timeEliminated);
    EXPECT_FALSE(sg.timeEliminated);
    ASSERT_EQ(e.size(), g.size());
    if (c.points) EXPECT_EQ(e.size(), c.points);
    EXPECT_GT(e.size(), 0u);
    for (size_t k = 0; k < e.size(); ++k) {
      EXPECT_EQ(e[k].type, g[k].type) << k;
      EXPECT_NEAR(e[k].t, g[k].t, 1e-12) << k;
      // (A degenerate point is polished only linearly: to about 1e-6 of the size, as the
      // monkey saddle's own test asks.)
      const bool degenerate = e[k].type == TransitionType::Degenerate;
      EXPECT_LT((e[k].point - g[k].point).norm(), (degenerate ? 1e-6 : 1e-9) * pair.size()) << k;
      // Both on the transition: X^ = X and parallel normals, at the eliminated method's t.
      const DeformedD1 x = pair.a().d1(e[k].s, e[k].t), y = pair.b().d1(e[k].sh, e[k].t);
      EXPECT_LT((y.X - x.X).norm(), 1e-9 * pair.size()) << k;
      if (!degenerate)
        EXPECT_LT(x.normal().normalized().cross(y.normal().normalized()).norm(), 1e-8) << k;
    }
    std::printf("[ %s ] %zu points; general: %ld pairs solved, %ld boxes; eliminated: %ld pairs, %ld systems, %ld boxes\n",
                c.name.c_str(), e.size(), sg.pairsSolved, sg.solver.boxes, se.pairsSolved, se.systems, se.solver.boxes);
  }
}

TEST(TrackTransitionSearch, ThreadsLeaveThePointsUnchanged) {
  for (const Case& c : cases()) {
    SCOPED_TRACE(c.name);
    const IntersectionPair pair(c.a, c.b);
    for (const bool eliminate : {true, false}) {
      TransitionOptions o;
      o.eliminateTime = eliminate;
      std::vector<TransitionPoint> one, two;
      {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
        one = findTransitionPoints(pair, c.t0, c.t1, o);
      }
      {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
        two = findTransitionPoints(pair, c.t0, c.t1, o);
      }
      ASSERT_EQ(one.size(), two.size());
      for (size_t k = 0; k < one.size(); ++k) {
        EXPECT_EQ(one[k].t, two[k].t) << k;  // the same numbers, not nearly
        EXPECT_EQ(one[k].s, two[k].s) << k;
        EXPECT_EQ(one[k].sh, two[k].sh) << k;
        EXPECT_EQ(one[k].type, two[k].type) << k;
      }
    }
  }
}

}  // namespace
}  // namespace tracer
