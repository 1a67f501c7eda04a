#include "tracer/track/transition.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "tracer/core/error.h"
#include "tracer/core/tangent_coordinates.h"
#include "tracer/track/degenerate.h"
#include "tracer/track/transition_system.h"

namespace tracer {

namespace {
constexpr double kCellGrowth = 1e-6;  // relative growth of each cell pair's box

// A cone that holds the normal direction N = X_u x X_v of a cell over its (slightly grown) box
// and the whole time interval: every value of the normal numerator is a non-negative
// combination of its Bernstein coefficient vectors, so a cone round all of them holds it.
// `valid` is false where the coefficients spread over a half-space or more (no exclusion).
struct NormalCone {
  Vec3 axis = Vec3::Zero();
  double angle = M_PI;
  bool valid = false;
};

NormalCone normalCone(const DeformedCell& c) {
  std::vector<Bernstein> tu = tangentNumerator(c, 0), tv = tangentNumerator(c, 1);
  Bernstein n[3] = {tu[1] * tv[2] - tu[2] * tv[1], tu[2] * tv[0] - tu[0] * tv[2],
                    tu[0] * tv[1] - tu[1] * tv[0]};
  std::vector<int> deg = n[0].degrees();
  for (const Bernstein& q : n)
    for (int k = 0; k < q.vars(); ++k) deg[k] = std::max(deg[k], q.degree(k));
  for (Bernstein& q : n) {
    if (q.degrees() != deg) q = q.elevated(deg);
    q.restrictTo(0, -kCellGrowth, 1 + kCellGrowth);
    q.restrictTo(1, -kCellGrowth, 1 + kCellGrowth);
  }
  NormalCone cone;
  const size_t m = n[0].size();
  double largest = 0;
  for (size_t k = 0; k < m; ++k)
    largest = std::max(largest, Vec3(n[0].coeffs()[k], n[1].coeffs()[k], n[2].coeffs()[k]).norm());
  if (!(largest > 0)) return cone;
  Vec3 sum = Vec3::Zero();
  for (size_t k = 0; k < m; ++k) {
    const Vec3 v(n[0].coeffs()[k], n[1].coeffs()[k], n[2].coeffs()[k]);
    if (v.norm() > 1e-14 * largest) sum += v.normalized();
  }
  if (!(sum.norm() > 0)) return cone;
  cone.axis = sum.normalized();
  double worst = 0;
  for (size_t k = 0; k < m; ++k) {
    const Vec3 v(n[0].coeffs()[k], n[1].coeffs()[k], n[2].coeffs()[k]);
    if (!(v.norm() > 1e-14 * largest)) continue;
    worst = std::max(worst, std::acos(std::clamp(v.normalized().dot(cone.axis), -1.0, 1.0)));
  }
  cone.angle = worst;
  cone.valid = worst < 0.5 * M_PI;
  return cone;
}

// False if no normal in cone a is parallel (either way) to one in cone b: then the pair
// holds no transition point ([X_i X^_0 X^_1] = 0 for both i needs N parallel to N^).
bool mayBeParallel(const NormalCone& a, const NormalCone& b) {
  if (!a.valid || !b.valid) return true;
  const double between = std::acos(std::clamp(std::abs(a.axis.dot(b.axis)), 0.0, 1.0));
  return between <= a.angle + b.angle + 1e-9;
}

}  // namespace

std::string toString(TransitionType type) {
  switch (type) {
    case TransitionType::Minimum: return "minimum";
    case TransitionType::Maximum: return "maximum";
    case TransitionType::Saddle: return "saddle";
    case TransitionType::Degenerate: return "degenerate";
  }
  return "?";
}

void classifyTransition(const IntersectionPair& pair, TransitionPoint& p, double degenerateRatio) {
  const DeformedD2 x = pair.a().d2(p.s, p.t), y = pair.b().d2(p.sh, p.t);
  const Vec3 Nh = y.X0.cross(y.X1);
  const Vec3 dU = y.U - x.U;
  const double T01d = Nh.dot(dU);  // [X^_0 X^_1 dU]
  if (!(std::abs(T01d) > 1e-14 * Nh.norm() * (dU.norm() + 1e-300)))
    throw DegenerateGeometry("transition: the relative motion is tangent to the surfaces at a transition point");
  // First order: X_i = sigma_0i X^_0 + sigma_1i X^_1 (X_i lies in B's tangent plane there).
  for (int i = 0; i < 2; ++i) {
    Vec2 c;
    if (!tangentCoordinates(y.X0, y.X1, i == 0 ? x.X0 : x.X1, c))
      throw DegenerateGeometry("transition: B's parametrisation is singular at a transition point");
    p.sigma.col(i) = c;
  }
  const Vec3 Xij[2][2] = {{x.X00, x.X01}, {x.X01, x.X11}};
  const Vec3 Yab[2][2] = {{y.X00, y.X01}, {y.X01, y.X11}};
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 2; ++j) {
      double h = Nh.dot(Xij[i][j]);
      for (int a = 0; a < 2; ++a)
        for (int b = 0; b < 2; ++b) h -= p.sigma(a, i) * p.sigma(b, j) * Nh.dot(Yab[a][b]);
      p.hessian(i, j) = h / T01d;
    }
  }
  const double det = p.hessian.determinant(), scale = p.hessian.squaredNorm();
  if (!(std::abs(det) > degenerateRatio * scale))
    p.type = TransitionType::Degenerate;
  else if (det < 0)
    p.type = TransitionType::Saddle;
  else
    p.type = p.hessian.trace() > 0 ? TransitionType::Minimum : TransitionType::Maximum;
  p.point = 0.5 * (x.X + y.X);
}

std::vector<TransitionPoint> findTransitionPoints(const IntersectionPair& pair, double t0, double t1,
                                                  const TransitionOptions& o, TransitionStats* statsOut) {
  const double lo = std::min(t0, t1), hi = std::max(t0, t1);
  // A rigid motion's systems hold on its time pieces only (motion_forms.h): each piece on its
  // own, the points merged (one on a piece's end is found from both sides).
  if (const std::vector<double> cuts = timePieces({&pair.a(), &pair.b()}, lo, hi); cuts.size() > 2) {
    std::vector<TransitionPoint> all;
    TransitionStats sum;
    for (size_t i = 0; i + 1 < cuts.size(); ++i) {
      TransitionStats st;
      for (TransitionPoint& p : findTransitionPoints(pair, cuts[i], cuts[i + 1], o, &st))
        if (std::none_of(all.begin(), all.end(), [&](const TransitionPoint& q) {
              return q.type == p.type && std::abs(q.t - p.t) <= 1e-9 * (hi - lo) &&
                     (q.point - p.point).norm() <= 1e-7 * pair.size();
            }))
          all.push_back(std::move(p));
      for (auto [to, from] : {std::pair{&sum.cellPairs, st.cellPairs}, {&sum.pairsConeCulled, st.pairsConeCulled},
                              {&sum.pairsSolved, st.pairsSolved}, {&sum.rootsFound, st.rootsFound},
                              {&sum.rootSetPairs, st.rootSetPairs}, {&sum.singularRoots, st.singularRoots}})
        *to += from;
      sum.solver += st.solver;
    }
    if (statsOut) *statsOut = sum;
    return all;
  }
  // In the moving frame of a rigidly moving face, where its normal does not turn (lower degrees).
  const RigidMotion* frame = systemFrame(pair.a(), pair.b());
  const std::vector<DeformedCell> ca = deformedCells(pair.a(), lo, hi, frame);
  const std::vector<DeformedCell> cb = deformedCells(pair.b(), lo, hi, frame);
  TransitionStats st;
  std::vector<TransitionPoint> points;
  std::vector<RootSetPoint> setPoints;  // found on pairs that hold a root set
  const double slack = 1e-9 * pair.size();
  // Normal cones, made on first use (only cells whose boxes meet another's need one).
  std::vector<NormalCone> coneA(ca.size()), coneB(cb.size());
  std::vector<bool> hasA(ca.size(), false), hasB(cb.size(), false);
  for (size_t ia = 0; ia < ca.size(); ++ia) {
    const DeformedCell& a = ca[ia];
    for (size_t ib = 0; ib < cb.size(); ++ib) {
      const DeformedCell& b = cb[ib];
      ++st.cellPairs;
      if (((a.lo.array() - slack) > b.hi.array()).any() || ((b.lo.array() - slack) > a.hi.array()).any()) continue;
      if (o.normalCones) {
        if (!hasA[ia]) coneA[ia] = normalCone(a), hasA[ia] = true;
        if (!hasB[ib]) coneB[ib] = normalCone(b), hasB[ib] = true;
        if (!mayBeParallel(coneA[ia], coneB[ib])) {
          ++st.pairsConeCulled;
          continue;
        }
      }
      ++st.pairsSolved;
      Eigen::VectorXd dlo(5), dhi(5);
      dlo << a.box.u0, a.box.v0, b.box.u0, b.box.v0, lo;
      dhi << a.box.u1, a.box.v1, b.box.u1, b.box.v1, hi;
      // A root on a cell boundary (a knot, often where symmetric geometry puts it) is decided by
      // rounding in the boundary coefficients: solve on the box grown by a sliver, and merge.
      // A side on a pole row is shrunk instead: there the equations hold along the whole row
      // (its u is arbitrary), a root set of positive dimension that is no transition (limit: a
      // transition exactly at a pole is not found).
      std::vector<Bernstein> f = transitionSystem(a, b);
      const Surface* owner[5] = {&pair.a().base(), &pair.a().base(), &pair.b().base(), &pair.b().base(), nullptr};
      for (int k = 0; k < 5; ++k) {
        const double w = dhi(k) - dlo(k);
        double lower = -kCellGrowth, upper = 1 + kCellGrowth;
        if (owner[k]) {
          const int dir = k % 2;
          const ParamBox& box = owner[k]->box();
          if (owner[k]->pole(dir, 0) && std::abs(dlo(k) - box.lower(dir)) <= 1e-12 * w) lower = kCellGrowth;
          if (owner[k]->pole(dir, 1) && std::abs(dhi(k) - box.upper(dir)) <= 1e-12 * w) upper = 1 - kCellGrowth;
        }
        for (Bernstein& p : f) p = p.restricted(k, lower, upper);
        const double lo0 = dlo(k);
        dlo(k) = lo0 + lower * w;
        dhi(k) = lo0 + upper * w;
      }
      // A root set of positive dimension (a contact along a curve or over an area) makes the
      // solver chase it box by box: past a budget, explore the pair for such a set, and solve it
      // in full only where there is none.
      SolverStats ss;
      std::vector<SolverRoot> roots;
      {
        SolverOptions budgeted = o.solver;
        budgeted.maxBoxes = std::min(o.solver.maxBoxes, o.setBudget);
        bool over = false;
        try {
          roots = solvePolynomialSystem(f, dlo, dhi, budgeted, &ss);
        } catch (const NotConverged&) {
          over = true;
        }
        st.solver += ss;
        if (over) {
          const std::vector<RootSetPoint> found = exploreRootSet(pair, a.box, lo, hi);
          if (!rootSets(pair, found, 1e-8 * (hi - lo)).empty()) {
            ++st.rootSetPairs;
            setPoints.insert(setPoints.end(), found.begin(), found.end());
            // Regular roots the exploration met on the way are transitions too (limit: others
            // on this pair are not searched for).
            for (const RootSetPoint& r : found) {
              if (r.rank < 5) continue;
              TransitionPoint p;
              p.s = r.s;
              p.sh = r.sh;
              p.t = r.t;
              try {
                classifyTransition(pair, p, o.degenerateRatio);
              } catch (const DegenerateGeometry&) {
                continue;
              }
              if (std::none_of(points.begin(), points.end(), [&](const TransitionPoint& q) {
                    return std::abs(q.t - p.t) <= 1e-9 * (hi - lo) && (q.point - p.point).norm() <= 1e-7 * pair.size();
                  }))
                points.push_back(p);
            }
            continue;
          }
          ss = SolverStats{};
          SolverOptions full = o.solver;
          full.maxBoxes = std::min(o.solver.maxBoxes, o.pairBudget);
          roots = solvePolynomialSystem(f, dlo, dhi, full, &ss);
          st.solver += ss;
        }
      }
      for (const SolverRoot& r : roots) {
        ++st.rootsFound;
        if (r.x(4) < lo - 1e-12 * (hi - lo) || r.x(4) > hi + 1e-12 * (hi - lo)) continue;
        if (!pair.a().base().contains(Vec2(r.x(0), r.x(1)), 1e-12) ||
            !pair.b().base().contains(Vec2(r.x(2), r.x(3)), 1e-12))
          continue;
        TransitionPoint p;
        p.s = Vec2(r.x(0), r.x(1));
        p.sh = Vec2(r.x(2), r.x(3));
        p.t = r.x(4);
        p.certified = r.certified;
        // At a singular point of a parametrisation (a sphere's pole) X_0 x X_1 = 0 and the
        // triple products vanish whatever the tangent planes do: keep only roots where both
        // normals exist and are parallel.
        {
          const DeformedD1 x = pair.a().d1(p.s, p.t), y = pair.b().d1(p.sh, p.t);
          const Vec3 n = x.normal(), nh = y.normal();
          const double scale = x.X0.norm() * x.X1.norm() * y.X0.norm() * y.X1.norm();
          if (!(n.norm() * nh.norm() > 1e-8 * scale)) {
            ++st.singularRoots;
            continue;
          }
          if (n.normalized().cross(nh.normalized()).norm() > 1e-6) continue;
        }
        // An uncertified candidate where the Jacobian is singular is a degenerate point (the
        // solver leaves several near it, at its stall width): polish it onto the point itself
        // (Gauss-Newton converges there too, if linearly), and merge the cluster.
        int rank = 5;
        if (!p.certified) {
          Vec2 s = p.s, sh = p.sh;
          double t = p.t;
          int rk = 5;
          if (polishTransition(pair, s, sh, t, &rk) && pair.a().base().contains(s, 1e-12) &&
              pair.b().base().contains(sh, 1e-12)) {
            p.s = s;
            p.sh = sh;
            p.t = t;
            rank = rk;
          } else {
            s = p.s;
            sh = p.sh;
            t = p.t;
            polishTransition(pair, s, sh, t, &rank, 1e300);  // the rank at the candidate only
          }
        }
        classifyTransition(pair, p, o.degenerateRatio);
        if (rank < 5 || (!p.certified && transitionSingularity(pair, p.s, p.sh, p.t) < 1e-4))
          p.type = TransitionType::Degenerate;
        // Roots on a cell boundary are found from both cells: merge by point and time.
        // (Degenerate candidates polish only linearly: a coarser merge.)
        const bool degenerate = p.type == TransitionType::Degenerate;
        const bool duplicate = std::any_of(points.begin(), points.end(), [&](const TransitionPoint& q) {
          if ((q.type == TransitionType::Degenerate) != degenerate) return false;
          return std::abs(q.t - p.t) <= (degenerate ? 1e-6 : 1e-9) * (hi - lo) &&
                 (q.point - p.point).norm() <= (degenerate ? 1e-4 : 1e-7) * pair.size();
        });
        if (!duplicate) points.push_back(p);
      }
    }
  }
  // Root sets: one Degenerate point per time, over all the pairs that share it.
  for (TransitionPoint& p : rootSets(pair, setPoints, 1e-8 * (hi - lo))) {
    if (p.t < lo - 1e-12 * (hi - lo) || p.t > hi + 1e-12 * (hi - lo)) continue;
    // Isolated degenerate points at the set (its ends on the pairs solved in full) are part of it.
    points.erase(std::remove_if(points.begin(), points.end(),
                                [&](const TransitionPoint& q) {
                                  return q.type == TransitionType::Degenerate &&
                                         std::abs(q.t - p.t) <= 1e-6 * (hi - lo) &&
                                         (q.point.array() >= p.extentLo.array() - 1e-3 * pair.size()).all() &&
                                         (q.point.array() <= p.extentHi.array() + 1e-3 * pair.size()).all();
                                }),
                 points.end());
    points.push_back(p);
  }
  for (TransitionPoint& p : points)
    if (p.type == TransitionType::Degenerate && p.dimension == 0) p.branches = branchCount(pair, p, 0.02 * pair.size());
  std::sort(points.begin(), points.end(), [](const TransitionPoint& a, const TransitionPoint& b) { return a.t < b.t; });
  if (statsOut) *statsOut = st;
  return points;
}

}  // namespace tracer
