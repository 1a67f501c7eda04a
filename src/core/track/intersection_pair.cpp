#include "tracer/track/intersection_pair.h"

#include <Eigen/Dense>
#include <cmath>

#include "tracer/core/error.h"
#include "tracer/core/tangent_coordinates.h"

namespace tracer {
namespace {

// Relative conditioning floor for the 3x3 and 4x4 systems: below it the tangent planes are
// taken as coincident (a transition point) or a parametrisation as singular.
constexpr double kSingular = 1e-10;

}  // namespace

IntersectionPair::IntersectionPair(std::shared_ptr<const DeformingSurface> a,
                                   std::shared_ptr<const DeformingSurface> b)
    : a_(std::move(a)), b_(std::move(b)) {
  if (!a_ || !b_) throw InvalidInput("IntersectionPair: missing surface");
  size_ = std::min(a_->base().size(), b_->base().size());
}

void IntersectionPair::setConverged(Sample& q, double /*t*/, const DeformedD1& x, const DeformedD1& y) {
  q.p = 0.5 * (x.X + y.X);
  const Vec3 T = x.normal().cross(y.normal());
  if (T.norm() > 0) q.tangent = T.normalized();
}

bool IntersectionPair::projectOnto(int side, const Vec3& P, double t, Vec2& s) const {
  const DeformingSurface& S = side == 0 ? *a_ : *b_;
  for (int it = 0; it < 8; ++it) {
    const DeformedD1 x = S.d1(s, t);
    Vec2 ds;
    if (!tangentCoordinates(x.X0, x.X1, P - x.X, ds)) return false;
    s = S.base().wrap(s + ds);
    if ((x.X0 * ds.x() + x.X1 * ds.y()).norm() <= 1e-3 * (P - x.X).norm() + 1e-15 * size_) break;
  }
  return s.allFinite();
}

Sample IntersectionPair::between(const Sample& a, const Sample& b, double f, double t) const {
  const Surface& A = a_->base();
  const Surface& B = b_->base();
  Sample m;
  m.s = A.wrap(a.s + f * A.delta(a.s, b.s));
  m.sh = B.wrap(a.sh + f * B.delta(a.sh, b.sh));
  // Across a pole the parameters do not interpolate (u turns half a period): start instead
  // from the projections of the point on the chord.
  const Vec3 c = a.p + f * (b.p - a.p);
  const double gap = (b.p - a.p).norm();
  // Projected from a's parameters, then, if that stays far (a may sit on the singular point
  // itself: a cone's apex, where the parameters say nothing), from b's.
  auto project = [&](int side, const DeformingSurface& S, Vec2& s, const Vec2& sa, const Vec2& sb) {
    if ((S.point(s, t) - c).norm() <= 0.5 * gap) return;
    s = sa;
    if (projectOnto(side, c, t, s) && (S.point(s, t) - c).norm() <= 0.5 * gap) return;
    s = sb;
    projectOnto(side, c, t, s);
  };
  project(0, *a_, m.s, a.s, b.s);
  project(1, *b_, m.sh, a.sh, b.sh);
  return m;
}

Vec3 IntersectionPair::residual(const Sample& q, double t) const {
  return b_->point(q.sh, t) - a_->point(q.s, t);
}

void IntersectionPair::updateGeometry(Sample& q, double t) const {
  const DeformedD1 x = a_->d1(q.s, t), y = b_->d1(q.sh, t);
  q.p = 0.5 * (x.X + y.X);
  const Vec3 T = x.normal().cross(y.normal());
  const double n = T.norm();
  if (n > 0) q.tangent = T / n;
}

bool IntersectionPair::velocity(const Sample& q, double t, EvolutionField field, Velocity& v) const {
  return velocity(a_->d1(q.s, t), b_->d1(q.sh, t), field, v);
}

bool IntersectionPair::velocity(const DeformedD1& x, const DeformedD1& y, EvolutionField field, Velocity& v) const {
  const Vec3 N = x.normal(), Nh = y.normal();
  const Vec3 dU = y.U - x.U;
  const Vec3 T = N.cross(Nh);
  const double scale = N.norm() * Nh.norm();
  if (!(T.norm() > kSingular * scale) || !(scale > 0)) return false;

  switch (field) {
    case EvolutionField::Zeta: {
      // dU = a X_0 + b X_1 + c Nb, Nb = (N x N^) x N^ in B's tangent plane; then
      // -c Nb = a^ X^_0 + b^ X^_1.
      const Vec3 Nb = T.cross(Nh);
      Eigen::Matrix3d M;
      M << x.X0, x.X1, Nb;
      const double det = M.determinant();
      if (!(std::abs(det) > kSingular * x.X0.norm() * x.X1.norm() * Nb.norm())) return false;
      const Vec3 abc = M.inverse() * dU;
      Vec2 abh;
      if (!tangentCoordinates(y.X0, y.X1, -abc.z() * Nb, abh)) return false;
      v.ds = abc.head<2>();
      v.dsh = abh;
      v.dp = x.U + abc.x() * x.X0 + abc.y() * x.X1;
      return true;
    }
    case EvolutionField::Eta: {
      // The mirror image: -dU = a^ X^_0 + b^ X^_1 + c Na, Na = (N^ x N) x N; -c Na = a X_0 + b X_1.
      const Vec3 Na = (-T).cross(N);
      Eigen::Matrix3d M;
      M << y.X0, y.X1, Na;
      const double det = M.determinant();
      if (!(std::abs(det) > kSingular * y.X0.norm() * y.X1.norm() * Na.norm())) return false;
      const Vec3 abc = M.inverse() * (-dU);
      Vec2 ab;
      if (!tangentCoordinates(x.X0, x.X1, -abc.z() * Na, ab)) return false;
      v.ds = ab;
      v.dsh = abc.head<2>();
      v.dp = y.U + abc.x() * y.X0 + abc.y() * y.X1;
      return true;
    }
    case EvolutionField::Chi: {
      // Both points move with the same 3D velocity, which has no component along T:
      // X_0 a + X_1 b - X^_0 a^ - X^_1 b^ = dU and (U + X_0 a + X_1 b) . T = 0.
      const Vec3 Tu = T / T.norm();
      Eigen::Matrix4d M;
      M.block<3, 1>(0, 0) = x.X0;
      M.block<3, 1>(0, 1) = x.X1;
      M.block<3, 1>(0, 2) = -y.X0;
      M.block<3, 1>(0, 3) = -y.X1;
      M(3, 0) = Tu.dot(x.X0);
      M(3, 1) = Tu.dot(x.X1);
      M(3, 2) = 0;
      M(3, 3) = 0;
      Eigen::Vector4d rhs;
      rhs << dU, -Tu.dot(x.U);
      Eigen::FullPivLU<Eigen::Matrix4d> lu(M);
      if (lu.rank() < 4) return false;
      const Eigen::Vector4d w = lu.solve(rhs);
      if (!w.allFinite() || !((M * w - rhs).norm() <= 1e-8 * (rhs.norm() + M.norm() * w.norm())))
        return false;
      v.ds = w.head<2>();
      v.dsh = w.tail<2>();
      v.dp = x.U + w(0) * x.X0 + w(1) * x.X1;
      return true;
    }
  }
  return false;
}

RefineResult IntersectionPair::refine(Sample& q, double t, double tolerance, int maxIterations,
                                      std::pair<DeformedD1, DeformedD1>* jets) const {
  RefineResult r;
  for (int it = 0;; ++it) {
    const DeformedD1 x = a_->d1(q.s, t), y = b_->d1(q.sh, t);
    const Vec3 d = y.X - x.X;
    r.residual = d.norm();
    if (it == 0) r.initialResidual = r.residual;
    r.iterations = it;
    if (!std::isfinite(r.residual)) return r;
    if (r.residual <= tolerance) {
      setConverged(q, t, x, y);
      if (jets) *jets = {x, y};
      r.converged = true;
      return r;
    }
    if (it >= maxIterations) return r;
    // J = [-X_0 -X_1 X^_0 X^_1]; minimum-norm step delta = -J^T (J J^T)^-1 d.
    Eigen::Matrix<double, 3, 4> J;
    J << -x.X0, -x.X1, y.X0, y.X1;
    const Eigen::Matrix3d JJt = J * J.transpose();
    // Coincident tangent planes make J J^T singular (rank 2).
    // Zero first: the call leaves it unwritten when JJt is singular (a GCC 14 warning otherwise).
    Eigen::Matrix3d inverse = Eigen::Matrix3d::Zero();
    double det = 0;
    bool invertible = false;
    JJt.computeInverseAndDetWithCheck(inverse, det, invertible, 0.0);  // one cofactor pass for both
    const double trace = JJt.trace();
    if (!(det > 1e-14 * trace * trace * trace)) return r;
    const Eigen::Vector4d delta = -J.transpose() * (inverse * d);
    if (!delta.allFinite()) return r;
    q.s = a_->base().wrap(q.s + delta.head<2>());
    q.sh = b_->base().wrap(q.sh + delta.tail<2>());
  }
}

RefineResult IntersectionPair::refineOnPlane(Sample& q, double t, const Vec3& c, const Vec3& n,
                                             double tolerance, int maxIterations) const {
  RefineResult r;
  const Vec3 nu = n.normalized();
  for (int it = 0;; ++it) {
    const DeformedD1 x = a_->d1(q.s, t), y = b_->d1(q.sh, t);
    Eigen::Vector4d F;
    F << y.X - x.X, (x.X - c).dot(nu);
    r.residual = F.head<3>().norm();
    r.iterations = it;
    if (!F.allFinite()) return r;
    if (F.norm() <= tolerance) {
      setConverged(q, t, x, y);
      r.converged = true;
      return r;
    }
    if (it >= maxIterations) return r;
    Eigen::Matrix4d J;
    J.block<3, 1>(0, 0) = -x.X0;
    J.block<3, 1>(0, 1) = -x.X1;
    J.block<3, 1>(0, 2) = y.X0;
    J.block<3, 1>(0, 3) = y.X1;
    J(3, 0) = nu.dot(x.X0);
    J(3, 1) = nu.dot(x.X1);
    J(3, 2) = J(3, 3) = 0;
    Eigen::FullPivLU<Eigen::Matrix4d> lu(J);
    if (lu.rank() < 4) return r;
    const Eigen::Vector4d delta = -lu.solve(F);
    if (!delta.allFinite()) return r;
    q.s = a_->base().wrap(q.s + delta.head<2>());
    q.sh = b_->base().wrap(q.sh + delta.tail<2>());
  }
}

}  // namespace tracer
