#include "tracer/trace/constrained_curve.h"

#include <Eigen/LU>
#include <cmath>
#include <sstream>

#include "tracer/core/error.h"
#include "tracer/core/segment_distance.h"
#include "tracer/trace/tangent_uv.h"

namespace tracer {

bool newtonProject(const Equations& eq, VecX& x, double tol, int fixed,
                   const std::function<void(VecX&)>& wrap) {
  VecX F;
  MatX J;
  double lastStep = std::numeric_limits<double>::infinity();
  if (wrap) wrap(x);
  for (int it = 0; it < 30; ++it) {
    eq(x, F, J);
    if (!F.allFinite() || !J.allFinite()) return false;
    if (fixed >= 0) J.col(fixed).setZero();
    const MatX JJt = J * J.transpose();
    Eigen::FullPivLU<MatX> lu(JJt);
    if (!lu.isInvertible()) return false;
    const VecX dx = J.transpose() * lu.solve(F);
    x -= dx;
    if (wrap) wrap(x);
    const double step = dx.norm(), scale = 1 + x.lpNorm<Eigen::Infinity>();
    if (step <= tol * scale) return true;
    // Stalled at rounding level: as close as doubles get.
    if (it >= 3 && step <= 1e-9 * scale && step >= 0.5 * lastStep) return true;
    lastStep = step;
  }
  return false;
}

VecX nullVector(const MatX& J) {
  const int m = int(J.rows()), n = int(J.cols());
  VecX t(n);
  for (int i = 0; i < n; ++i) {
    MatX minor(m, m);
    for (int c = 0, k = 0; c < n; ++c)
      if (c != i) minor.col(k++) = J.col(c);
    t[i] = ((i % 2) ? -1.0 : 1.0) * minor.determinant();
  }
  return t;
}

bool ConstrainedCurve::velocity(const VecX& x, VecX& v) const {
  VecX F;
  MatX J;
  equations(x, F, J);
  const VecX t = nullVector(J);
  const MatX P = pointJacobian(x);
  const double speed = (P * t).norm();
  // A tangent that the parametrisation maps to (almost) nothing, as along a pole's row of a
  // sphere's uv box, is no curve tangent.
  if (!(speed > 1e-10 * P.norm() * t.norm()) || !std::isfinite(speed)) return false;
  const double norm = stateArc_ ? t.norm() : speed;
  v = t / norm;
  return true;
}

double ConstrainedCurve::regularity(const VecX& x) const {
  VecX F;
  MatX J;
  equations(x, F, J);
  return (pointJacobian(x) * nullVector(J)).norm();
}

double ConstrainedCurve::residual(const VecX& x) const {
  VecX F;
  MatX J;
  equations(x, F, J);
  return F.norm();
}

bool ConstrainedCurve::project(VecX& x) const {
  return newtonProject([this](const VecX& y, VecX& F, MatX& J) { equations(y, F, J); }, x, 1e-14,
                       -1, [this](VecX& y) { wrap(y); });
}

void ConstrainedCurve::projectOnBound(VecX& x, const DomainBound& b) const {
  x[b.coord] = b.value;
  newtonProject([this](const VecX& y, VecX& F, MatX& J) { equations(y, F, J); }, x, 1e-14, b.coord);
}

bool ConstrainedCurve::projectOnPlane(VecX& x, const Vec3& origin, const Vec3& normal) const {
  // F and the plane: dim equations in dim unknowns, a regular square system where the plane
  // crosses the curve.
  auto eq = [&](const VecX& y, VecX& F, MatX& J) {
    VecX f;
    MatX j;
    equations(y, f, j);
    F.resize(f.size() + 1);
    J.resize(j.rows() + 1, j.cols());
    F.head(f.size()) = f;
    J.topRows(j.rows()) = j;
    F[f.size()] = (point(y) - origin).dot(normal);
    J.row(j.rows()) = normal.transpose() * pointJacobian(y);
  };
  return newtonProject(eq, x, 1e-14, -1, [this](VecX& y) { wrap(y); });
}

void appendSurfaceBounds(const Surface& s, int offset, std::vector<DomainBound>& out) {
  for (int dir = 0; dir < 2; ++dir) {
    // Poles are crossed by wrap(), periodic directions wrap: neither bounds the domain.
    if (s.periodic(dir)) continue;
    if (!s.pole(dir, 0)) out.push_back({offset + dir, s.box().lower(dir), +1});
    if (!s.pole(dir, 1)) out.push_back({offset + dir, s.box().upper(dir), -1});
  }
}

void appendBoxBounds(const Vec3& lo, const Vec3& hi, std::vector<DomainBound>& out) {
  for (int k = 0; k < 3; ++k) {
    out.push_back({k, lo[k], +1});
    out.push_back({k, hi[k], -1});
  }
}

// --- UvCurve

double UvCurve::g(const Vec2& s, Vec2* grad) const {
  SurfaceD2 d;
  if (eq_.needsD2) {
    d = surface_.d2(s);
  } else {
    const SurfaceD1 d1 = surface_.d1(s);
    d.p = d1.p;
    d.du = d1.du;
    d.dv = d1.dv;
    d.duu = d.duv = d.dvv = Vec3::Zero();
  }
  Vec2 gr;
  const double value = eq_.g(d, gr);
  if (grad) *grad = gr;
  return value;
}

void UvCurve::equations(const VecX& x, VecX& F, MatX& J) const {
  Vec2 grad;
  F.resize(1);
  J.resize(1, 2);
  F[0] = g(x.head<2>(), &grad);
  J(0, 0) = grad.x();
  J(0, 1) = grad.y();
}

MatX UvCurve::pointJacobian(const VecX& x) const {
  const SurfaceD1 d = surface_.d1(x.head<2>());
  MatX P(3, 2);
  P.col(0) = d.du;
  P.col(1) = d.dv;
  return P;
}

std::vector<DomainBound> UvCurve::bounds() const {
  std::vector<DomainBound> b;
  appendSurfaceBounds(surface_, 0, b);
  return b;
}

// --- SpaceCurve

void SpaceCurve::equations(const VecX& x, VecX& F, MatX& J) const {
  Vec3 gf, gg;
  F.resize(2);
  J.resize(2, 3);
  F[0] = f_->evaluate(x.head<3>(), gf);
  F[1] = g_->evaluate(x.head<3>(), gg);
  J.row(0) = gf.transpose();
  J.row(1) = gg.transpose();
}

std::vector<DomainBound> SpaceCurve::bounds() const {
  std::vector<DomainBound> b;
  if (boxed_) appendBoxBounds(lo_, hi_, b);
  return b;
}

// --- PairCurve

void PairCurve::equations(const VecX& x, VecX& F, MatX& J) const {
  const SurfaceD1 da = a_.d1(x.segment<2>(0)), db = b_.d1(x.segment<2>(2));
  F = da.p - db.p;
  J.resize(3, 4);
  J.col(0) = da.du;
  J.col(1) = da.dv;
  J.col(2) = -db.du;
  J.col(3) = -db.dv;
}

MatX PairCurve::pointJacobian(const VecX& x) const {
  const SurfaceD1 d = a_.d1(x.segment<2>(0));
  MatX P = MatX::Zero(3, 4);
  P.col(0) = d.du;
  P.col(1) = d.dv;
  return P;
}

void PairCurve::wrap(VecX& x) const {
  x.segment<2>(0) = wrapUv(a_, x.segment<2>(0));
  x.segment<2>(2) = wrapUv(b_, x.segment<2>(2));
}

std::vector<DomainBound> PairCurve::bounds() const {
  std::vector<DomainBound> b;
  appendSurfaceBounds(a_, 0, b);
  appendSurfaceBounds(b_, 2, b);
  return b;
}

// --- Seeds

std::vector<VecX> uvSeeds(const UvCurve& curve, int grid) {
  const Surface& s = curve.surface();
  const ParamBox& box = s.box();
  const int n = std::max(grid, 2);
  std::vector<double> g((n + 1) * (n + 1));
  auto node = [&](int i, int j) {
    return Vec2(box.u0 + box.extent(0) * i / n, box.v0 + box.extent(1) * j / n);
  };
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) g[i * (n + 1) + j] = curve.g(node(i, j));
  std::vector<VecX> seeds;
  auto edge = [&](int i0, int j0, int i1, int j1) {
    const double a = g[i0 * (n + 1) + j0], b = g[i1 * (n + 1) + j1];
    if (a == 0) {
      seeds.push_back(node(i0, j0));
    } else if ((a < 0) != (b < 0) && b != 0) {
      const double w = a / (a - b);
      seeds.push_back((1 - w) * node(i0, j0) + w * node(i1, j1));
    }
  };
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) {
      if (i < n) edge(i, j, i + 1, j);
      if (j < n) edge(i, j, i, j + 1);
    }
  return seeds;
}

std::vector<VecX> spaceSeeds(const SpaceCurve& curve, const Vec3& lo, const Vec3& hi, int grid) {
  const int n = std::max(grid, 2);
  const Vec3 h = (hi - lo) / n;
  std::vector<double> f((n + 1) * (n + 1) * (n + 1)), g(f.size());
  auto id = [&](int i, int j, int k) { return (i * (n + 1) + j) * (n + 1) + k; };
  VecX F;
  MatX J;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j)
      for (int k = 0; k <= n; ++k) {
        const VecX x = (lo + Vec3(i * h.x(), j * h.y(), k * h.z())).eval();
        curve.equations(x, F, J);
        f[id(i, j, k)] = F[0];
        g[id(i, j, k)] = F[1];
      }
  std::vector<VecX> seeds;
  const Equations eq = [&curve](const VecX& y, VecX& F, MatX& J) { curve.equations(y, F, J); };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        bool fNeg = false, fPos = false, gNeg = false, gPos = false;
        for (int c = 0; c < 8; ++c) {
          const int m = id(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1));
          (f[m] < 0 ? fNeg : fPos) = true;
          (g[m] < 0 ? gNeg : gPos) = true;
        }
        if (!(fNeg && fPos && gNeg && gPos)) continue;
        const Vec3 centre = lo + Vec3((i + 0.5) * h.x(), (j + 0.5) * h.y(), (k + 0.5) * h.z());
        VecX x = centre;
        if (newtonProject(eq, x, 1e-14) && (x.head<3>() - centre).norm() < 2 * h.norm())
          seeds.push_back(x);
      }
  return seeds;
}

std::vector<TracedCurve> traceComponents(const ConstrainedCurve& curve,
                                         const std::vector<VecX>& seeds, double near,
                                         const TraceOptions& options) {
  std::vector<TracedCurve> curves;
  auto nearTraced = [&](const Vec3& p, double tol) {
    for (const TracedCurve& c : curves) {
      for (size_t i = 0; i + 1 < c.points.size(); ++i)
        if (segmentDistance(c.points[i], c.points[i + 1], p) < tol) return true;
      if (c.points.size() == 1 && (c.points[0] - p).norm() < tol) return true;
    }
    return false;
  };
  VecX v(curve.dim());
  for (const VecX& seed : seeds) {
    if (nearTraced(curve.point(seed), near)) continue;
    VecX x = seed;
    if (!curve.project(x)) continue;
    curve.wrap(x);
    if (nearTraced(curve.point(x), near)) continue;
    if (!curve.velocity(x, v)) continue;  // a singular point: its branches have other seeds
    curves.push_back(traceCurve(curve, x, options));
  }
  return curves;
}

VecX projectStart(const ConstrainedCurve& curve, const VecX& start, const std::string& what) {
  if (!start.allFinite()) throw InvalidInput(what + ": the start has NaN coordinates");
  VecX x = start;
  if (!curve.project(x))
    throw NotConverged(what + ": Newton from the start did not converge onto the curve");
  const double d = (curve.point(x) - curve.point(start)).norm();
  if (d > 1e-6 * curve.size()) {
    std::ostringstream s;
    s << what << ": the start is off the curve (at distance " << d << ")";
    throw InvalidInput(s.str());
  }
  curve.wrap(x);
  return x;
}

}  // namespace tracer

namespace tracer {

void implicitBox(const std::vector<const ImplicitSurface*>& surfaces, const TraceOptions& options,
                 const std::string& what, Vec3& lo, Vec3& hi) {
  if (options.hasBox()) {
    lo = options.boxMin;
    hi = options.boxMax;
    return;
  }
  bool any = false;
  for (const ImplicitSurface* s : surfaces) {
    Vec3 l, h;
    if (!s->bounds(l, h)) continue;
    lo = any ? Vec3(lo.cwiseMax(l)) : l;
    hi = any ? Vec3(hi.cwiseMin(h)) : h;
    any = true;
  }
  if (!any)
    throw InvalidInput(what + ": the implicit surface is unbounded; give a box (box_min, box_max)");
  const Vec3 grow = 0.05 * (hi - lo).cwiseAbs() + Vec3::Constant(1e-9);
  lo -= grow;
  hi += grow;
}

void checkOnSurface(const ImplicitSurface& f, const Vec3& p, double size, const std::string& what) {
  if (!p.allFinite()) throw InvalidInput(what + ": the start point has NaN coordinates");
  Vec3 g;
  const double v = f.evaluate(p, g);
  const double d = std::abs(v) / std::max(g.norm(), 1e-300);
  if (d > 1e-6 * size) {
    std::ostringstream s;
    s << what << ": the start point is off the surface (distance about " << d << ")";
    throw InvalidInput(s.str());
  }
}

}  // namespace tracer
