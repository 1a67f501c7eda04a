#include "tracer/track/transition.h"

#include <Eigen/Dense>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <utility>

#include "tracer/core/error.h"
#include "tracer/core/tangent_coordinates.h"
#include "tracer/track/degenerate.h"
#include "tracer/trace/surface_cells.h"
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
  p.type = hessianType(p.hessian, degenerateRatio);
  p.point = 0.5 * (x.X + y.X);
}

TransitionType hessianType(const Eigen::Matrix2d& hessian, double degenerateRatio) {
  const double det = hessian.determinant(), scale = hessian.squaredNorm();
  if (!(std::abs(det) > degenerateRatio * scale)) return TransitionType::Degenerate;
  if (det < 0) return TransitionType::Saddle;
  return hessian.trace() > 0 ? TransitionType::Minimum : TransitionType::Maximum;
}

namespace {

// A root of one cell pair's system, in the pair's parameters and time.
struct RawRoot {
  Vec2 s, sh;
  double t = 0;
  bool certified = false;
};

// What one cell pair gave (the part of the search that runs in parallel): its roots, and the
// points of root sets of positive dimension found on it (on a system over the set budget,
// whose roots are then not searched for), and the solver's counts; an error (the pair budget
// ran out) is kept to be thrown in pair order.
struct PairOutcome {
  std::vector<RawRoot> roots;
  bool rootSet = false;
  std::vector<RootSetPoint> found;
  SolverStats solver;
  long systems = 0;  // systems solved (translations: pairs of cell parts)
  std::exception_ptr error;
};

// Solves f on [dlo, dhi] under the set budget; past it, explores A's cell box for a root set of
// positive dimension and solves in full (under the pair budget) only where there is none.
// Returns the solver's roots; out.rootSet and out.found are set where a root set was found.
std::vector<SolverRoot> solveBudgeted(const std::vector<Bernstein>& f, const Eigen::VectorXd& dlo,
                                      const Eigen::VectorXd& dhi, const IntersectionPair& pair, const ParamBox& boxA,
                                      double lo, double hi, const TransitionOptions& o, PairOutcome& out) {
  SolverStats ss;
  SolverOptions budgeted = o.solver;
  budgeted.maxBoxes = std::min(o.solver.maxBoxes, o.setBudget);
  try {
    std::vector<SolverRoot> roots = solvePolynomialSystem(f, dlo, dhi, budgeted, &ss);
    out.solver += ss;
    return roots;
  } catch (const NotConverged&) {
  }
  out.solver += ss;
  std::vector<RootSetPoint> found = exploreRootSet(pair, boxA, lo, hi);
  if (!rootSets(pair, found, 1e-8 * (hi - lo)).empty()) {
    out.rootSet = true;
    out.found.insert(out.found.end(), found.begin(), found.end());
    return {};
  }
  ss = SolverStats{};
  SolverOptions full = o.solver;
  full.maxBoxes = std::min(o.solver.maxBoxes, o.pairBudget);
  std::vector<SolverRoot> roots = solvePolynomialSystem(f, dlo, dhi, full, &ss);
  out.solver += ss;
  return roots;
}

// Runs job(k, outcome[k]) for k < n in parallel (TBB); the outcomes are in job order whatever
// the threads, so that what is made of them is the same.
template <class Job>
std::vector<PairOutcome> runJobs(size_t n, const Job& job) {
  std::vector<PairOutcome> out(n);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 1), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t k = r.begin(); k != r.end(); ++k) {
      try {
        job(k, out[k]);
      } catch (...) {
        out[k].error = std::current_exception();
      }
    }
  });
  return out;
}

// The box growth of one variable of a cell: a sliver either way, a pole side shrunk.
void sliver(bool poleLo, bool poleHi, double& lower, double& upper) {
  lower = poleLo ? kCellGrowth : -kCellGrowth;
  upper = poleHi ? 1 - kCellGrowth : 1 + kCellGrowth;
}

// The general search: the five equations in (s, s^, t) on every pair of deformed cells whose
// boxes over the time range meet and whose normal cones allow parallel normals.
std::vector<PairOutcome> generalSearch(const IntersectionPair& pair, double lo, double hi, const TransitionOptions& o,
                                       TransitionStats& st) {
  // In the moving frame of a rigidly moving face, where its normal does not turn (lower degrees).
  const RigidMotion* frame = systemFrame(pair.a(), pair.b());
  const std::vector<DeformedCell> ca = deformedCells(pair.a(), lo, hi, frame);
  const std::vector<DeformedCell> cb = deformedCells(pair.b(), lo, hi, frame);
  const double slack = 1e-9 * pair.size();
  // Normal cones, made on first use (only cells whose boxes meet another's need one).
  std::vector<NormalCone> coneA(ca.size()), coneB(cb.size());
  std::vector<bool> hasA(ca.size(), false), hasB(cb.size(), false);
  std::vector<std::pair<size_t, size_t>> jobs;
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
      jobs.emplace_back(ia, ib);
    }
  }
  return runJobs(jobs.size(), [&](size_t k, PairOutcome& out) {
    const DeformedCell& a = ca[jobs[k].first];
    const DeformedCell& b = cb[jobs[k].second];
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
    for (int v = 0; v < 5; ++v) {
      const double w = dhi(v) - dlo(v);
      double lower = -kCellGrowth, upper = 1 + kCellGrowth;
      if (owner[v]) {
        const int dir = v % 2;
        const ParamBox& box = owner[v]->box();
        sliver(owner[v]->pole(dir, 0) && std::abs(dlo(v) - box.lower(dir)) <= 1e-12 * w,
               owner[v]->pole(dir, 1) && std::abs(dhi(v) - box.upper(dir)) <= 1e-12 * w, lower, upper);
      }
      for (Bernstein& p : f) p = p.restricted(v, lower, upper);
      const double lo0 = dlo(v);
      dlo(v) = lo0 + lower * w;
      dhi(v) = lo0 + upper * w;
    }
    for (const SolverRoot& r : solveBudgeted(f, dlo, dhi, pair, a.box, lo, hi, o, out))
      out.roots.push_back({Vec2(r.x(0), r.x(1)), Vec2(r.x(2), r.x(3)), r.x(4), r.certified});
  });
}

// A part of a cell with its box in the frame (e1, e2, d) of the motion.
struct FramedPart {
  CellPart part;
  Vec3 lo, hi;
};

// A surviving cell pair is quartered once (the larger of its cells, by box) unless both normal
// cones are narrower than kNarrow (radians), as the static systems do it (surface_cells.h,
// refinePairs), and the quarters tested again. Measured on the bench's cases (bench/README.md):
// one level saves systems where cones are wide (a tube's cell, a sphere's) at little cost
// elsewhere; deeper levels cost more in quarters than they save in systems.
constexpr int kPartDepth = 1;
constexpr double kNarrow = 0.1;

// The translation search's culling, without building a system.
struct FrameTest {
  double slack, lo, hi, speed;  // times [lo, hi], |W|
  bool cones;
  // False if the parts cannot hold a transition point: x^ - x = t W needs equal coordinates
  // along e1, e2 and (x^ - x) . d / |W| in [lo, hi]; N || N^ needs their cones to allow it.
  bool possible(const FramedPart& a, const FramedPart& b) const {
    if (a.lo.x() - slack > b.hi.x() || b.lo.x() - slack > a.hi.x() || a.lo.y() - slack > b.hi.y() ||
        b.lo.y() - slack > a.hi.y() || b.lo.z() - a.hi.z() > hi * speed + slack ||
        b.hi.z() - a.lo.z() < lo * speed - slack)
      return false;
    return !cones || parallelPossible(a.part.normalCone, b.part.normalCone);
  }
};

// The pairs of parts of a and b (a possible pair on entry) that the test leaves, quartering
// the larger of the two (by its box) until both cones are narrow or the depth is spent; in a
// fixed order.
void refineParts(const FramedPart& a, const FramedPart& b, int depth, const FrameTest& test,
                 const Eigen::Matrix3d& R, std::vector<std::pair<FramedPart, FramedPart>>& out) {
  if (depth <= 0 || (a.part.normalCone.halfAngle < kNarrow && b.part.normalCone.halfAngle < kNarrow)) {
    out.emplace_back(a, b);
    return;
  }
  const bool splitA = (a.part.hi - a.part.lo).norm() >= (b.part.hi - b.part.lo).norm();
  for (const CellPart& q : SurfaceForms::quarters(splitA ? a.part : b.part)) {
    FramedPart f{q, Vec3::Zero(), Vec3::Zero()};
    frameHull(q.P, q.w, R, f.lo, f.hi);
    if (splitA ? test.possible(f, b) : test.possible(a, f))
      refineParts(splitA ? f : a, splitA ? b : f, depth - 1, test, R, out);
  }
}

// Two translating surfaces: the four equations in (s, s^) without t (translationSystem) on the
// pairs of cells whose projections along W overlap, whose offset along W is crossed within the
// time range (together: their boxes swept over the range meet, in a frame along W), and whose
// normal cones allow parallel normals; such a pair is quartered into parts (refineParts)
// before any system is built, and t is recovered at each root.
std::vector<PairOutcome> translationSearch(const IntersectionPair& pair, const Vec3& W, double lo, double hi,
                                           const TransitionOptions& o, TransitionStats& st) {
  const SurfaceForms fa(pair.a().base(), false), fb(pair.b().base(), false);
  const double speed = W.norm();
  const Eigen::Matrix3d R = motionFrame(W);
  const Vec3 e1 = R.row(0), e2 = R.row(1);
  const FrameTest test{1e-9 * pair.size(), lo, hi, speed, o.normalCones};
  // Frame boxes of the cells (their forms, and so the cones, are made only for cells that
  // meet another's box).
  auto framed = [&](const SurfaceCell& c) {
    FramedPart f;
    for (int k = 0; k < 3; ++k) f.part.P[k] = c.P[k];
    f.part.w = c.w;
    frameHull(f.part.P, f.part.w, R, f.lo, f.hi);
    return f;
  };
  std::vector<FramedPart> pa, pb;
  for (const SurfaceCell& c : fa.cells()) pa.push_back(framed(c));
  for (const SurfaceCell& c : fb.cells()) pb.push_back(framed(c));
  // The pairs whose boxes meet, and the cells they need forms of (made in parallel: a cell's
  // forms are its own, written once).
  std::vector<std::pair<size_t, size_t>> meeting;
  std::vector<char> needA(pa.size(), 0), needB(pb.size(), 0);
  FrameTest boxesOnly = test;
  boxesOnly.cones = false;
  for (size_t ia = 0; ia < pa.size(); ++ia) {
    for (size_t ib = 0; ib < pb.size(); ++ib) {
      ++st.cellPairs;
      if (!boxesOnly.possible(pa[ia], pb[ib])) continue;
      meeting.emplace_back(ia, ib);
      needA[ia] = needB[ib] = 1;
    }
  }
  std::vector<std::pair<int, size_t>> toMake;  // (side, cell)
  for (size_t i = 0; i < pa.size(); ++i)
    if (needA[i]) toMake.emplace_back(0, i);
  for (size_t i = 0; i < pb.size(); ++i)
    if (needB[i]) toMake.emplace_back(1, i);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, toMake.size(), 1), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t k = r.begin(); k != r.end(); ++k) {
      const auto [side, i] = toMake[k];
      FramedPart& f = side == 0 ? pa[i] : pb[i];
      f.part = (side == 0 ? fa : fb).part(i);
    }
  });
  std::vector<std::pair<size_t, size_t>> jobs;
  for (const auto& [ia, ib] : meeting) {
    if (!test.possible(pa[ia], pb[ib])) {
      ++st.pairsConeCulled;
      continue;
    }
    ++st.pairsSolved;
    jobs.emplace_back(ia, ib);
  }
  return runJobs(jobs.size(), [&](size_t k, PairOutcome& out) {
    std::vector<std::pair<FramedPart, FramedPart>> parts;
    refineParts(pa[jobs[k].first], pb[jobs[k].second], kPartDepth, test, R, parts);
    for (const auto& [fa_, fb_] : parts) {
      const CellPart& a = fa_.part;
      const CellPart& b = fb_.part;
      ++out.systems;
      double local0[4], local1[4];
      Eigen::VectorXd dlo(4), dhi(4);
      for (int v = 0; v < 4; ++v) {
        const CellPart& c = v < 2 ? a : b;
        const int dir = v % 2;
        sliver(c.pole[dir][0], c.pole[dir][1], local0[v], local1[v]);
        const double w = c.box.extent(dir);
        dlo(v) = c.box.lower(dir) + local0[v] * w;
        dhi(v) = c.box.lower(dir) + local1[v] * w;
      }
      const std::vector<Bernstein> f = translationSystem(a, b, e1, e2, local0, local1);
      for (const SolverRoot& r : solveBudgeted(f, dlo, dhi, pair, a.box, lo, hi, o, out)) {
        RawRoot q{Vec2(r.x(0), r.x(1)), Vec2(r.x(2), r.x(3)), 0, r.certified};
        q.t = (pair.b().base().point(q.sh) - pair.a().base().point(q.s)).dot(W) / (speed * speed);
        out.roots.push_back(q);
      }
    }
  });
}

}  // namespace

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
                              {&sum.rootSetPairs, st.rootSetPairs}, {&sum.singularRoots, st.singularRoots},
                              {&sum.systems, st.systems}})
        *to += from;
      sum.solver += st.solver;
    }
    if (statsOut) *statsOut = sum;
    return all;
  }
  TransitionStats st;
  Vec3 W;
  st.timeEliminated = o.eliminateTime && relativeTranslation(pair.a(), pair.b(), W);
  const std::vector<PairOutcome> outcomes =
      st.timeEliminated ? translationSearch(pair, W, lo, hi, o, st) : generalSearch(pair, lo, hi, o, st);
  std::vector<TransitionPoint> points;
  std::vector<RootSetPoint> setPoints;  // found on pairs that hold a root set
  for (const PairOutcome& out : outcomes) {
    if (out.error) std::rethrow_exception(out.error);
    st.solver += out.solver;
    st.systems += out.systems;
    if (out.rootSet) {
      ++st.rootSetPairs;
      setPoints.insert(setPoints.end(), out.found.begin(), out.found.end());
      // Regular roots the exploration met on the way are transitions too (limit: others
      // on this pair are not searched for).
      for (const RootSetPoint& r : out.found) {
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
    }
    for (const RawRoot& r : out.roots) {
      ++st.rootsFound;
      if (r.t < lo - 1e-12 * (hi - lo) || r.t > hi + 1e-12 * (hi - lo)) continue;
      if (!pair.a().base().contains(r.s, 1e-12) || !pair.b().base().contains(r.sh, 1e-12)) continue;
      TransitionPoint p;
      p.s = r.s;
      p.sh = r.sh;
      p.t = r.t;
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
      // The solver's certificate is not rigorous (no outward rounding): deep in the subdivision
      // at a point where the Jacobian is singular (a monkey saddle) the system's values are
      // rounding noise, and a box of noise can pass the Krawczyk test. Such a root is treated
      // as uncertified.
      if (p.certified && transitionSingularity(pair, p.s, p.sh, p.t) < 1e-4) p.certified = false;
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
