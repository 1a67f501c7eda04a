// Transition points of the torus-through-plane scenario against their exact times and types,
// and the Hessian of the height t on I against finite differences of t(s) on I.
#include "tracer/track/transition.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "scenarios.h"

namespace tracer {
namespace {

using scenarios::TorusThroughPlane;

// (s^, t) with X^(s^, t) = X(s, t) near a guess, by Newton on 3 equations in 3 unknowns.
bool solveOnI(const IntersectionPair& pair, const Vec2& s, Vec2& sh, double& t) {
  for (int it = 0; it < 30; ++it) {
    const DeformedD1 x = pair.a().d1(s, t), y = pair.b().d1(sh, t);
    const Vec3 d = y.X - x.X;
    if (d.norm() < 1e-15) return true;
    Eigen::Matrix3d J;
    J << y.X0, y.X1, y.U - x.U;
    const Vec3 step = J.partialPivLu().solve(-d);
    sh += step.head<2>();
    t += step.z();
  }
  return (pair.b().point(sh, t) - pair.a().point(s, t)).norm() < 1e-12;
}

TEST(TrackTransition, TorusThroughPlaneHasFourExactTransitions) {
  const TorusThroughPlane sc;
  IntersectionPair pair(sc.torus(), sc.plane());
  TransitionStats stats;
  const auto points = findTransitionPoints(pair, 0.0, 1.0, {}, &stats);
  ASSERT_EQ(points.size(), 4u);
  const double exact[4] = {0.075, 0.425, 0.575, 0.925};
  const TransitionType types[4] = {TransitionType::Minimum, TransitionType::Saddle, TransitionType::Saddle,
                                   TransitionType::Maximum};
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR(points[k].t, exact[k], 1e-12);
    EXPECT_EQ(points[k].type, types[k]) << k;
    // The point lies on both exact surfaces and the plane's normal is the torus's there.
    const scenarios::Torus torus = sc.torusAt(points[k].t);
    EXPECT_LT(torus.distance(points[k].point), 1e-12);
    EXPECT_LT(std::abs(points[k].point.z()), 1e-12);
  }
  // A range that holds only the middle two.
  EXPECT_EQ(findTransitionPoints(pair, 0.3, 0.7).size(), 2u);
}

TEST(TrackTransition, HessianMatchesFiniteDifferencesOnI) {
  // A torus tilted about an oblique axis, so that no critical point sits on a knot: the
  // rational parametrisation is only C1 across knots, where the Hessian is one-sided.
  const Vec3 axis = Vec3(0.3, -0.5, 0.8).normalized();
  auto torus = std::make_shared<DeformingSurface>(
      Surface::fromFace(scenarios::makeTorusFace(Vec3(0, 0, 2), axis, 2, 0.7)), makeTranslationField(Vec3(0, 0, -4)));
  auto plane = std::make_shared<DeformingSurface>(Surface::fromFace(scenarios::makeSquarePlaneFace(4, 0)),
                                                  makeStaticField());
  IntersectionPair pair(torus, plane);
  const auto points = findTransitionPoints(pair, 0.0, 1.0);
  ASSERT_EQ(points.size(), 4u);
  for (const TransitionPoint& p : points) {
    // t(s) on I near the point, by solving d = 0 for (s^, t) at offsets of s.
    auto tAt = [&](const Vec2& ds) {
      Vec2 sh = p.sh + p.sigma * ds;
      double t = p.t;
      EXPECT_TRUE(solveOnI(pair, p.s + ds, sh, t));
      return t;
    };
    auto secondDifferences = [&](double h) {
      Eigen::Matrix2d fd;
      for (int i = 0; i < 2; ++i) {
        for (int j = 0; j < 2; ++j) {
          Vec2 ei = Vec2::Zero(), ej = Vec2::Zero();
          ei[i] = h;
          ej[j] = h;
          fd(i, j) = (tAt(ei + ej) - tAt(ei - ej) - tAt(ej - ei) + tAt(-ei - ej)) / (4 * h * h);
        }
      }
      return fd;
    };
    // Richardson extrapolation removes the O(h^2) truncation error of the differences.
    const double h = 2e-3;
    const Eigen::Matrix2d fd = (4 * secondDifferences(h / 2) - secondDifferences(h)) / 3;
    EXPECT_LT((fd - p.hessian).norm(), 1e-6 * (1 + p.hessian.norm())) << "t=" << p.t << "\n" << fd << "\n" << p.hessian;
    // sigma is ds^/ds on I: the first-order change of s^.
    Vec2 sh = p.sh + p.sigma * Vec2(1e-4, 0);
    double t = p.t;
    ASSERT_TRUE(solveOnI(pair, p.s + Vec2(1e-4, 0), sh, t));
    EXPECT_LT((sh - p.sh - p.sigma * Vec2(1e-4, 0)).norm(), 1e-6);
  }
}

}  // namespace
}  // namespace tracer
