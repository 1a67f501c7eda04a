#include "tracer/solver/subdivision.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

#include "tracer/core/error.h"

namespace tracer {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

struct Box {
  VectorXd lo, hi;             // in the domain's local coordinates [0,1]^n
  std::vector<Bernstein> f;    // the system restricted to the box (box-local coordinates)
  int depth = 0;
};

// Interval arithmetic, enough for the Krawczyk operator (outward rounding is not done; the
// inflation and the strict-interior test leave a margin far larger than rounding).
struct Interval {
  double lo, hi;
};

// Convex hull of the coefficients of p along variable k, intersected with the axis: the part of
// [0,1] where p can vanish. Empty (lo > hi) if it cannot.
Interval hullZeroRange(const Bernstein& p, int k) {
  const int d = p.degree(k);
  std::vector<double> mn(d + 1, std::numeric_limits<double>::infinity()), mx(d + 1, -std::numeric_limits<double>::infinity());
  const size_t sk = p.stride(k);
  const auto& c = p.coeffs();
  for (size_t i = 0; i < c.size(); ++i) {
    const int j = static_cast<int>((i / sk) % (d + 1));
    mn[j] = std::min(mn[j], c[i]);
    mx[j] = std::max(mx[j], c[i]);
  }
  if (d == 0) return (mn[0] <= 0 && mx[0] >= 0) ? Interval{0, 1} : Interval{1, 0};
  Interval r{std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  auto consider = [&](double x) {
    r.lo = std::min(r.lo, x);
    r.hi = std::max(r.hi, x);
  };
  // Points (j/d, value) with both values per abscissa; the hull meets the axis exactly at the
  // crossings of segments between a non-positive and a non-negative point.
  for (int a = 0; a <= d; ++a) {
    if (mn[a] <= 0 && mx[a] >= 0) consider(double(a) / d);
    for (int b = a + 1; b <= d; ++b) {
      for (double va : {mn[a], mx[a]}) {
        for (double vb : {mn[b], mx[b]}) {
          if ((va < 0 && vb > 0) || (va > 0 && vb < 0)) {
            const double xa = double(a) / d, xb = double(b) / d;
            consider(xa + (xb - xa) * va / (va - vb));
          }
        }
      }
    }
  }
  return r;
}

// Values and local Jacobian of the restricted system at a local point y.
void evaluateLocal(const std::vector<Bernstein>& f, const std::vector<std::vector<Bernstein>>& df,
                   const VectorXd& y, VectorXd& value, MatrixXd& J) {
  const int n = static_cast<int>(f.size());
  value.resize(n);
  J.resize(n, n);
  for (int i = 0; i < n; ++i) {
    value(i) = f[i].evaluate(y.data());
    for (int k = 0; k < n; ++k) J(i, k) = df[i][k].evaluate(y.data());
  }
}

// Preconditioned system g = A f: Bernstein coefficients combine linearly (equal degrees).
std::vector<Bernstein> combine(const MatrixXd& A, const std::vector<Bernstein>& f) {
  const int n = static_cast<int>(f.size());
  std::vector<Bernstein> g;
  g.reserve(n);
  for (int i = 0; i < n; ++i) {
    Bernstein gi(f[0].degrees(), 0.0);
    for (int k = 0; k < n; ++k)
      if (A(i, k) != 0) gi.axpy(A(i, k), f[k]);
    g.push_back(std::move(gi));
  }
  return g;
}

}  // namespace

std::vector<SolverRoot> solvePolynomialSystem(const std::vector<Bernstein>& input, const VectorXd& dlo,
                                              const VectorXd& dhi, const SolverOptions& o,
                                              SolverStats* statsOut) {
  const int n = static_cast<int>(input.size());
  if (n == 0) throw InvalidInput("solver: empty system");
  for (const Bernstein& p : input)
    if (p.vars() != n) throw InvalidInput("solver: the system is not square");
  if (dlo.size() != n || dhi.size() != n) throw InvalidInput("solver: the domain has the wrong dimension");

  // One common degree per variable, so that preconditioning can combine equations.
  std::vector<int> degrees(n, 0);
  for (const Bernstein& p : input)
    for (int k = 0; k < n; ++k) degrees[k] = std::max(degrees[k], p.degree(k));
  std::vector<Bernstein> root;
  double scale = 0;
  for (const Bernstein& p : input) {
    root.push_back(p.elevated(degrees));
    for (double c : root.back().coeffs()) scale = std::max(scale, std::abs(c));
  }
  if (scale == 0) scale = 1;
  const VectorXd width = dhi - dlo;
  // Derivatives of the root-level system, for Newton in local coordinates of the domain.
  std::vector<std::vector<Bernstein>> rootDf(n);
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < n; ++k) rootDf[i].push_back(root[i].derivative(k));

  SolverStats st;
  std::vector<SolverRoot> roots;
  std::vector<Box> stack;
  stack.push_back({VectorXd::Zero(n), VectorXd::Ones(n), root, 0});

  // Newton on the domain-local system from y; returns true if it converges inside [0,1]^n.
  auto polish = [&](VectorXd y, SolverRoot& out) {
    VectorXd v;
    MatrixXd J;
    for (int it = 0; it < 30; ++it) {
      evaluateLocal(root, rootDf, y, v, J);
      if (v.cwiseAbs().maxCoeff() <= o.newtonTolerance * scale) break;
      Eigen::FullPivLU<MatrixXd> lu(J);
      if (lu.rank() < n) break;
      y -= lu.solve(v);
      if (!y.allFinite()) return false;
    }
    evaluateLocal(root, rootDf, y, v, J);
    out.x = dlo + y.cwiseProduct(width);
    out.residual = v.cwiseAbs().maxCoeff();
    return (y.array() >= -1e-9).all() && (y.array() <= 1 + 1e-9).all();
  };
  auto addRoot = [&](const SolverRoot& r) {
    for (SolverRoot& q : roots) {
      if (((q.x - r.x).cwiseQuotient(width)).cwiseAbs().maxCoeff() <= o.mergeDistance) {
        if (r.certified && !q.certified) q = r;
        return;
      }
    }
    roots.push_back(r);
  };

  while (!stack.empty()) {
    Box box = std::move(stack.back());
    stack.pop_back();
    if (++st.boxes > o.maxBoxes) throw NotConverged("solver: more than maxBoxes boxes; the system may be degenerate");
    st.maxDepth = std::max(st.maxDepth, box.depth);

    bool discard = false;
    for (const Bernstein& p : box.f) discard = discard || p.excludesZero();
    if (discard) {
      ++st.discarded;
      continue;
    }
    // Precondition with the inverse local Jacobian at the centre (the domain-level derivatives
    // at the box centre, scaled to the box).
    const VectorXd centre = box.lo + 0.5 * (box.hi - box.lo);
    VectorXd fc;
    MatrixXd Jc;
    evaluateLocal(root, rootDf, centre, fc, Jc);
    Jc = Jc * (box.hi - box.lo).asDiagonal();
    Eigen::FullPivLU<MatrixXd> lu(Jc);
    std::vector<Bernstein> g = box.f;
    bool preconditioned = false;
    if (lu.rank() == n) {
      g = combine(lu.inverse(), box.f);
      preconditioned = true;
      for (const Bernstein& p : g) discard = discard || p.excludesZero();
      if (discard) {
        ++st.discarded;
        continue;
      }
    }

    const double boxWidth = (box.hi - box.lo).maxCoeff();
    // Krawczyk on the inflated box X: with Y the preconditioner, K = c - Y g(c) +
    // (I - Y g'(X))(X - c) inside X proves exactly one root in X. In the inflated box's local
    // frame g'(c) = (1 + 2 inf) I, so Y = I / (1 + 2 inf). Tried on small boxes only, where
    // it can succeed; inflation catches roots that lie on a split plane.
    if (preconditioned && boxWidth <= 0.1) {
      const double inf = o.inflation, sc = 1 + 2 * inf;
      std::vector<Bernstein> gi = g;
      for (int k = 0; k < n; ++k)
        for (Bernstein& p : gi) p = p.restricted(k, -inf, 1 + inf);
      bool inside = true;
      const VectorXd c = VectorXd::Constant(n, 0.5);
      for (int i = 0; i < n && inside; ++i) {
        const double centreValue = gi[i].evaluate(c.data());
        double lo = 0.5 - centreValue / sc, hi = lo;
        for (int k = 0; k < n; ++k) {
          const Bernstein d = gi[i].derivative(k);
          const double delta = i == k ? 1.0 : 0.0;
          const double m = std::max(std::abs(delta - d.maxCoeff() / sc), std::abs(delta - d.minCoeff() / sc));
          lo -= 0.5 * m;  // (X - c) is [-1/2, 1/2] in the inflated local frame
          hi += 0.5 * m;
        }
        inside = lo > 0 && hi < 1;
      }
      if (inside) {
        ++st.certified;
        SolverRoot r;
        r.certified = true;
        if (polish(box.lo + 0.5 * (box.hi - box.lo), r)) addRoot(r);
        continue;
      }
    }
    // A small box whose Jacobian is (nearly) singular holds a multiple root or a piece of a
    // root set of positive dimension (a curve through a pole, a tangency along a line):
    // splitting on would only follow it box by box. Report a candidate and stop here.
    const bool stalled = boxWidth <= o.stallWidth && (!preconditioned || lu.rcond() < 1e-9);
    if (boxWidth <= o.minWidth || stalled) {
      SolverRoot r;
      r.certified = false;
      if (polish(box.lo + 0.5 * (box.hi - box.lo), r)) addRoot(r);
      continue;
    }

    // Projected-polyhedron reduction on the preconditioned system.
    bool reduced = false;
    for (int k = 0; k < n && !discard; ++k) {
      Interval range{0, 1};
      for (const Bernstein& p : g) {
        const Interval h = hullZeroRange(p, k);
        range.lo = std::max(range.lo, h.lo);
        range.hi = std::min(range.hi, h.hi);
      }
      if (range.lo > range.hi) {
        discard = true;
        break;
      }
      // Keep a small margin so that a root on the hull's edge is not cut off by rounding.
      const double margin = 1e-9;
      range.lo = std::max(0.0, range.lo - margin);
      range.hi = std::min(1.0, range.hi + margin);
      if (range.hi - range.lo < 0.9) {
        for (Bernstein& p : box.f) p = p.restricted(k, range.lo, range.hi);
        for (Bernstein& p : g) p = p.restricted(k, range.lo, range.hi);
        const double w = box.hi(k) - box.lo(k);
        box.hi(k) = box.lo(k) + range.hi * w;
        box.lo(k) = box.lo(k) + range.lo * w;
        reduced = true;
      }
    }
    if (discard) {
      ++st.discarded;
      continue;
    }
    if (reduced) {
      ++st.reductions;
      ++box.depth;
      stack.push_back(std::move(box));
      continue;
    }
    // Split the widest direction in two.
    int k = 0;
    for (int j = 1; j < n; ++j)
      if (box.hi(j) - box.lo(j) > box.hi(k) - box.lo(k)) k = j;
    Box left = box, right = std::move(box);
    const double mid = 0.5 * (left.lo(k) + left.hi(k));
    for (Bernstein& p : left.f) p = p.restricted(k, 0, 0.5);
    for (Bernstein& p : right.f) p = p.restricted(k, 0.5, 1);
    left.hi(k) = mid;
    right.lo(k) = mid;
    left.depth = right.depth = right.depth + 1;
    stack.push_back(std::move(left));
    stack.push_back(std::move(right));
  }
  if (statsOut) *statsOut = st;
  return roots;
}

}  // namespace tracer
