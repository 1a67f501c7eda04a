// The subdivision solver on systems whose roots are known by construction: f(x) = g(A x + b)
// with g_i(y) = (y_i - p_i)(y_i - q_i), so the roots are A^-1 (r - b) for every choice of
// r_i in {p_i, q_i}. Dimensions 2 to 7; no root may be missed or duplicated.
#include "tracer/solver/subdivision.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>
#include <string>

namespace tracer {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// The affine function a . x + c of the domain coordinates x = lo + y (hi - lo), as a Bernstein
// polynomial in the local y (degree 1 in every variable).
Bernstein affineInDomain(const VectorXd& a, double c, const VectorXd& lo, const VectorXd& hi) {
  const int n = static_cast<int>(a.size());
  Bernstein r(std::vector<int>(n, 0), c + a.dot(lo));
  for (int k = 0; k < n; ++k) r = r + Bernstein::affine(n, k, 0.0, a(k) * (hi(k) - lo(k)));
  return r;
}

struct KnownSystem {
  std::vector<Bernstein> f;
  std::vector<VectorXd> roots;  // those inside the domain
};

KnownSystem makeSystem(int n, unsigned seed, const VectorXd& lo, const VectorXd& hi,
                       const VectorXd* forcedRoot = nullptr, double spread = 0.3) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  MatrixXd A = MatrixXd::Identity(n, n);
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < n; ++k) A(i, k) += 0.3 * u(rng);
  VectorXd b(n), p(n), q(n);
  for (int i = 0; i < n; ++i) {
    b(i) = 0.1 * u(rng);
    p(i) = 0.6 * u(rng);
    q(i) = p(i) + spread + 0.5 * std::abs(u(rng));
  }
  if (forcedRoot) {
    // Choose b so that the forced point maps onto the p corner.
    b = p - A * (*forcedRoot);
  }
  KnownSystem s;
  for (int i = 0; i < n; ++i) {
    const VectorXd ai = A.row(i).transpose();
    s.f.push_back(affineInDomain(ai, b(i) - p(i), lo, hi) * affineInDomain(ai, b(i) - q(i), lo, hi));
  }
  const Eigen::FullPivLU<MatrixXd> lu(A);
  for (int mask = 0; mask < (1 << n); ++mask) {
    VectorXd r(n);
    for (int i = 0; i < n; ++i) r(i) = (mask >> i & 1) ? q(i) : p(i);
    const VectorXd x = lu.solve(r - b);
    if (((x - lo).array() >= 0).all() && ((hi - x).array() >= 0).all()) s.roots.push_back(x);
  }
  return s;
}

void expectSameRoots(const std::vector<SolverRoot>& found, const std::vector<VectorXd>& exact) {
  EXPECT_EQ(found.size(), exact.size());
  for (const VectorXd& x : exact) {
    int matches = 0;
    for (const SolverRoot& r : found)
      if ((r.x - x).cwiseAbs().maxCoeff() < 1e-9) ++matches;
    EXPECT_EQ(matches, 1) << "root " << x.transpose();
  }
  for (const SolverRoot& r : found) {
    EXPECT_TRUE(r.certified);
    EXPECT_LT(r.residual, 1e-12);
  }
}

class SolverKnownRoots : public ::testing::TestWithParam<int> {};

TEST_P(SolverKnownRoots, FindsEveryRootOnce) {
  const int n = GetParam();
  for (unsigned seed = 1; seed <= 3; ++seed) {
    const VectorXd lo = VectorXd::Constant(n, -1.0), hi = VectorXd::Constant(n, 1.2);
    const KnownSystem s = makeSystem(n, seed + 10 * n, lo, hi);
    ASSERT_FALSE(s.roots.empty());
    SolverStats stats;
    const auto found = solvePolynomialSystem(s.f, lo, hi, {}, &stats);
    SCOPED_TRACE(::testing::Message() << "n=" << n << " seed=" << seed << " boxes=" << stats.boxes);
    expectSameRoots(found, s.roots);
  }
}

INSTANTIATE_TEST_SUITE_P(Dimensions, SolverKnownRoots, ::testing::Values(2, 3, 4, 5, 6),
                         [](const ::testing::TestParamInfo<int>& info) {
                           return std::to_string(info.param) + "Variables";
                         });

TEST(SolverSubdivision, SevenVariables) {
  // Seven variables, as the triple-point system has; the second root of each factor mostly
  // lies outside the domain, which keeps the root count (and the run time) small.
  const int n = 7;
  const VectorXd lo = VectorXd::Constant(n, -1.0), hi = VectorXd::Constant(n, 1.2);
  const KnownSystem s = makeSystem(n, 7, lo, hi, nullptr, 1.3);
  ASSERT_GE(s.roots.size(), 2u);
  expectSameRoots(solvePolynomialSystem(s.f, lo, hi), s.roots);
}

TEST(SolverSubdivision, RootExactlyOnTheFirstSplitPlane) {
  // The domain [0,1]^n is first split at 0.5 (in its widest direction, the first): a root with
  // x_0 = 0.5 exactly lies on both halves' boundary and must be found once.
  for (int n : {2, 3, 5}) {
    const VectorXd lo = VectorXd::Zero(n), hi = VectorXd::Ones(n);
    VectorXd forced = VectorXd::Constant(n, 0.5);
    const KnownSystem s = makeSystem(n, 77 + n, lo, hi, &forced);
    const auto found = solvePolynomialSystem(s.f, lo, hi);
    expectSameRoots(found, s.roots);
    bool hit = false;
    for (const SolverRoot& r : found) hit = hit || (r.x - forced).norm() < 1e-12;
    EXPECT_TRUE(hit) << "n=" << n;
  }
}

TEST(SolverSubdivision, CircleAndLine) {
  // x^2 + y^2 = 1 and y = x on [-2, 2]^2: roots +-(1, 1)/sqrt(2).
  const VectorXd lo = VectorXd::Constant(2, -2), hi = VectorXd::Constant(2, 2);
  const Bernstein x = Bernstein::affine(2, 0, -2, 2), y = Bernstein::affine(2, 1, -2, 2);
  const Bernstein one(std::vector<int>{0, 0}, 1.0);
  const auto found = solvePolynomialSystem({x * x + y * y - one, y - x}, lo, hi);
  ASSERT_EQ(found.size(), 2u);
  for (const SolverRoot& r : found) {
    EXPECT_NEAR(std::abs(r.x(0)), std::sqrt(0.5), 1e-13);
    EXPECT_NEAR(r.x(1), r.x(0), 1e-13);
  }
}

TEST(SolverSubdivision, NoRootsGivesNothing) {
  const VectorXd lo = VectorXd::Constant(2, -1), hi = VectorXd::Constant(2, 1);
  const Bernstein x = Bernstein::affine(2, 0, -1, 1), y = Bernstein::affine(2, 1, -1, 1);
  const Bernstein two(std::vector<int>{0, 0}, 2.0);
  SolverStats st;
  EXPECT_TRUE(solvePolynomialSystem({x * x + y * y + two, x - y}, lo, hi, {}, &st).empty());
  EXPECT_EQ(st.boxes, 1);  // the sign test removes the whole domain at once
}

TEST(SolverSubdivision, MixedDegreesKeepTheirOwnDegrees) {
  // Known roots (as above) with one equation multiplied by a positive polynomial of higher
  // degree in some variables: a system of mixed degrees with the same roots. Solved with each
  // equation at its own degrees and, as formerly, raised to a common degree first.
  for (int n : {3, 5}) {
    const VectorXd lo = VectorXd::Constant(n, -1.0), hi = VectorXd::Constant(n, 1.2);
    KnownSystem s = makeSystem(n, 40 + n, lo, hi);
    Bernstein positive(std::vector<int>(n, 0), 2.0);
    for (int k = 0; k < n; k += 2) positive = positive + Bernstein::affine(n, k, 0.0, 0.5) * Bernstein::affine(n, k, 0.0, 0.5);
    s.f[n - 1] = s.f[n - 1] * positive;
    SolverStats own, common;
    SolverOptions elevate;
    elevate.elevateToCommonDegree = true;
    const auto a = solvePolynomialSystem(s.f, lo, hi, {}, &own);
    const auto b = solvePolynomialSystem(s.f, lo, hi, elevate, &common);
    SCOPED_TRACE(::testing::Message() << "n=" << n << " boxes own " << own.boxes << ", common " << common.boxes);
    expectSameRoots(a, s.roots);
    expectSameRoots(b, s.roots);
  }
}

TEST(SolverSubdivision, BisectWidestHalvesTheWidestDirection) {
  const Bernstein x = Bernstein::affine(2, 0, -1, 1), y = Bernstein::affine(2, 1, -1, 1);
  BernsteinBox box{VectorXd::Zero(2), VectorXd::Ones(2), {x * y}};
  box.lo(0) = 0.25;  // the second direction is now the wider
  const BernsteinBox left = bisectWidest(box);
  EXPECT_EQ(left.hi(1), 0.5);
  EXPECT_EQ(box.lo(1), 0.5);
  EXPECT_EQ(left.lo(0), 0.25);
  EXPECT_EQ(left.f[0].coeffs(), (x * y).restricted(1, 0, 0.5).coeffs());
  EXPECT_EQ(box.f[0].coeffs(), (x * y).restricted(1, 0.5, 1).coeffs());
}

}  // namespace
}  // namespace tracer
