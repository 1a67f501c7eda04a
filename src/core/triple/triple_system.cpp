#include "tracer/triple/triple_system.h"

#include <algorithm>
#include <cmath>
#include <functional>

#include "tracer/core/error.h"

namespace tracer {
namespace {

constexpr double kCellGrowth = 1e-6;  // relative growth of each cell triple's box
constexpr int kPrefilterSplits = 1024;  // subdivisions of the cheap prefilter per cell triple

// The layer idx_k = 0 of p: its restriction to x_k = 0, one variable fewer (for a polynomial
// that is constant in x_k, the polynomial itself).
Bernstein firstLayer(const Bernstein& p, int k) {
  std::vector<int> deg;
  for (int j = 0; j < p.vars(); ++j)
    if (j != k) deg.push_back(p.degree(j));
  Bernstein r(deg);
  const size_t sk = p.stride(k), dk = static_cast<size_t>(p.degree(k)) + 1;
  for (size_t f = 0; f < r.size(); ++f) r.coeffs()[f] = p.coeffs()[(f / sk) * sk * dk + f % sk];
  return r;
}

using Vec3B = std::vector<Bernstein>;  // a vector polynomial: 3 components

Vec3B cross(const Vec3B& a, const Vec3B& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

Vec3B lifted(const Vec3B& v, int vars, const std::vector<int>& map) {
  Vec3B r;
  for (const Bernstein& p : v) r.push_back(liftVariables(p, vars, map));
  return r;
}

// X^ = X with D^ D cancelled: N^ D - N D^ (3 polynomials), both cells already lifted.
void appendCoincidence(const Vec3B& Na, const Bernstein& Da, const Vec3B& Nb, const Bernstein& Db,
                       std::vector<Bernstein>& f) {
  for (int k = 0; k < 3; ++k) f.push_back(Nb[k] * Da - Na[k] * Db);
}

// The six coincidence equations in 7 variables (s, s^, s~, t).
std::vector<Bernstein> coincidenceOverTime(const DeformedCell& a, const DeformedCell& b, const DeformedCell& c) {
  const std::vector<int> mapA = {0, 1, 6}, mapB = {2, 3, 6}, mapC = {4, 5, 6};
  const Vec3B Na = lifted({a.N[0], a.N[1], a.N[2]}, 7, mapA);
  const Bernstein Da = liftVariables(a.D, 7, mapA);
  std::vector<Bernstein> f;
  appendCoincidence(Na, Da, lifted({b.N[0], b.N[1], b.N[2]}, 7, mapB), liftVariables(b.D, 7, mapB), f);
  appendCoincidence(Na, Da, lifted({c.N[0], c.N[1], c.N[2]}, 7, mapC), liftVariables(c.D, 7, mapC), f);
  return f;
}

// [n n^ n~] in 7 variables.
Bernstein eventEquation(const Vec3B& na, const Vec3B& nb, const Vec3B& nc) {
  const std::vector<int> mapA = {0, 1, 6};
  // n^ x n~ first in B's and C's variables only (5 of them), then the dot product with n: the
  // big 7-variable products are formed once.
  const Vec3B bc = cross(lifted(nb, 5, {0, 1, 4}), lifted(nc, 5, {2, 3, 4}));
  Bernstein triple;
  for (int k = 0; k < 3; ++k) {
    const Bernstein term = liftVariables(na[k], 7, mapA) * liftVariables(bc[k], 7, {2, 3, 4, 5, 6});
    triple = k == 0 ? term : triple + term;
  }
  return triple;
}

// The hull [hlo, hhi] (local coordinates) of the sub-boxes where every polynomial of f and the
// event equation g may vanish, after breadth-first subdivision of f with `budget` splits (sign
// tests only); false if there is none. The coincidence equations are cheap (low degree);
// running them first keeps the expensive event equation off cell triples that the curve of
// triple points does not cross, and off most of the others. g (made only if some leaf
// survives) is then taken down the same split tree, depth first, only into subtrees that hold
// surviving leaves.
bool prefilterHull(const std::vector<Bernstein>& f, const std::function<Bernstein()>& eventEquation, int budget,
                   Eigen::VectorXd& hlo, Eigen::VectorXd& hhi) {
  const int n = f[0].vars();
  struct Node {
    Eigen::VectorXd lo, hi;
    int left = -1;      // children left, left + 1 (split nodes)
    bool leaf = false;  // a surviving leaf
    int leaves = 0;     // surviving leaves below (or this one)
  };
  std::vector<BernsteinBox> queue{{Eigen::VectorXd::Zero(n), Eigen::VectorXd::Ones(n), f}};
  std::vector<Node> nodes{{queue[0].lo, queue[0].hi}};
  std::vector<int> parent{-1};
  int splits = 0;
  for (size_t q = 0; q < queue.size(); ++q) {
    BernsteinBox b = std::move(queue[q]);
    bool out = false;
    for (const Bernstein& p : b.f) out = out || p.excludesZero();
    if (out) continue;
    if (splits >= budget) {
      nodes[q].leaf = true;
      continue;
    }
    ++splits;
    BernsteinBox l = bisectWidest(b);
    nodes[q].left = static_cast<int>(queue.size());
    for (BernsteinBox* c : {&l, &b}) {
      nodes.push_back({c->lo, c->hi});
      parent.push_back(static_cast<int>(q));
      queue.push_back(std::move(*c));
    }
  }
  for (int q = static_cast<int>(nodes.size()) - 1; q >= 0; --q) {
    if (nodes[q].leaf) nodes[q].leaves = 1;
    if (parent[q] >= 0) nodes[parent[q]].leaves += nodes[q].leaves;
  }
  hlo = Eigen::VectorXd::Constant(n, 2);
  hhi = Eigen::VectorXd::Constant(n, -1);
  if (nodes[0].leaves == 0) return false;
  // Depth first: g restricted to each node by halving its parent's form (the split tree's own
  // bisections).
  std::vector<std::pair<int, BernsteinBox>> stack;
  stack.push_back({0, {nodes[0].lo, nodes[0].hi, {eventEquation()}}});
  while (!stack.empty()) {
    auto [q, b] = std::move(stack.back());
    stack.pop_back();
    if (b.f[0].excludesZero()) continue;
    if (nodes[q].leaf) {
      hlo = hlo.cwiseMin(b.lo);
      hhi = hhi.cwiseMax(b.hi);
      continue;
    }
    BernsteinBox l = bisectWidest(b);
    if (nodes[nodes[q].left + 1].leaves > 0) stack.push_back({nodes[q].left + 1, std::move(b)});
    if (nodes[nodes[q].left].leaves > 0) stack.push_back({nodes[q].left, std::move(l)});
  }
  return !(hlo.array() > hhi.array()).any();
}

}  // namespace

Bernstein lowerDegree(const Bernstein& p, int k, double tolerance) {
  double scale = 0;
  for (double c : p.coeffs()) scale = std::max(scale, std::abs(c));
  Bernstein cur = p;
  while (cur.degree(k) > 0) {
    const int d = cur.degree(k);
    std::vector<int> deg = cur.degrees();
    deg[k] = d - 1;
    Bernstein q(deg);
    const size_t sk = cur.stride(k);
    bool exact = true;
    for (size_t m = 0; m < q.size() / d && exact; ++m) {
      const size_t outer = m / sk, inner = m % sk;
      const double* b = &cur.coeffs()[outer * sk * (d + 1) + inner];
      double* c = &q.coeffs()[outer * sk * d + inner];
      // Elevation: b_j = (j/d) c_{j-1} + (1 - j/d) c_j; solved from the left, checked at b_d.
      c[0] = b[0];
      for (int j = 1; j < d; ++j) c[j * sk] = (b[j * sk] - double(j) / d * c[(j - 1) * sk]) / (1 - double(j) / d);
      exact = std::abs(b[d * sk] - c[(d - 1) * sk]) <= tolerance * scale;
    }
    if (!exact) break;
    cur = std::move(q);
  }
  return cur;
}

std::vector<Bernstein> normalNumerator(const DeformedCell& c) {
  const Vec3B N = {c.N[0], c.N[1], c.N[2]};
  Vec3B N0, N1;
  for (const Bernstein& p : N) {
    N0.push_back(p.derivative(0));
    N1.push_back(p.derivative(1));
  }
  const Bernstein D0 = c.D.derivative(0), D1 = c.D.derivative(1);
  // (N_0 D - N D_0) x (N_1 D - N D_1) = D [D (N_0 x N_1) - D_1 (N_0 x N) - D_0 (N x N_1)].
  const Vec3B a = cross(N0, N1), b = cross(N0, N), e = cross(N, N1);
  Vec3B n;
  // The nominal degrees (3m - 1, 3n - 1) exceed the true ones (3m - 2, 3n - 2) for a rational
  // patch of degrees (m, n): the leading terms cancel. Lowering them makes the event system's
  // big product about three times smaller for a sphere.
  for (int k = 0; k < 3; ++k) {
    Bernstein p = c.D * a[k] - D1 * b[k] - D0 * e[k];
    for (int v = 0; v < 3; ++v) p = lowerDegree(p, v);
    n.push_back(std::move(p));
  }
  // Each component keeps its own degrees (products and sums take any shapes; the solver keeps
  // every equation's own degrees).
  return n;
}

std::vector<Bernstein> tripleSystemAtTime(const DeformedCell& a, const DeformedCell& b,
                                          const DeformedCell& c) {
  // The cells' t variable (index 2) is constant at a single time: drop it.
  auto at = [](const DeformedCell& x, const std::vector<int>& map, Vec3B& N, Bernstein& D) {
    N.clear();
    for (const Bernstein& p : x.N) N.push_back(liftVariables(firstLayer(p, 2), 6, map));
    D = liftVariables(firstLayer(x.D, 2), 6, map);
  };
  Vec3B Na, Nb, Nc;
  Bernstein Da, Db, Dc;
  at(a, {0, 1}, Na, Da);
  at(b, {2, 3}, Nb, Db);
  at(c, {4, 5}, Nc, Dc);
  std::vector<Bernstein> f;
  appendCoincidence(Na, Da, Nb, Db, f);
  appendCoincidence(Na, Da, Nc, Dc, f);
  return f;
}

std::vector<Bernstein> tripleEventSystem(const DeformedCell& a, const DeformedCell& b,
                                         const DeformedCell& c) {
  std::vector<Bernstein> f = coincidenceOverTime(a, b, c);
  f.push_back(eventEquation(normalNumerator(a), normalNumerator(b), normalNumerator(c)));
  return f;
}

std::vector<TripleVector> solveTripleSystems(const TripleSurfaces& s, double t0, double t1,
                                             bool withTime, const SolverOptions& options,
                                             TripleSolveStats* statsOut) {
  const double lo = withTime ? std::min(t0, t1) : t0, hi = withTime ? std::max(t0, t1) : t0;
  // A rigid motion's systems hold on its time pieces only (motion_forms.h): each on its own.
  if (const std::vector<double> cuts = timePieces({&s.a(), &s.b(), &s.c()}, lo, hi); withTime && cuts.size() > 2) {
    std::vector<TripleVector> all;
    TripleSolveStats sum;
    for (size_t i = 0; i + 1 < cuts.size(); ++i) {
      TripleSolveStats st;
      const std::vector<TripleVector> part = solveTripleSystems(s, cuts[i], cuts[i + 1], true, options, &st);
      all.insert(all.end(), part.begin(), part.end());
      for (auto [to, from] : {std::pair{&sum.cellTriples, st.cellTriples}, {&sum.triplesSolved, st.triplesSolved},
                              {&sum.triplesEvent, st.triplesEvent}, {&sum.roots, st.roots}})
        *to += from;
      sum.solver += st.solver;
    }
    if (statsOut) *statsOut = sum;
    return all;
  }
  const std::vector<DeformedCell> cells[3] = {deformedCells(s.a(), lo, hi), deformedCells(s.b(), lo, hi),
                                              deformedCells(s.c(), lo, hi)};
  std::vector<Vec3B> normals[3];
  if (withTime)
    for (int k = 0; k < 3; ++k)
      for (const DeformedCell& c : cells[k]) normals[k].push_back(normalNumerator(c));
  const int n = withTime ? 7 : 6;
  const double slack = 1e-9 * s.size();
  TripleSolveStats st;
  std::vector<TripleVector> out;
  for (size_t i = 0; i < cells[0].size(); ++i) {
    const DeformedCell& a = cells[0][i];
    for (size_t j = 0; j < cells[1].size(); ++j) {
      const DeformedCell& b = cells[1][j];
      const Vec3 abLo = a.lo.cwiseMax(b.lo), abHi = a.hi.cwiseMin(b.hi);
      if (((abLo.array() - slack) > abHi.array()).any()) {
        st.cellTriples += static_cast<long>(cells[2].size());
        continue;
      }
      for (size_t k = 0; k < cells[2].size(); ++k) {
        const DeformedCell& c = cells[2][k];
        ++st.cellTriples;
        // The three bounding boxes (over the time interval) must have a common point.
        if (((abLo.cwiseMax(c.lo).array() - slack) > abHi.cwiseMin(c.hi).array()).any()) continue;
        ++st.triplesSolved;
        std::vector<Bernstein> f = withTime ? coincidenceOverTime(a, b, c) : tripleSystemAtTime(a, b, c);
        Eigen::VectorXd dlo(n), dhi(n);
        const ParamBox* boxes[3] = {&a.box, &b.box, &c.box};
        for (int q = 0; q < 3; ++q) {
          dlo(2 * q) = boxes[q]->u0, dlo(2 * q + 1) = boxes[q]->v0;
          dhi(2 * q) = boxes[q]->u1, dhi(2 * q + 1) = boxes[q]->v1;
        }
        if (withTime) dlo(6) = lo, dhi(6) = hi;
        for (int v = 0; v < n; ++v) {
          const double w = dhi(v) - dlo(v);
          if (!(w > 0)) continue;
          double lower = -kCellGrowth, upper = 1 + kCellGrowth;
          if (v < 6) {
            const Surface& base = s.owner(v).base();
            const int dir = v % 2;
            if (base.pole(dir, 0) && std::abs(dlo(v) - base.box().lower(dir)) <= 1e-12 * w) lower = kCellGrowth;
            if (base.pole(dir, 1) && std::abs(dhi(v) - base.box().upper(dir)) <= 1e-12 * w) upper = 1 - kCellGrowth;
          }
          for (Bernstein& p : f) p.restrictTo(v, lower, upper);
          const double lo0 = dlo(v);
          dlo(v) = lo0 + lower * w;
          dhi(v) = lo0 + upper * w;
        }
        if (withTime) {
          // Only where the curve of triple points may pass and the event equation may vanish:
          // the hull of those sub-boxes.
          // The event equation onto the grown (or pole-shrunk) cell triple's box, as f above.
          Bernstein g;
          auto makeEvent = [&] {
            g = eventEquation(normals[0][i], normals[1][j], normals[2][k]);
            for (int v = 0; v < n; ++v) {
              const double full = v == 6 ? hi - lo : boxes[v / 2]->extent(v % 2);
              const double a0 = (dlo(v) - (v == 6 ? lo : boxes[v / 2]->lower(v % 2))) / full;
              if (full > 0) g.restrictTo(v, a0, a0 + (dhi(v) - dlo(v)) / full);
            }
            return g;
          };
          Eigen::VectorXd hlo, hhi;
          if (!prefilterHull(f, makeEvent, kPrefilterSplits, hlo, hhi)) continue;
          ++st.triplesEvent;
          for (int v = 0; v < n; ++v) {
            const double w = dhi(v) - dlo(v);
            // Everything onto the hull grown by a sliver (a root on its face is kept).
            const double l = std::max(0.0, hlo(v) - kCellGrowth), u = std::min(1.0, hhi(v) + kCellGrowth);
            if (w > 0 && (l > 0 || u < 1)) {
              for (Bernstein& p : f) p.restrictTo(v, l, u);
              g.restrictTo(v, l, u);
              const double lo0 = dlo(v);
              dlo(v) = lo0 + l * w;
              dhi(v) = lo0 + u * w;
            }
          }
          f.push_back(std::move(g));
        }
        SolverStats ss;
        const std::vector<SolverRoot> roots = solvePolynomialSystem(f, dlo, dhi, options, &ss);
        st.solver += ss;
        for (const SolverRoot& r : roots) {
          ++st.roots;
          TripleVector y;
          y.head<6>() = r.x.head<6>();
          y(6) = withTime ? r.x(6) : t0;
          if (withTime && (y(6) < lo - 1e-12 * (hi - lo) || y(6) > hi + 1e-12 * (hi - lo))) continue;
          if (!s.inside(y, 1e-12)) continue;
          out.push_back(s.wrap(y));
        }
      }
    }
  }
  if (statsOut) *statsOut = st;
  return out;
}

}  // namespace tracer
