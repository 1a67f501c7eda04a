#include "tracer/track/pole_transition.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "tracer/core/tangent_coordinates.h"
#include "tracer/track/boundary_end.h"
#include "tracer/track/transition_system.h"

namespace tracer {
namespace {

constexpr int kMeridians = 16;        // meridians sampled round a pole
constexpr double kParallel = 1e-6;    // |n_O x n_H| at most: a tangent contact (transition.cpp)
constexpr double kPlanar = 1e-6;      // |n.d| at most for every meridian: a tangent plane exists

// A pole row of a surface: s[dir] at the lower (end 0) or upper (end 1) bound.
struct PoleRow {
  int dir = 0, end = 0;
  double row(const Surface& s) const { return end == 0 ? s.box().lower(dir) : s.box().upper(dir); }
  double inward() const { return end == 0 ? 1.0 : -1.0; }
  // The meridian k of kMeridians: its parameters on the row.
  Vec2 at(const Surface& s, int k) const {
    Vec2 q;
    q[dir] = row(s);
    q[1 - dir] = s.box().lower(1 - dir) + s.box().extent(1 - dir) * (k + 0.5) / kMeridians;
    return q;
  }
};

// The row of side's surface that s lies on, if it is a pole with a tangent plane.
bool poleRowOf(const Surface& s, const Vec2& q, PoleRow& out) {
  for (int dir = 0; dir < 2; ++dir)
    for (int end = 0; end < 2; ++end) {
      const PoleRow r{dir, end};
      if (s.pole(dir, end) && !s.apex(dir, end) && std::abs(q[dir] - r.row(s)) <= 1e-12 * s.box().extent(dir)) {
        out = r;
        return true;
      }
    }
  return false;
}

// The unit directions of the meridians leaving the pole at time t (X_dir, pointing into the box).
std::vector<Vec3> meridianDirections(const DeformingSurface& O, const PoleRow& r, double t) {
  std::vector<Vec3> d;
  for (int k = 0; k < kMeridians; ++k) {
    const DeformedD1 x = O.d1(r.at(O.base(), k), t);
    const Vec3 e = r.inward() * (r.dir == 0 ? x.X0 : x.X1);
    if (e.norm() > 0) d.push_back(e.normalized());
  }
  return d;
}

// The tangent plane at a pole: the unit normal of the plane the meridian directions span (the
// least eigenvector of their scatter). False where they span no plane (an apex, a cusp).
bool poleNormal(const std::vector<Vec3>& d, Vec3& n) {
  if (d.size() < 3) return false;
  Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
  for (const Vec3& e : d) S += e * e.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(S);
  n = eig.eigenvectors().col(0);
  return std::all_of(d.begin(), d.end(), [&](const Vec3& e) { return std::abs(n.dot(e)) <= kPlanar; });
}

// The second fundamental form w.r.t. n in the basis `frame` of a pole of O: normal curvatures
// along the meridians (regular curves through the pole), kappa = n.X_dd / |X_d|^2 = T^T II T,
// fitted by least squares in (II_11, II_12, II_22).
Eigen::Matrix2d poleSecondForm(const DeformingSurface& O, const PoleRow& r, double t, const Vec3& n,
                               const Eigen::Matrix<double, 3, 2>& frame) {
  Eigen::MatrixXd A(kMeridians, 3);
  Eigen::VectorXd b(kMeridians);
  for (int k = 0; k < kMeridians; ++k) {
    const DeformedD2 x = O.d2(r.at(O.base(), k), t);
    const Vec3 Xd = r.dir == 0 ? x.X0 : x.X1, Xdd = r.dir == 0 ? x.X00 : x.X11;
    const Eigen::Vector2d T = (frame.transpose() * Xd).normalized();
    A.row(k) << T.x() * T.x(), 2 * T.x() * T.y(), T.y() * T.y();
    b(k) = n.dot(Xdd) / Xd.squaredNorm();
  }
  const Eigen::Vector3d c = A.colPivHouseholderQr().solve(b);
  Eigen::Matrix2d II;
  II << c(0), c(1), c(1), c(2);
  return II;
}

// The second fundamental form w.r.t. n in the basis `frame` at a regular point of S.
Eigen::Matrix2d regularSecondForm(const DeformedD2& x, const Vec3& n, const Eigen::Matrix<double, 3, 2>& frame) {
  Eigen::Matrix2d P;  // in parameters
  P << n.dot(x.X00), n.dot(x.X01), n.dot(x.X01), n.dot(x.X11);
  Eigen::Matrix2d xi;  // columns: the frame's vectors in parameters
  for (int i = 0; i < 2; ++i) {
    Vec2 a = Vec2::Zero();
    tangentCoordinates(x.X0, x.X1, frame.col(i), a);
    xi.col(i) = a;
  }
  return xi.transpose() * P * xi;
}

// An orthonormal basis of the plane normal to n (its columns).
Eigen::Matrix<double, 3, 2> tangentFrame(const Vec3& n) {
  Eigen::Matrix<double, 3, 2> f;
  f.col(0) = n.unitOrthogonal();
  f.col(1) = n.cross(f.col(0));
  return f;
}

// Completes the pole point p (s, sh, t, frame set): its Hessian M = (II_A - II_B) / (n.(U_B -
// U_A)) and type, and adds it to `points` unless it is there already. False (nothing added)
// where the relative motion is tangent (no event).
bool addPolePoint(const IntersectionPair& pair, TransitionPoint p, const Vec3& n, const Eigen::Matrix2d& IIa,
                  const Eigen::Matrix2d& IIb, double degenerateRatio, double range, std::vector<TransitionPoint>& points) {
  const Vec3 Ua = pair.a().d1(p.s, p.t).U, Ub = pair.b().d1(p.sh, p.t).U;
  const double normalSpeed = n.dot(Ub - Ua);
  if (!(std::abs(normalSpeed) > 1e-14 * (Ub - Ua).norm())) return false;
  p.hessian = (IIa - IIb) / normalSpeed;
  p.sigma.setZero();
  p.type = hessianType(p.hessian, degenerateRatio);
  const bool duplicate = std::any_of(points.begin(), points.end(), [&](const TransitionPoint& q) {
    return std::abs(q.t - p.t) <= 1e-9 * range && (q.point - p.point).norm() <= 1e-7 * pair.size();
  });
  if (!duplicate) points.push_back(std::move(p));
  return true;
}

}  // namespace

std::vector<TransitionPoint> findPoleTransitions(const IntersectionPair& pair, double t0, double t1,
                                                 const TransitionOptions& options, PoleStats* statsOut) {
  const double lo = std::min(t0, t1), hi = std::max(t0, t1);
  PoleStats st;
  std::vector<TransitionPoint> points;
  // The pole rows of each side that keep one point under its field (a normal offset opens
  // them: limit).
  std::vector<PoleRow> rows[2];
  for (int side = 0; side < 2; ++side) {
    const DeformingSurface& O = sideSurface(pair, side);
    const Surface& os = O.base();
    for (int dir = 0; dir < 2; ++dir)
      for (int end = 0; end < 2; ++end) {
        if (!os.pole(dir, end) || os.apex(dir, end)) continue;
        const PoleRow r{dir, end};
        if (!os.contains(r.at(os, 0), 1e-12)) continue;
        const Vec3 U0 = O.bodyD1(r.at(os, 0), 0).U;
        bool point = true;
        for (int k = 1; k < kMeridians && point; k += 3)
          point = (O.bodyD1(r.at(os, k), 0).U - U0).norm() <= 1e-12 * std::max(U0.norm(), pair.size());
        if (point) rows[side].push_back(r);
      }
  }
  if (rows[0].empty() && rows[1].empty()) {
    if (statsOut) *statsOut = st;
    return points;
  }
  const std::vector<double> cuts = timePieces({&pair.a(), &pair.b()}, lo, hi);
  for (size_t piece = 0; piece + 1 < cuts.size(); ++piece) {
    const double a = cuts[piece], b = cuts[piece + 1];
    for (int side = 0; side < 2; ++side) {
      if (rows[side].empty()) continue;
      const DeformingSurface& O = sideSurface(pair, side);
      const DeformingSurface& H = sideSurface(pair, 1 - side);
      const std::vector<DeformedCell> cellsH = deformedCells(H, a, b);
      for (const PoleRow& r : rows[side]) {
        const Vec2 so = r.at(O.base(), 0);
        BoundaryStats bs;
        const std::vector<PointOnFace> roots = pointOnOtherFace(pair, side, so, cellsH, a, b, options.solver, bs);
        st.systems += bs.systems;
        st.roots += static_cast<long>(roots.size());
        for (const PointOnFace& root : roots) {
          const Vec2 sH = root.sh;
          const double t = root.t;
          if (!H.base().contains(sH, 1e-12)) continue;
          const DeformedD2 y = H.d2(sH, t);
          const Vec3 Nh = y.normal();
          if (!(Nh.norm() > 1e-8 * y.X0.norm() * y.X1.norm())) continue;  // a pole on a pole: limit
          Vec3 n;
          if (!poleNormal(meridianDirections(O, r, t), n)) continue;
          if (n.cross(Nh.normalized()).norm() > kParallel) {
            ++st.passes;  // a curve passes over the pole
            continue;
          }
          TransitionPoint p;
          p.poleSide = side;
          p.s = side == 0 ? so : sH;
          p.sh = side == 0 ? sH : so;
          p.t = t;
          p.certified = root.certified;
          p.point = 0.5 * (O.point(so, t) + y.X);
          p.frame = tangentFrame(n);
          const Eigen::Matrix2d IIo = poleSecondForm(O, r, t, n, p.frame);
          const Eigen::Matrix2d IIh = regularSecondForm(y, n, p.frame);
          addPolePoint(pair, p, n, side == 0 ? IIo : IIh, side == 0 ? IIh : IIo, options.degenerateRatio, hi - lo, points);
        }
      }
    }
  }
  // A pole of A on a pole of B (two balls in the default orientation, one above the other):
  // the two pole points, each moving on its own path, coincide. Found by the distance between
  // them over time: its local minima on a grid of 256 steps, refined by golden sections, zero
  // to 1e-10 of the size. (Hand-written: a one-dimensional search OCCT has no call for.)
  for (const PoleRow& ra : rows[0])
    for (const PoleRow& rb : rows[1]) {
      const Vec2 sa = ra.at(pair.a().base(), 0), sb = rb.at(pair.b().base(), 0);
      auto gap = [&](double t) { return (pair.a().point(sa, t) - pair.b().point(sb, t)).norm(); };
      constexpr int kSteps = 256;
      std::vector<double> g(kSteps + 1);
      for (int k = 0; k <= kSteps; ++k) g[k] = gap(lo + (hi - lo) * k / kSteps);
      for (int k = 0; k <= kSteps; ++k) {
        if ((k > 0 && g[k - 1] < g[k]) || (k < kSteps && g[k + 1] < g[k])) continue;
        double x0 = lo + (hi - lo) * std::max(k - 1, 0) / kSteps, x1 = lo + (hi - lo) * std::min(k + 1, kSteps) / kSteps;
        const double phi = 0.5 * (std::sqrt(5.0) - 1);
        for (int it = 0; it < 200 && x1 - x0 > 1e-15 * (hi - lo); ++it) {
          const double m0 = x1 - phi * (x1 - x0), m1 = x0 + phi * (x1 - x0);
          if (gap(m0) < gap(m1)) x1 = m1; else x0 = m0;
        }
        const double t = 0.5 * (x0 + x1);
        ++st.roots;
        if (!(gap(t) <= 1e-10 * pair.size())) continue;
        Vec3 na, nb;
        if (!poleNormal(meridianDirections(pair.a(), ra, t), na) || !poleNormal(meridianDirections(pair.b(), rb, t), nb))
          continue;
        if (na.cross(nb).norm() > kParallel) {
          ++st.passes;
          continue;
        }
        TransitionPoint p;
        p.poleSide = 0;
        p.s = sa;
        p.sh = sb;
        p.t = t;
        p.point = 0.5 * (pair.a().point(sa, t) + pair.b().point(sb, t));
        p.frame = tangentFrame(na);
        addPolePoint(pair, p, na, poleSecondForm(pair.a(), ra, t, na, p.frame), poleSecondForm(pair.b(), rb, t, na, p.frame),
                     options.degenerateRatio, hi - lo, points);
      }
    }
  std::sort(points.begin(), points.end(), [](const TransitionPoint& x, const TransitionPoint& y) { return x.t < y.t; });
  if (statsOut) *statsOut = st;
  return points;
}

Sample poleOffsetSample(const IntersectionPair& pair, const TransitionPoint& p, const Vec3& x, double t) {
  Sample q;
  for (int side = 0; side < 2; ++side) {
    const DeformingSurface& S = sideSurface(pair, side);
    const Vec2& s = side == 0 ? p.s : p.sh;
    Vec2& out = sideParameters(q, side);
    PoleRow r;
    if (poleRowOf(S.base(), s, r)) {
      // Along the meridian nearest x's direction, by x's length over the meridian's speed.
      int best = 0;
      double bestDot = -2;
      double speed = 1;
      for (int k = 0; k < kMeridians; ++k) {
        const DeformedD1 d = S.d1(r.at(S.base(), k), p.t);
        const Vec3 e = r.inward() * (r.dir == 0 ? d.X0 : d.X1);
        const double c = e.normalized().dot(x.normalized());
        if (c > bestDot) bestDot = c, best = k, speed = e.norm();
      }
      out = r.at(S.base(), best);
      out[r.dir] += r.inward() * x.norm() / speed;
      out = S.base().wrap(out);
      pair.projectOnto(side, p.point + x, t, out);
    } else {
      const DeformedD1 d = S.d1(s, p.t);
      Vec2 a = Vec2::Zero();
      tangentCoordinates(d.X0, d.X1, x, a);
      out = S.base().wrap(s + a);
    }
  }
  return q;
}

}  // namespace tracer
