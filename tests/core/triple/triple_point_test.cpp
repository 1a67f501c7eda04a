// The local geometry of triple points against finite differences: the tangent of the curve T of
// triple points (6x6 minors), its t-component [N N^ N~], and the gradient of [N N^ N~].
#include "tracer/triple/triple_point.h"

#include <gtest/gtest.h>

#include "tracer/triple/triple_seed.h"
#include "triple_scenarios.h"

namespace tracer {
namespace {

using triple_test::ThreeSpheres;

TEST(TriplePoint, TangentMatchesFiniteDifferencesAlongTheCurve) {
  const ThreeSpheres sc;
  const TripleSurfaces s(sc.a(), sc.b(), sc.c());
  const double t = 0.3;
  const std::vector<TriplePoint> seeds = findTriplePoints(s, t);
  ASSERT_EQ(seeds.size(), 2u);
  for (const TriplePoint& p : seeds) {
    const TripleVector y = p.vector();
    const TripleVector T = s.tangent(y);
    // J T = 0 and T[6] = [N N^ N~].
    EXPECT_LT((s.jacobian(y) * T).norm(), 1e-12 * T.norm());
    EXPECT_NEAR(T(6), s.tripleProduct(y), 1e-12 * std::abs(T(6)));
    // Points of T at t +- h by Newton at fixed time; central differences of the parameters.
    const double h = 1e-5;
    TripleVector yp = y + h * T / T(6), ym = y - h * T / T(6);
    ASSERT_TRUE(refineTriplePoint(s, yp, 1e-14).converged);
    ASSERT_TRUE(refineTriplePoint(s, ym, 1e-14).converged);
    TripleVector fd;
    for (int k = 0; k < 6; ++k) {
      const Surface& base = s.owner(k).base();
      const Vec2 d = base.delta(ym.segment<2>(k - k % 2), yp.segment<2>(k - k % 2));
      fd(k) = d(k % 2) / (2 * h);
    }
    fd(6) = 1;
    const TripleVector exact = T / T(6);
    EXPECT_LT((fd - exact).norm(), 1e-7 * exact.norm()) << "fd " << fd.transpose() << "\nT/T6 " << exact.transpose();
  }
}

TEST(TriplePoint, TripleProductGradientMatchesFiniteDifferences) {
  const ThreeSpheres sc;
  const TripleSurfaces s(sc.a(), sc.b(), sc.c());
  const std::vector<TriplePoint> seeds = findTriplePoints(s, 0.3);
  ASSERT_FALSE(seeds.empty());
  const TripleVector y = seeds[0].vector();
  const TripleVector g = s.tripleProductGradient(y);
  for (int k = 0; k < 7; ++k) {
    const double h = 1e-6;
    TripleVector a = y, b = y;
    a(k) += h;
    b(k) -= h;
    const double fd = (s.tripleProduct(a) - s.tripleProduct(b)) / (2 * h);
    EXPECT_NEAR(g(k), fd, 1e-7 * g.norm()) << "variable " << k;
  }
}

}  // namespace
}  // namespace tracer
