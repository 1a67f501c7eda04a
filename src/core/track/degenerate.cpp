#include "tracer/track/degenerate.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "tracer/track/events.h"
#include "tracer/track/seed.h"
#include "tracer/track/transition.h"

namespace tracer {
namespace {

// Length scales of the five unknowns at (s, sh, t): |X_0|, |X_1|, |X^_0|, |X^_1|, |U^ - U|.
Eigen::Matrix<double, 5, 1> columnScales(const DeformedD1& x, const DeformedD1& y) {
  Eigen::Matrix<double, 5, 1> c;
  c << x.X0.norm(), x.X1.norm(), y.X0.norm(), y.X1.norm(), (y.U - x.U).norm();
  for (int k = 0; k < 5; ++k)
    if (!(c(k) > 1e-300)) c(k) = 1;
  return c;
}

}  // namespace

TransitionResidual transitionResidual(const IntersectionPair& pair, const Vec2& s, const Vec2& sh, double t) {
  const DeformedD2 x = pair.a().d2(s, t), y = pair.b().d2(sh, t);
  TransitionResidual r;
  r.f.head<3>() = y.X - x.X;
  r.jacobian.block<3, 1>(0, 0) = -x.X0;
  r.jacobian.block<3, 1>(0, 1) = -x.X1;
  r.jacobian.block<3, 1>(0, 2) = y.X0;
  r.jacobian.block<3, 1>(0, 3) = y.X1;
  r.jacobian.block<3, 1>(0, 4) = y.U - x.U;
  const Vec3 Nh = y.X0.cross(y.X1);
  const double nn = std::max(Nh.norm(), 1e-300);
  const Vec3 Xi[2] = {x.X0, x.X1};
  const Vec3 Ui[2] = {x.U0, x.U1};
  const Vec3 Xij[2][2] = {{x.X00, x.X01}, {x.X01, x.X11}};
  // dN^/ds^_a and dN^/dt.
  const Vec3 dNh[2] = {y.X00.cross(y.X1) + y.X0.cross(y.X01), y.X01.cross(y.X1) + y.X0.cross(y.X11)};
  const Vec3 dNt = y.U0.cross(y.X1) + y.X0.cross(y.U1);
  for (int i = 0; i < 2; ++i) {
    // g_i = N^.X_i / (|N^| |X_i|); the normalisation's own derivative multiplies g_i, which
    // vanishes at a root, and is left out (Gauss-Newton still converges, quadratically near
    // regular roots).
    const double w = 1 / (nn * std::max(Xi[i].norm(), 1e-300));
    r.f(3 + i) = Nh.dot(Xi[i]) * w;
    r.jacobian(3 + i, 0) = Nh.dot(Xij[i][0]) * w;
    r.jacobian(3 + i, 1) = Nh.dot(Xij[i][1]) * w;
    r.jacobian(3 + i, 2) = dNh[0].dot(Xi[i]) * w;
    r.jacobian(3 + i, 3) = dNh[1].dot(Xi[i]) * w;
    r.jacobian(3 + i, 4) = (dNt.dot(Xi[i]) + Nh.dot(Ui[i])) * w;
  }
  return r;
}

bool polishTransition(const IntersectionPair& pair, Vec2& s, Vec2& sh, double& t, int* rank, double tolerance) {
  const double size = pair.size();
  bool converged = false;
  for (int it = 0; it < 200; ++it) {
    const TransitionResidual r = transitionResidual(pair, s, sh, t);
    // Rows 3, 4 are dimensionless (sines of angles): weigh them by the size.
    Eigen::Matrix<double, 5, 1> f = r.f;
    Eigen::Matrix<double, 5, 5> J = r.jacobian;
    f.tail<2>() *= size;
    J.bottomRows<2>() *= size;
    if (!f.allFinite() || !J.allFinite()) return false;
    const double res = f.norm();
    const Eigen::Matrix<double, 5, 1> c =
        columnScales(pair.a().d1(s, t), pair.b().d1(sh, t));
    const Eigen::Matrix<double, 5, 5> Js = J * c.cwiseInverse().asDiagonal();
    Eigen::JacobiSVD<Eigen::Matrix<double, 5, 5>> svd(Js, Eigen::ComputeFullU | Eigen::ComputeFullV);
    const auto& sv = svd.singularValues();
    if (rank) {
      int k = 0;
      for (int i = 0; i < 5; ++i) k += sv(i) > 1e-6 * sv(0) ? 1 : 0;
      *rank = k;
    }
    if (res <= tolerance * size) {
      converged = true;
      break;
    }
    // Minimum-norm step: the pseudo-inverse with tiny singular values dropped.
    Eigen::Matrix<double, 5, 1> step = Eigen::Matrix<double, 5, 1>::Zero();
    const Eigen::Matrix<double, 5, 1> g = svd.matrixU().transpose() * f;
    for (int i = 0; i < 5; ++i)
      if (sv(i) > 1e-11 * sv(0)) step += (g(i) / sv(i)) * svd.matrixV().col(i);
    // Bounded steps (lengths): far starts must not jump across the domain.
    const double len = step.norm();
    if (len > 0.1 * size) step *= 0.1 * size / len;
    step = -step.cwiseQuotient(c);
    s = pair.a().base().wrap(s + step.segment<2>(0));
    sh = pair.b().base().wrap(sh + step.segment<2>(2));
    t += step(4);
    if (!std::isfinite(t)) return false;
  }
  return converged;
}

std::vector<RootSetPoint> exploreRootSet(const IntersectionPair& pair, const ParamBox& boxA, double t0,
                                         double t1, int n) {
  const double lo = std::min(t0, t1), hi = std::max(t0, t1), tm = 0.5 * (lo + hi);
  // B's points on a coarse grid, to start each projection near the nearest one.
  const ParamBox& bb = pair.b().base().box();
  constexpr int m = 24;
  std::vector<Vec2> gs;
  std::vector<Vec3> gp;
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j) {
      const Vec2 q(bb.u0 + bb.extent(0) * (i + 0.5) / m, bb.v0 + bb.extent(1) * (j + 0.5) / m);
      gs.push_back(q);
      gp.push_back(pair.b().point(q, tm));
    }
  std::vector<RootSetPoint> out;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      Vec2 s(boxA.u0 + boxA.extent(0) * (i + 0.5) / n, boxA.v0 + boxA.extent(1) * (j + 0.5) / n);
      double t = tm;
      const Vec3 X = pair.a().point(s, t);
      size_t best = 0;
      for (size_t k = 1; k < gp.size(); ++k)
        if ((gp[k] - X).squaredNorm() < (gp[best] - X).squaredNorm()) best = k;
      Vec2 sh = gs[best];
      if (!pair.projectOnto(1, X, t, sh)) continue;
      int rank = 5;
      if (!polishTransition(pair, s, sh, t, &rank)) continue;
      if (t < lo - 1e-12 * (hi - lo) || t > hi + 1e-12 * (hi - lo)) continue;
      if (!pair.a().base().contains(s, 1e-12) || !pair.b().base().contains(sh, 1e-12)) continue;
      const DeformedD1 x = pair.a().d1(s, t), y = pair.b().d1(sh, t);
      // Singular points of a parametrisation (poles) are no transitions (transition.cpp).
      if (!(x.normal().norm() * y.normal().norm() >
            1e-8 * x.X0.norm() * x.X1.norm() * y.X0.norm() * y.X1.norm()))
        continue;
      out.push_back({s, sh, t, 0.5 * (x.X + y.X), rank});
    }
  }
  return out;
}

std::vector<TransitionPoint> rootSets(const IntersectionPair& pair, const std::vector<RootSetPoint>& found,
                                      double timeTolerance) {
  std::vector<RootSetPoint> pts;
  for (const RootSetPoint& q : found)
    if (q.rank < 5) pts.push_back(q);
  std::sort(pts.begin(), pts.end(), [](const RootSetPoint& a, const RootSetPoint& b) { return a.t < b.t; });
  std::vector<TransitionPoint> out;
  for (size_t first = 0; first < pts.size();) {
    size_t last = first + 1;
    while (last < pts.size() && pts[last].t - pts[last - 1].t <= timeTolerance) ++last;
    Vec3 lo = pts[first].point, hi = pts[first].point, centre = Vec3::Zero();
    int ranks[6] = {0, 0, 0, 0, 0, 0};
    for (size_t k = first; k < last; ++k) {
      lo = lo.cwiseMin(pts[k].point);
      hi = hi.cwiseMax(pts[k].point);
      centre += pts[k].point;
      ++ranks[std::clamp(pts[k].rank, 0, 5)];
    }
    centre /= double(last - first);
    if (last - first >= 2 && (hi - lo).norm() > 1e-6 * pair.size()) {
      size_t rep = first;
      for (size_t k = first; k < last; ++k)
        if ((pts[k].point - centre).norm() < (pts[rep].point - centre).norm()) rep = k;
      std::vector<double> times;
      for (size_t k = first; k < last; ++k) times.push_back(pts[k].t);
      std::nth_element(times.begin(), times.begin() + times.size() / 2, times.end());
      TransitionPoint p;
      p.s = pts[rep].s;
      p.sh = pts[rep].sh;
      p.t = times[times.size() / 2];
      try {
        classifyTransition(pair, p);  // Hessian and sigma where they exist, for information
      } catch (const std::exception&) {
      }
      p.point = pts[rep].point;
      p.type = TransitionType::Degenerate;
      p.certified = false;
      int mode = 4;
      for (int r = 0; r < 5; ++r)
        if (ranks[r] > ranks[mode]) mode = r;
      p.dimension = std::max(1, 5 - mode);
      p.extentLo = lo;
      p.extentHi = hi;
      for (size_t k = first; k < last; ++k) {
        Sample q;
        q.s = pts[k].s;
        q.sh = pts[k].sh;
        q.p = pts[k].point;
        p.set.push_back(q);
      }
      out.push_back(p);
    }
    first = last;
  }
  return out;
}

namespace {

// The relative height of A over B along a circle of 3D radius `radius` (shrunk to stay in A's
// box) round s0 on A at time t: returns the sign changes (-1 where a projection fails), and in
// `zeros`, if given, a point of I(t) at each change (bisected on the angle, then refined).
int circleSignChanges(const IntersectionPair& pair, const Vec2& s0, const Vec2& sh0, double t, double radius,
                      int samples, std::vector<Sample>* zeros, double tolerance) {
  const DeformedD1 x = pair.a().d1(s0, t);
  // Parameter offsets of an orthonormal tangent basis of A at s0.
  Eigen::Matrix<double, 3, 2> G;
  G << x.X0, x.X1;
  const Eigen::Matrix<double, 3, 2> Q = G.householderQr().householderQ() * Eigen::Matrix<double, 3, 2>::Identity();
  const Eigen::Matrix2d toParam = (G.transpose() * G).ldlt().solve(G.transpose() * Q);
  const Surface& A = pair.a().base();
  double rho = radius;
  auto at = [&](double th) { return A.wrap(s0 + rho * toParam * Vec2(std::cos(th), std::sin(th))); };
  for (int shrink = 0; shrink < 30; ++shrink) {
    bool inside = true;
    for (int k = 0; k < samples && inside; ++k) inside = A.contains(at(2 * M_PI * k / samples));
    if (inside) break;
    rho *= 0.5;
  }
  // Signed height of A's point over B (B's parameters tracked from the previous sample).
  auto height = [&](const Vec2& s, Vec2& sh, bool& ok) {
    const Vec3 X = pair.a().point(s, t);
    ok = pair.projectOnto(1, X, t, sh);
    const DeformedD1 y = pair.b().d1(sh, t);
    return (X - y.X).dot(y.normal().normalized());
  };
  Vec2 sh = sh0;
  int prev = 0, changes = 0;
  double prevTh = 0;
  Vec2 prevSh = sh0;
  for (int k = 0; k <= samples; ++k) {
    const double th = 2 * M_PI * k / samples;
    bool ok;
    const double g = height(at(th), sh, ok);
    if (!ok) return -1;
    const int sg = g > 1e-14 * pair.size() ? 1 : g < -1e-14 * pair.size() ? -1 : 0;
    if (sg == 0) continue;
    if (prev != 0 && sg != prev) {
      ++changes;
      if (zeros) {
        // Bisect on the angle between the two samples.
        double a = prevTh, b = th;
        Vec2 sha = prevSh;
        for (int it = 0; it < 40; ++it) {
          const double m = 0.5 * (a + b);
          Vec2 shm = sha;
          const double gm = height(at(m), shm, ok);
          if (!ok) break;
          const int sm = gm > 0 ? 1 : gm < 0 ? -1 : 0;
          if (sm == prev) {
            a = m;
            sha = shm;
          } else {
            b = m;
          }
        }
        Sample q;
        q.s = at(0.5 * (a + b));
        q.sh = sha;
        if (ok && pair.refine(q, t, tolerance, 20).converged) zeros->push_back(q);
      }
    }
    prev = sg;
    prevTh = th;
    prevSh = sh;
  }
  return changes;
}

}  // namespace

int branchCount(const IntersectionPair& pair, const TransitionPoint& p, double radius, int samples) {
  return circleSignChanges(pair, p.s, p.sh, p.t, radius, samples, nullptr, 0);
}

double transitionSingularity(const IntersectionPair& pair, const Vec2& s, const Vec2& sh, double t) {
  const TransitionResidual r = transitionResidual(pair, s, sh, t);
  Eigen::Matrix<double, 5, 5> J = r.jacobian;
  J.bottomRows<2>() *= pair.size();
  const Eigen::Matrix<double, 5, 1> c = columnScales(pair.a().d1(s, t), pair.b().d1(sh, t));
  const Eigen::Matrix<double, 5, 5> Js = J * c.cwiseInverse().asDiagonal();
  Eigen::JacobiSVD<Eigen::Matrix<double, 5, 5>> svd(Js);
  const auto& sv = svd.singularValues();
  return sv(0) > 0 ? sv(4) / sv(0) : 0;
}

std::vector<Loop> seedNearDegenerate(const IntersectionPair& pair, const TransitionPoint& p, double t,
                                     const std::vector<Loop>& loops, const MarchOptions& march) {
  std::vector<Sample> seeds;
  const double dt = t - p.t;
  if (p.dimension > 0) {
    // Algorithm 3's map at every point found on the set: the contour t - t_p = dt of the
    // osculating quadric, along the eigenvector whose eigenvalue has the sign of dt.
    for (const Sample& q : p.set) {
      TransitionPoint c;
      c.s = q.s;
      c.sh = q.sh;
      c.t = p.t;
      try {
        classifyTransition(pair, c);
      } catch (const std::exception&) {
        continue;
      }
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(0.5 * (c.hessian + c.hessian.transpose()));
      const double top = eig.eigenvalues().cwiseAbs().maxCoeff();
      for (int k = 0; k < 2; ++k) {
        const double lambda = eig.eigenvalues()(k);
        if (!(lambda * dt > 0) || !(std::abs(lambda) > 1e-6 * top)) continue;
        const Vec2 v = std::sqrt(2 * dt / lambda) * eig.eigenvectors().col(k);
        for (double sign : {-1.0, 1.0}) {
          Sample s;
          s.s = pair.a().base().wrap(q.s + sign * v);
          s.sh = pair.b().base().wrap(q.sh + sign * (c.sigma * v));
          if (pair.refine(s, t, march.tolerance, 20).converged) seeds.push_back(s);
        }
      }
    }
  } else {
    // Circles of growing radius: every curve near the point crosses some of them.
    for (double f = 1e-3; f <= 0.1; f *= 2)
      circleSignChanges(pair, p.s, p.sh, t, f * pair.size(), 96, &seeds, march.tolerance);
  }
  std::vector<Loop> out;
  const double coverTol = 1e3 * march.tolerance + 1e-9 * pair.size();
  auto covered = [&](const Sample& q) {
    for (const std::vector<Loop>* ls : {&loops, static_cast<const std::vector<Loop>*>(&out)})
      for (const Loop& l : *ls)
        if (loopCovers(pair, t, l, q.p, coverTol)) return true;
    return false;
  };
  for (const Sample& q : seeds) {
    if (!pair.a().base().contains(q.s) || !pair.b().base().contains(q.sh) || covered(q)) continue;
    Loop l = marchCurve(pair, t, q, march);
    if (!resampleLoop(pair, t, march.spacing, march.tolerance, l)) continue;
    out.push_back(std::move(l));
  }
  return out;
}

std::string degenerateDetail(const TransitionPoint& p, int before, int after) {
  if (p.dimension == 1) return "contact_curve";
  if (p.dimension >= 2) return "contact_area";
  if (p.branches == 0) return after > before ? "create" : after < before ? "annihilate" : "unknown";
  if (p.branches == 2 && after == before) return "no_change";  // one arc through the point
  if (p.branches == 4) return after > before ? "split" : after < before ? "merge" : "switch";
  if (p.branches == 6) return "monkey_saddle";
  if (p.branches > 6 && p.branches % 2 == 0) return "saddle_" + std::to_string(p.branches / 2);
  return "unknown";
}

double degenerateOffset(const IntersectionPair& pair, const TransitionPoint& p, double radius, double fallback) {
  // At a monkey saddle (H = 0) the Hessian says nothing, and near one it says too little:
  // never below the fallback.
  if (!(p.hessian.norm() > 1e-12 * (1 + p.sigma.norm()))) return fallback;
  const double r1 = localScale(pair, p, 1.0).minRadius;  // the contour's smallest radius at dt = 1
  if (!(r1 > 0) || !std::isfinite(r1) || r1 > 1e100) return fallback;
  return std::max(fallback, (radius / r1) * (radius / r1));
}

}  // namespace tracer
