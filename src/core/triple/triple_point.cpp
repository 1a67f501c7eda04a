#include "tracer/triple/triple_point.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "tracer/core/error.h"

namespace tracer {

TripleVector TriplePoint::vector() const {
  TripleVector y;
  y << uvA, uvB, uvC, t;
  return y;
}

TriplePoint TriplePoint::fromVector(const TripleVector& y) {
  TriplePoint p;
  p.uvA = y.segment<2>(0);
  p.uvB = y.segment<2>(2);
  p.uvC = y.segment<2>(4);
  p.t = y(6);
  return p;
}

TripleSurfaces::TripleSurfaces(std::shared_ptr<const DeformingSurface> a,
                               std::shared_ptr<const DeformingSurface> b,
                               std::shared_ptr<const DeformingSurface> c)
    : a_(std::move(a)), b_(std::move(b)), c_(std::move(c)) {
  if (!a_ || !b_ || !c_) throw InvalidInput("triple points: a surface is missing");
  size_ = std::min({a_->base().size(), b_->base().size(), c_->base().size()});
}

TripleResidual TripleSurfaces::residual(const TripleVector& y) const {
  const double t = y(6);
  const Vec3 x = a_->point(y.segment<2>(0), t);
  TripleResidual r;
  r << b_->point(y.segment<2>(2), t) - x, c_->point(y.segment<2>(4), t) - x;
  return r;
}

TripleJacobian TripleSurfaces::jacobian(const TripleVector& y) const {
  const double t = y(6);
  const DeformedD1 x = a_->d1(y.segment<2>(0), t), xb = b_->d1(y.segment<2>(2), t),
                   xc = c_->d1(y.segment<2>(4), t);
  TripleJacobian J = TripleJacobian::Zero();
  J.block<3, 1>(0, 0) = -x.X0;
  J.block<3, 1>(0, 1) = -x.X1;
  J.block<3, 1>(0, 2) = xb.X0;
  J.block<3, 1>(0, 3) = xb.X1;
  J.block<3, 1>(0, 6) = xb.U - x.U;
  J.block<3, 1>(3, 0) = -x.X0;
  J.block<3, 1>(3, 1) = -x.X1;
  J.block<3, 1>(3, 4) = xc.X0;
  J.block<3, 1>(3, 5) = xc.X1;
  J.block<3, 1>(3, 6) = xc.U - x.U;
  return J;
}

TripleVector TripleSurfaces::tangent(const TripleVector& y) const {
  const TripleJacobian J = jacobian(y);
  // Generalised cross product: row r of J dotted with T is the 7x7 determinant of J with row r
  // repeated, hence zero. Seven 6x6 determinants by LU (Eigen) are cheap next to evaluation.
  TripleVector T;
  for (int i = 0; i < 7; ++i) {
    Eigen::Matrix<double, 6, 6> M;
    for (int k = 0, c = 0; k < 7; ++k)
      if (k != i) M.col(c++) = J.col(k);
    T(i) = ((i % 2) ? -1.0 : 1.0) * M.determinant();
  }
  return T;
}

double TripleSurfaces::tripleProduct(const TripleVector& y) const {
  const double t = y(6);
  const Vec3 n = a_->d1(y.segment<2>(0), t).normal(), nb = b_->d1(y.segment<2>(2), t).normal(),
             nc = c_->d1(y.segment<2>(4), t).normal();
  return n.dot(nb.cross(nc));
}

TripleVector TripleSurfaces::tripleProductGradient(const TripleVector& y) const {
  const double t = y(6);
  const DeformedD2 d[3] = {a_->d2(y.segment<2>(0), t), b_->d2(y.segment<2>(2), t),
                           c_->d2(y.segment<2>(4), t)};
  Vec3 n[3], dn[3][3];  // dn[k][0..1]: dN/ds_i of surface k; dn[k][2]: dN/dt (X_i = x_i + t U_i)
  for (int k = 0; k < 3; ++k) {
    n[k] = d[k].X0.cross(d[k].X1);
    dn[k][0] = d[k].X00.cross(d[k].X1) + d[k].X0.cross(d[k].X01);
    dn[k][1] = d[k].X01.cross(d[k].X1) + d[k].X0.cross(d[k].X11);
    dn[k][2] = d[k].U0.cross(d[k].X1) + d[k].X0.cross(d[k].U1);
  }
  // [N0 N1 N2] is linear in each factor: the derivative replaces one factor at a time.
  auto triple = [](const Vec3& a, const Vec3& b, const Vec3& c) { return a.dot(b.cross(c)); };
  auto replaced = [&](int k, const Vec3& v) {
    return triple(k == 0 ? v : n[0], k == 1 ? v : n[1], k == 2 ? v : n[2]);
  };
  TripleVector g;
  for (int k = 0; k < 3; ++k)
    for (int i = 0; i < 2; ++i) g(2 * k + i) = replaced(k, dn[k][i]);
  g(6) = replaced(0, dn[0][2]) + replaced(1, dn[1][2]) + replaced(2, dn[2][2]);
  return g;
}

TripleVector TripleSurfaces::wrap(const TripleVector& y) const {
  TripleVector w = y;
  w.segment<2>(0) = a_->base().wrap(y.segment<2>(0));
  w.segment<2>(2) = b_->base().wrap(y.segment<2>(2));
  w.segment<2>(4) = c_->base().wrap(y.segment<2>(4));
  return w;
}

TriplePoint TripleSurfaces::point(const TripleVector& y) const {
  const TripleVector w = wrap(y);
  TriplePoint p = TriplePoint::fromVector(w);
  p.point = (a_->point(p.uvA, p.t) + b_->point(p.uvB, p.t) + c_->point(p.uvC, p.t)) / 3;
  return p;
}

bool TripleSurfaces::inside(const TripleVector& y, double slack) const {
  for (int k = 0; k < 3; ++k) {
    const Surface& base = owner(2 * k).base();
    const double su = slack * base.box().extent(0), sv = slack * base.box().extent(1);
    const Vec2 s = y.segment<2>(2 * k);
    if (!base.periodic(0) && (s.x() < base.box().u0 - su || s.x() > base.box().u1 + su)) return false;
    if (!base.periodic(1) && (s.y() < base.box().v0 - sv || s.y() > base.box().v1 + sv)) return false;
  }
  return true;
}

TripleRefineResult refineTriplePoint(const TripleSurfaces& s, TripleVector& y, double tolerance,
                                     int maxIterations) {
  TripleRefineResult r;
  for (;;) {
    const TripleResidual f = s.residual(y);
    r.residual = f.cwiseAbs().maxCoeff();
    if (!std::isfinite(r.residual)) return r;
    if (r.residual <= tolerance) {
      r.converged = true;
      return r;
    }
    if (r.iterations >= maxIterations) return r;
    ++r.iterations;
    const Eigen::Matrix<double, 6, 6> J = s.jacobian(y).leftCols<6>();
    const Eigen::FullPivLU<Eigen::Matrix<double, 6, 6>> lu(J);
    if (!lu.isInvertible()) return r;
    y.head<6>() -= lu.solve(f);
    y = s.wrap(y);
  }
}

}  // namespace tracer
