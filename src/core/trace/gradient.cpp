#include "tracer/trace/gradient.h"

#include <Eigen/Dense>
#include <cmath>
#include <sstream>

#include "tracer/core/error.h"
#include "tracer/trace/constrained_curve.h"
#include "tracer/trace/tangent_uv.h"

namespace tracer {
namespace {

// x' = tangential part of D, at unit 3D speed; stops where it vanishes.
class GradientCurve : public SurfaceOdeCurve {
 public:
  GradientCurve(const Surface& s, const Vec3& d) : SurfaceOdeCurve(s), d_(d) {}
  int dim() const override { return 2; }
  bool velocity(const VecX& x, VecX& v) const override {
    const SurfaceD1 d = s_.d1(x.head<2>());
    const Vec2 t = tangentialUv(d, d_);
    const double speed = (d.du * t.x() + d.dv * t.y()).norm();
    if (!(speed > 1e-300) || !t.allFinite()) return false;
    v = t / speed;
    return true;
  }
  int stopCount() const override { return 1; }
  // |D_t| / |D| falls to 1e-6: a stationary point of the height.
  double stopValue(int, const VecX& x) const override { return tangential(x) - 1e-6; }
  StopReason stopReason(int) const override { return StopReason::Stationary; }
  // At unit speed the flow overshoots a minimum of the height and turns back: stop there.
  bool stopsOnReversal() const override { return true; }
  double tangential(const VecX& x) const {
    const SurfaceD1 d = s_.d1(x.head<2>());
    const Vec3 n = d.normal().normalized();
    return (d_ - d_.dot(n) * n).norm();
  }

 private:
  Vec3 d_;  // unit
};

// The flow x' = -G^-1 (S_u . (S - Q), S_v . (S - Q)): the foot moves along minus the
// tangential part of S - Q, so that |S - Q|^2 decreases; stops where that part is small.
class DistanceFlow : public SurfaceOdeCurve {
 public:
  DistanceFlow(const Surface& s, const Vec3& q, double tol)
      : SurfaceOdeCurve(s), q_(q), tol_(tol) {}
  int dim() const override { return 2; }
  bool velocity(const VecX& x, VecX& v) const override {
    const SurfaceD1 d = s_.d1(x.head<2>());
    v = -tangentialUv(d, d.p - q_);
    return v.allFinite();
  }
  int stopCount() const override { return 1; }
  double stopValue(int, const VecX& x) const override {
    const SurfaceD1 d = s_.d1(x.head<2>());
    const Vec2 t = tangentialUv(d, d.p - q_);
    return (d.du * t.x() + d.dv * t.y()).norm() - tol_;
  }
  StopReason stopReason(int) const override { return StopReason::Converged; }
  bool arcLength() const override { return false; }
  bool wantsLength() const override { return false; }

 private:
  Vec3 q_;
  double tol_;
};

}  // namespace

TracedCurve gradientCurve(const Surface& surface, const Vec3& direction, const Vec2& startUv,
                          const TraceOptions& options) {
  const double n = direction.norm();
  if (!std::isfinite(n) || n == 0)
    throw InvalidInput("gradient curve: the direction is zero or NaN");
  if (!startUv.allFinite()) throw InvalidInput("gradient curve: the start has NaN parameters");
  GradientCurve curve(surface, direction / n);
  if (curve.tangential(startUv) <= 1e-6)
    throw DegenerateGeometry(
        "gradient curve: the direction is parallel to the surface normal at the start");
  // Downhill from the start; with options.bothDirections also uphill (against the field) up to
  // the start, as one curve.
  return traceCurve(curve, startUv, options);
}

ClosestPoint closestPoint(const Surface& surface, const Vec3& q, std::optional<Vec2> startUv,
                          const ClosestPointOptions& options) {
  if (!q.allFinite()) throw InvalidInput("closest point: the point has NaN coordinates");
  const ParamBox& box = surface.box();
  Vec2 s;
  if (startUv) {
    if (!startUv->allFinite()) throw InvalidInput("closest point: the start has NaN parameters");
    s = wrapUv(surface, *startUv);
  } else {
    // The nearest sample of a grid: the flow then finds the minimum of its basin.
    const int n = std::max(options.grid, 2);
    double best = std::numeric_limits<double>::infinity();
    for (int i = 0; i <= n; ++i)
      for (int j = 0; j <= n; ++j) {
        const Vec2 t(box.u0 + box.extent(0) * i / n, box.v0 + box.extent(1) * j / n);
        const double d = (surface.point(t) - q).squaredNorm();
        if (d < best) {
          best = d;
          s = t;
        }
      }
  }
  // Flow to near the minimum with a loose tolerance, then Newton.
  const double size = surface.size();
  DistanceFlow flow(surface, q, options.flowTol * size);
  TraceOptions o;
  o.absTol = o.relTol = 1e-6;
  o.maxStep = 0.5;
  o.maxLength = 40;
  o.bothDirections = false;
  const OdePath path = integrate(flow, s, 1, o, false);
  s = path.states.back().head<2>();
  bool onBoundary = false;
  int fixed = -1;
  if (path.stop == StopReason::Boundary) {
    // The flow hit an edge of the face: minimise along it.
    for (int dir = 0; dir < 2; ++dir)
      if (!surface.periodic(dir) &&
          (std::abs(s[dir] - box.lower(dir)) < 1e-12 || std::abs(s[dir] - box.upper(dir)) < 1e-12))
        fixed = dir;
    onBoundary = fixed >= 0;
  }
  // Newton on grad (|S - Q|^2 / 2) = (S_u . w, S_v . w) = 0, w = S - Q, with the Hessian
  // [S_u.S_u + w.S_uu, S_u.S_v + w.S_uv; ., S_v.S_v + w.S_vv].
  // One more step after the step criterion holds: it costs one evaluation and takes the foot
  // to rounding level.
  bool converged = false, polished = false;
  for (int it = 0; it < 50 && !polished; ++it) {
    polished = converged;
    const SurfaceD2 d = surface.d2(s);
    const Vec3 w = d.p - q;
    Vec2 g(d.du.dot(w), d.dv.dot(w));
    Eigen::Matrix2d H;
    H << d.du.dot(d.du) + w.dot(d.duu), d.du.dot(d.dv) + w.dot(d.duv), 0,
        d.dv.dot(d.dv) + w.dot(d.dvv);
    H(1, 0) = H(0, 1);
    Vec2 step;
    if (fixed >= 0) {
      const int k = 1 - fixed;
      step = Vec2::Zero();
      step[k] = g[k] / H(k, k);
    } else {
      step = H.fullPivLu().solve(g);
      // Not a minimum direction (saddle/maximum of the distance): take a gradient step.
      if (g.dot(step) <= 0 || !step.allFinite()) step = tangentialUv(d, w);
    }
    if (!step.allFinite()) break;
    s -= step;
    // Clamp into the box; a clamped coordinate is a boundary minimum.
    for (int dir = 0; dir < 2; ++dir) {
      if (surface.periodic(dir)) continue;
      const double c = std::clamp(s[dir], box.lower(dir), box.upper(dir));
      if (c != s[dir] && fixed < 0) {
        fixed = dir;
        onBoundary = true;
      }
      s[dir] = c;
    }
    s = wrapUv(surface, s);
    converged = converged || step.norm() <= options.tol * (1 + s.lpNorm<Eigen::Infinity>()) ||
                (d.du * step.x() + d.dv * step.y()).norm() <= options.tol * size;
  }
  if (!converged) throw NotConverged("closest point: Newton did not converge");
  ClosestPoint r;
  r.uv = s;
  r.point = surface.point(s);
  r.distance = (r.point - q).norm();
  r.onBoundary = onBoundary;
  return r;
}

}  // namespace tracer
