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
  BernsteinBox b;  // in the domain's local coordinates [0,1]^n; the system restricted to it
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
  const size_t sk = p.stride(k), block = sk * (d + 1);
  const auto& c = p.coeffs();
  for (size_t o = 0; o < c.size(); o += block)
    for (int j = 0; j <= d; ++j)
      for (size_t i = o + j * sk, e = i + sk; i < e; ++i) {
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

// Values and local Jacobian of the system at a local point y (one basis pass per equation,
// Bernstein::evaluateGradient).
void evaluateLocal(const std::vector<Bernstein>& f, const VectorXd& y, VectorXd& value, MatrixXd& J) {
  const int n = static_cast<int>(f.size());
  value.resize(n);
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> rows(n, n);
  for (int i = 0; i < n; ++i) value(i) = f[i].evaluateGradient(y.data(), rows.row(i).data());
  J = rows;
}

// The Krawczyk operator of f in the local frame of its box ([0,1]^n, centre c = 1/2), with
// preconditioner Y and the values fc at the centre: K_i = 1/2 - (Y fc)_i + [-r_i, r_i],
// r_i = 1/2 sum_j |I - Y J(X)|_ij, where J(X) is enclosed entry by entry by the coefficients
// of each f_k's own derivatives (any degrees). Every root in the box lies in K.
std::vector<Interval> krawczyk(const std::vector<Bernstein>& f, const MatrixXd& Y, const VectorXd& fc) {
  const int n = static_cast<int>(f.size());
  MatrixXd jlo(n, n), jhi(n, n);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j) f[k].derivativeRange(j, jlo(k, j), jhi(k, j));
  const VectorXd step = Y * fc;
  std::vector<Interval> K(n);
  for (int i = 0; i < n; ++i) {
    double r = 0;
    for (int j = 0; j < n; ++j) {
      // (Y J)_ij as an interval.
      double lo = 0, hi = 0;
      for (int k = 0; k < n; ++k) {
        const double a = Y(i, k) * jlo(k, j), b = Y(i, k) * jhi(k, j);
        lo += std::min(a, b);
        hi += std::max(a, b);
      }
      const double delta = i == j ? 1.0 : 0.0;
      r += 0.5 * std::max(std::abs(delta - lo), std::abs(delta - hi));
    }
    K[i] = {0.5 - step(i) - r, 0.5 - step(i) + r};
  }
  return K;
}

// p raised to the degrees `to`, the variables that grow least first (as
// Bernstein::addElevated: the intermediate forms stay small).
Bernstein raisedLeastFirst(const Bernstein& p, const std::vector<int>& to) {
  std::vector<int> order(p.vars());
  for (int k = 0; k < p.vars(); ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return double(to[a] + 1) / (p.degree(a) + 1) < double(to[b] + 1) / (p.degree(b) + 1);
  });
  Bernstein r = p;
  for (int k : order)
    if (r.degree(k) != to[k]) r = r.elevatedIn(k, to[k]);
  return r;
}

// Preconditioned system g = A f: g_i is a Bernstein form of the largest degrees of the
// equations (the combination's own arithmetic: f is never carried at a common degree). Each
// equation below those degrees is raised once, and every row combines the raised forms.
// (g and raised keep their storage from box to box: the forms are large, and fresh memory for
// each box cost more than the arithmetic on it.)
void combine(const MatrixXd& A, const std::vector<Bernstein>& f, std::vector<Bernstein>& g,
             std::vector<Bernstein>& raised) {
  const int n = static_cast<int>(f.size());
  std::vector<int> target = f[0].degrees();
  for (int k = 0; k < n; ++k)
    for (size_t v = 0; v < target.size(); ++v) target[v] = std::max(target[v], f[k].degree(static_cast<int>(v)));
  raised.resize(n);
  for (int k = 0; k < n; ++k)
    if (f[k].degrees() != target && !A.col(k).isZero()) raised[k] = raisedLeastFirst(f[k], target);
  g.resize(n);
  for (int i = 0; i < n; ++i) {
    Bernstein& gi = g[i];
    bool first = true;
    for (int k = 0; k < n; ++k) {
      if (A(i, k) == 0) continue;
      const Bernstein& fk = f[k].degrees() == target ? f[k] : raised[k];
      if (first) {
        gi = fk;
        for (double& c : gi.coeffs()) c *= A(i, k);
        first = false;
      } else {
        gi.axpy(A(i, k), fk);
      }
    }
    if (first) gi = Bernstein(target, 0.0);
  }
}

bool sameDegrees(const std::vector<Bernstein>& f) {
  for (const Bernstein& p : f)
    if (p.degrees() != f[0].degrees()) return false;
  return true;
}

}  // namespace

int widestDirection(const VectorXd& lo, const VectorXd& hi) {
  int k = 0;
  for (int j = 1; j < lo.size(); ++j)
    if (hi(j) - lo(j) > hi(k) - lo(k)) k = j;
  return k;
}

BernsteinBox bisectWidest(BernsteinBox& box) {
  const int k = widestDirection(box.lo, box.hi);
  BernsteinBox left{box.lo, box.hi, {}};
  left.f.resize(box.f.size());
  for (size_t i = 0; i < box.f.size(); ++i) {
    Bernstein right;
    box.f[i].halves(k, left.f[i], right);
    box.f[i] = std::move(right);
  }
  const double mid = 0.5 * (box.lo(k) + box.hi(k));
  left.hi(k) = mid;
  box.lo(k) = mid;
  return left;
}

std::vector<SolverRoot> solvePolynomialSystem(const std::vector<Bernstein>& input, const VectorXd& dlo,
                                              const VectorXd& dhi, const SolverOptions& o,
                                              SolverStats* statsOut) {
  const int n = static_cast<int>(input.size());
  if (n == 0) throw InvalidInput("solver: empty system");
  for (const Bernstein& p : input)
    if (p.vars() != n) throw InvalidInput("solver: the system is not square");
  if (dlo.size() != n || dhi.size() != n) throw InvalidInput("solver: the domain has the wrong dimension");

  std::vector<Bernstein> root = input;
  if (o.elevateToCommonDegree) {
    std::vector<int> degrees(n, 0);
    for (const Bernstein& p : input)
      for (int k = 0; k < n; ++k) degrees[k] = std::max(degrees[k], p.degree(k));
    for (Bernstein& p : root) p = p.elevated(degrees);
  }
  // Equations of one degree vector combine into preconditioned Bernstein forms; otherwise the
  // Krawczyk operator takes their place (see the header).
  const bool combinable = sameDegrees(root);
  double scale = 0;
  for (const Bernstein& p : root)
    for (double c : p.coeffs()) scale = std::max(scale, std::abs(c));
  if (scale == 0) scale = 1;
  const VectorXd width = dhi - dlo;
  SolverStats st;
  std::vector<SolverRoot> roots;
  std::vector<Box> stack;
  stack.push_back({{VectorXd::Zero(n), VectorXd::Ones(n), root}, 0});

  // Newton on the domain-local system from y; returns true if it converges inside [0,1]^n.
  auto polish = [&](VectorXd y, SolverRoot& out) {
    VectorXd v;
    MatrixXd J;
    for (int it = 0; it < 30; ++it) {
      evaluateLocal(root, y, v, J);
      if (v.cwiseAbs().maxCoeff() <= o.newtonTolerance * scale) break;
      Eigen::FullPivLU<MatrixXd> lu(J);
      if (lu.rank() < n) break;
      y -= lu.solve(v);
      if (!y.allFinite()) return false;
    }
    evaluateLocal(root, y, v, J);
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
  // Keep a small margin so that a root on the hull's edge is not cut off by rounding.
  const double margin = 1e-9;

  // Work forms of a box, their storage kept from box to box: the preconditioned system, the
  // raised equations it combines, the inflated copies of the Krawczyk test.
  std::vector<Bernstein> g, raised, gi, fi;
  while (!stack.empty()) {
    Box box = std::move(stack.back());
    stack.pop_back();
    if (++st.boxes > o.maxBoxes) throw NotConverged("solver: more than maxBoxes boxes; the system may be degenerate");
    st.maxDepth = std::max(st.maxDepth, box.depth);
    VectorXd& blo = box.b.lo;
    VectorXd& bhi = box.b.hi;
    std::vector<Bernstein>& bf = box.b.f;

    bool discard = false;
    for (const Bernstein& p : bf) discard = discard || p.excludesZero();
    if (discard) {
      ++st.discarded;
      continue;
    }
    // Precondition with the inverse local Jacobian at the centre (the domain-level derivatives
    // at the box centre, scaled to the box; values and gradients in one pass over each root
    // equation, Bernstein::evaluateGradient: at a (12, 20, 5, 4) equation a tenth of the cost of
    // evaluating it and its four derivative forms by de Casteljau).
    const VectorXd centre = blo + 0.5 * (bhi - blo);
    VectorXd fc;
    MatrixXd Jc;
    evaluateLocal(root, centre, fc, Jc);
    Jc = Jc * (bhi - blo).asDiagonal();
    Eigen::FullPivLU<MatrixXd> lu(Jc);
    const bool preconditioned = lu.rank() == n;
    MatrixXd Y;
    if (!preconditioned) g = bf;
    if (preconditioned) {
      Y = lu.inverse();
      combine(Y, bf, g, raised);
      for (const Bernstein& p : g) discard = discard || p.excludesZero();
      if (discard) {
        ++st.discarded;
        continue;
      }
    }

    const double boxWidth = (bhi - blo).maxCoeff();
    // Krawczyk on the inflated box X: with Y the preconditioner, K = c - Y f(c) +
    // (I - Y f'(X))(X - c) inside X proves exactly one root in X. In the inflated box's local
    // frame the Jacobian at c is (1 + 2 inf) Jc. Tried on small boxes only, where it can
    // succeed; inflation catches roots that lie on a split plane.
    if (preconditioned && boxWidth <= 0.1) {
      const double inf = o.inflation, sc = 1 + 2 * inf;
      bool inside = true;
      if (combinable) {
        // g'(c) = (1 + 2 inf) I in the inflated frame: Y = I / (1 + 2 inf), and the derivative
        // enclosures of g itself.
        gi = g;
        for (int k = 0; k < n; ++k)
          for (Bernstein& p : gi) p.restrictTo(k, -inf, 1 + inf);
        const VectorXd c = VectorXd::Constant(n, 0.5);
        for (int i = 0; i < n && inside; ++i) {
          const double centreValue = gi[i].evaluate(c.data());
          double lo = 0.5 - centreValue / sc, hi = lo;
          for (int k = 0; k < n; ++k) {
            double dlo_, dhi_;
            gi[i].derivativeRange(k, dlo_, dhi_);
            const double delta = i == k ? 1.0 : 0.0;
            const double m = std::max(std::abs(delta - dhi_ / sc), std::abs(delta - dlo_ / sc));
            lo -= 0.5 * m;  // (X - c) is [-1/2, 1/2] in the inflated local frame
            hi += 0.5 * m;
          }
          inside = lo > 0 && hi < 1;
        }
      } else {
        // K_i is centred at 1/2 - (Y f(c))_i / sc with a radius >= 0: a Newton step of half the
        // box or more in some direction leaves K outside (0, 1) whatever the enclosure of the
        // Jacobian, which is then not formed (the same step as krawczyk's, so the same answer).
        const MatrixXd Ys = Y / sc;
        const VectorXd step = Ys * fc;
        inside = (step.array().abs() < 0.5).all();
        if (inside) {
          fi = bf;
          for (int k = 0; k < n; ++k)
            for (Bernstein& p : fi) p.restrictTo(k, -inf, 1 + inf);
          for (const Interval& r : krawczyk(fi, Ys, fc)) inside = inside && r.lo > 0 && r.hi < 1;
        }
      }
      if (inside) {
        ++st.certified;
        SolverRoot r;
        r.certified = true;
        if (polish(centre, r)) addRoot(r);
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
      if (polish(centre, r)) addRoot(r);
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
      range.lo = std::max(0.0, range.lo - margin);
      range.hi = std::min(1.0, range.hi + margin);
      if (range.hi - range.lo < 0.9) {
        // Only the system is restricted: every direction's range comes from the box's g as
        // formed (at high degrees restricting g for the next directions cost more than the
        // tighter ranges saved: the pipe shell's search 0.088 -> 0.075 s, 247 -> 280 boxes),
        // and the reduced box forms its own.
        for (Bernstein& p : bf) p.restrictTo(k, range.lo, range.hi);
        const double w = bhi(k) - blo(k);
        bhi(k) = blo(k) + range.hi * w;
        blo(k) = blo(k) + range.lo * w;
        reduced = true;
      }
    }
    // The reduced system's sign test at once (what the reduced box would begin with): with the
    // ranges of every direction from g as formed, a system of no root in the box is often
    // left a sliver that this test removes.
    for (const Bernstein& p : bf) discard = discard || (reduced && p.excludesZero());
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
    const int depth = box.depth + 1;
    Box left{bisectWidest(box.b), depth};
    box.depth = depth;
    stack.push_back(std::move(left));
    stack.push_back(std::move(box));
  }
  if (statsOut) *statsOut = st;
  return roots;
}

}  // namespace tracer
