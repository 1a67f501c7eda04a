// Bernstein arithmetic checked against direct evaluation of the same polynomials.
#include "tracer/solver/bernstein.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace tracer {
namespace {

// A random polynomial of the given degrees.
Bernstein randomPoly(const std::vector<int>& deg, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  Bernstein p(deg);
  for (double& c : p.coeffs()) c = u(rng);
  return p;
}

// Direct evaluation: sum of c_a prod_k C(d_k, a_k) x_k^a_k (1 - x_k)^(d_k - a_k).
double direct(const Bernstein& p, const std::vector<double>& x) {
  double sum = 0;
  std::vector<int> idx(p.vars(), 0);
  for (size_t f = 0; f < p.size(); ++f) {
    size_t rest = f;
    double w = 1;
    for (int k = p.vars() - 1; k >= 0; --k) {
      idx[k] = static_cast<int>(rest % (p.degree(k) + 1));
      rest /= p.degree(k) + 1;
    }
    for (int k = 0; k < p.vars(); ++k) {
      const int d = p.degree(k), a = idx[k];
      w *= std::tgamma(d + 1) / (std::tgamma(a + 1) * std::tgamma(d - a + 1)) * std::pow(x[k], a) *
           std::pow(1 - x[k], d - a);
    }
    sum += w * p.coeffs()[f];
  }
  return sum;
}

TEST(SolverBernstein, EvaluateMatchesTheDefinition) {
  std::mt19937 rng(1);
  const Bernstein p = randomPoly({3, 0, 2}, rng);
  for (int i = 0; i < 20; ++i) {
    std::vector<double> x = {0.05 * i, 0.3, 1 - 0.04 * i};
    EXPECT_NEAR(p.evaluate(x.data()), direct(p, x), 1e-13);
  }
}

TEST(SolverBernstein, ProductSumDerivativeElevation) {
  std::mt19937 rng(2);
  const Bernstein a = randomPoly({2, 1, 3}, rng), b = randomPoly({1, 2, 0}, rng);
  const Bernstein prod = a * b, sum = a + b, diff = a - b;
  const Bernstein da = a.derivative(2), el = a.elevated({4, 3, 5});
  for (int i = 0; i < 25; ++i) {
    std::vector<double> x = {0.1 + 0.03 * i, 0.9 - 0.02 * i, 0.37 + 0.01 * i};
    const double va = a.evaluate(x.data()), vb = b.evaluate(x.data());
    EXPECT_NEAR(prod.evaluate(x.data()), va * vb, 1e-13);
    EXPECT_NEAR(sum.evaluate(x.data()), va + vb, 1e-13);
    EXPECT_NEAR(diff.evaluate(x.data()), va - vb, 1e-13);
    EXPECT_NEAR(el.evaluate(x.data()), va, 1e-13);
    const double h = 1e-6;
    std::vector<double> xp = x, xm = x;
    xp[2] += h;
    xm[2] -= h;
    EXPECT_NEAR(da.evaluate(x.data()), (a.evaluate(xp.data()) - a.evaluate(xm.data())) / (2 * h), 1e-7);
  }
}

TEST(SolverBernstein, RestrictionReparametrises) {
  std::mt19937 rng(3);
  const Bernstein a = randomPoly({4, 3}, rng);
  for (auto [lo, hi] : {std::pair{0.2, 0.7}, std::pair{0.0, 0.5}, std::pair{0.6, 1.0}, std::pair{-0.02, 1.02},
                        std::pair{0.95, 0.999}}) {
    const Bernstein r = a.restricted(1, lo, hi);
    for (int i = 0; i <= 10; ++i) {
      const double y = 0.1 * i;
      std::vector<double> local = {0.3, y}, global = {0.3, lo + y * (hi - lo)};
      EXPECT_NEAR(r.evaluate(local.data()), a.evaluate(global.data()), 1e-12) << lo << " " << hi;
    }
  }
}

TEST(SolverBernstein, ConvexHullBoundsTheValues) {
  std::mt19937 rng(4);
  const Bernstein a = randomPoly({3, 3}, rng);
  std::uniform_real_distribution<double> u(0, 1);
  for (int i = 0; i < 500; ++i) {
    std::vector<double> x = {u(rng), u(rng)};
    const double v = a.evaluate(x.data());
    EXPECT_GE(v, a.minCoeff() - 1e-15);
    EXPECT_LE(v, a.maxCoeff() + 1e-15);
  }
  Bernstein positive({2, 2}, 0.5);
  positive.coeffs()[4] = 0.01;
  EXPECT_TRUE(positive.excludesZero());
  positive.coeffs()[4] = -0.01;
  EXPECT_FALSE(positive.excludesZero());
}

TEST(SolverBernstein, AffineAndEmbedded) {
  const Bernstein x1 = Bernstein::affine(3, 1, -2.0, 5.0);
  std::vector<double> x = {0.4, 0.25, 0.9};
  EXPECT_NEAR(x1.evaluate(x.data()), -2.0 + 7.0 * 0.25, 1e-15);
  std::mt19937 rng(5);
  const Bernstein p = randomPoly({2, 3}, rng);
  const Bernstein e = p.embedded(5, 2);
  std::vector<double> y = {0.1, 0.2, 0.3, 0.4, 0.5}, yp = {0.3, 0.4};
  EXPECT_NEAR(e.evaluate(y.data()), p.evaluate(yp.data()), 1e-14);
}

TEST(SolverBernstein, HalvesDerivativeRangeAndAddElevatedMatchTheirDefinitions) {
  std::mt19937 rng(6);
  const Bernstein a = randomPoly({3, 0, 2}, rng);
  for (int k = 0; k < 3; ++k) {
    Bernstein l, r;
    a.halves(k, l, r);
    EXPECT_EQ(l.coeffs(), a.restricted(k, 0, 0.5).coeffs()) << k;
    EXPECT_EQ(r.coeffs(), a.restricted(k, 0.5, 1).coeffs()) << k;
    Bernstein in = a;
    in.restrictTo(k, 0.2, 0.7);
    EXPECT_EQ(in.coeffs(), a.restricted(k, 0.2, 0.7).coeffs()) << k;
    double lo, hi;
    a.derivativeRange(k, lo, hi);
    const Bernstein d = a.derivative(k);
    EXPECT_EQ(lo, d.minCoeff()) << k;
    EXPECT_EQ(hi, d.maxCoeff()) << k;
  }
  Bernstein sum = randomPoly({4, 2, 3}, rng);
  Bernstein expected = sum;
  expected.axpy(-0.7, a.elevated({4, 2, 3}));
  sum.addElevated(-0.7, a);
  for (size_t i = 0; i < sum.size(); ++i) EXPECT_NEAR(sum.coeffs()[i], expected.coeffs()[i], 1e-15);
}

// The value and gradient of one pass against the definition and central finite differences of
// it, inside the box and a little outside (the solver's inflated boxes), with a degree-0
// variable; excludesZero against the signs of the coefficients.
TEST(SolverBernstein, EvaluateGradientMatchesTheDefinition) {
  std::mt19937 rng(7);
  const Bernstein p = randomPoly({5, 0, 3, 7}, rng);
  for (int i = 0; i < 12; ++i) {
    std::vector<double> x = {-0.02 + 0.09 * i, 0.4, 1.01 - 0.085 * i, 0.5 + 0.03 * i};
    double grad[4];
    EXPECT_NEAR(p.evaluateGradient(x.data(), grad), direct(p, x), 1e-13);
    for (int k = 0; k < 4; ++k) {
      const double h = 1e-6;
      std::vector<double> a = x, b = x;
      a[k] -= h;
      b[k] += h;
      EXPECT_NEAR(grad[k], (direct(p, b) - direct(p, a)) / (2 * h), 1e-7) << k;
    }
  }
  Bernstein q = randomPoly({2, 3}, rng);
  for (double& c : q.coeffs()) c = std::abs(c) + 1e-3;
  EXPECT_TRUE(q.excludesZero());
  EXPECT_TRUE((q * -1.0).excludesZero());
  q.coeffs().back() = 0;
  EXPECT_FALSE(q.excludesZero());
  q.coeffs().back() = -1e-3;
  EXPECT_FALSE(q.excludesZero());
}

}  // namespace
}  // namespace tracer
