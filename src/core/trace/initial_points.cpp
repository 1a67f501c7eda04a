#include "tracer/trace/initial_points.h"

#include <cmath>
#include <sstream>

#include "tracer/core/error.h"
#include "tracer/trace/constrained_curve.h"
#include "tracer/trace/tangent_uv.h"

namespace tracer {
namespace {

// The flow x' = -phi grad phi / |grad phi|^2, so that d phi / dt = -phi: phi decays like
// exp(-t) from either sign (the paper's walk along -+ grad). Stops where |phi| < target.
class PotentialFlow : public OdeCurve {
 public:
  using Potential = std::function<double(const VecX& x, VecX& grad)>;
  PotentialFlow(int dim, Potential phi, std::function<Vec3(const VecX&)> point, double size,
                double target, double speedCap)
      : dim_(dim),
        phi_(std::move(phi)),
        point_(std::move(point)),
        size_(size),
        target_(target),
        cap_(speedCap) {}
  int dim() const override { return dim_; }
  bool velocity(const VecX& x, VecX& v) const override {
    VecX g;
    const double p = phi_(x, g);
    const double g2 = g.squaredNorm();
    if (!(g2 > 0)) return false;
    v = -p * g / g2;
    // Stalled at a positive minimum: the flow would run away.
    return v.allFinite() && v.norm() < cap_;
  }
  bool project(VecX& x) const override { return projectFn ? projectFn(x) : true; }
  void wrap(VecX& x) const override {
    if (wrapFn) wrapFn(x);
  }
  Vec3 point(const VecX& x) const override { return point_(x); }
  std::vector<DomainBound> bounds() const override { return bounds_; }
  int stopCount() const override { return 1; }
  double stopValue(int, const VecX& x) const override {
    VecX g;
    return std::abs(phi_(x, g)) - target_;
  }
  StopReason stopReason(int) const override { return StopReason::Converged; }
  double size() const override { return size_; }
  bool arcLength() const override { return false; }
  bool wantsLength() const override { return false; }

  std::function<bool(VecX&)> projectFn;
  std::function<void(VecX&)> wrapFn;
  std::vector<DomainBound> bounds_;

 private:
  int dim_;
  Potential phi_;
  std::function<Vec3(const VecX&)> point_;
  double size_, target_, cap_;
};

TraceOptions flowOptions(const TraceOptions& o) {
  TraceOptions f;
  f.absTol = std::max(o.absTol, 1e-9);
  f.relTol = 1e-6;
  f.maxStep = 0.5;   // in flow time
  f.maxLength = 60;  // phi shrinks by exp(-60)
  f.maxSteps = o.maxSteps;
  f.bothDirections = false;
  return f;
}

VecX runFlow(const PotentialFlow& flow, const VecX& start, const TraceOptions& o,
             const char* what) {
  const OdePath path = integrate(flow, start, 1, flowOptions(o), false);
  if (path.stop != StopReason::Converged) {
    VecX g;
    std::ostringstream s;
    s << what << ": no intersection near the start (the gradient flow ended by '"
      << stopName(path.stop) << "' at " << flow.point(path.states.back()).transpose() << ")";
    throw NotConverged(s.str());
  }
  return path.states.back();
}

}  // namespace

VecX pairInitialPoint(const Surface& a, const Surface& b, const VecX& start,
                      const TraceOptions& options) {
  if (start.size() != 4 || !start.allFinite())
    throw InvalidInput("initial point: the start needs 4 finite parameters (u1, v1, u2, v2)");
  const double size = std::max(a.size(), b.size());
  // phi = D^2 = |S1 - S2|^2, grad = 2 (S1_u . w, S1_v . w, -S2_u . w, -S2_v . w).
  auto phi = [&](const VecX& x, VecX& g) {
    const SurfaceD1 da = a.d1(x.segment<2>(0)), db = b.d1(x.segment<2>(2));
    const Vec3 w = da.p - db.p;
    g.resize(4);
    g << 2 * da.du.dot(w), 2 * da.dv.dot(w), -2 * db.du.dot(w), -2 * db.dv.dot(w);
    return w.squaredNorm();
  };
  const double extent =
      a.box().extent(0) + a.box().extent(1) + b.box().extent(0) + b.box().extent(1);
  const double target = 1e-6 * size * size;  // D < 1e-3 size: Newton takes over
  PotentialFlow flow(
      4, phi, [&](const VecX& x) { return a.point(x.head<2>()); }, size, target, 100 * extent);
  PairCurve pair(a, b);
  flow.wrapFn = [&](VecX& x) { pair.wrap(x); };
  flow.bounds_ = pair.bounds();
  VecX x = runFlow(flow, start, options, "surface/surface initial point");
  if (!pair.project(x))
    throw NotConverged("surface/surface initial point: Newton did not converge");
  pair.wrap(x);
  return x;
}

Vec2 surfaceImplicitInitialPoint(const Surface& surface, const ImplicitSurface& f,
                                 const Vec2& startUv, const TraceOptions& options) {
  if (!startUv.allFinite()) throw InvalidInput("initial point: the start has NaN parameters");
  auto phi = [&](const VecX& x, VecX& g) {
    const SurfaceD1 d = surface.d1(x.head<2>());
    Vec3 gf;
    const double v = f.evaluate(d.p, gf);
    g.resize(2);
    g << gf.dot(d.du), gf.dot(d.dv);
    return v;
  };
  const double size = surface.size();
  PotentialFlow flow(
      2, phi, [&](const VecX& x) { return surface.point(x.head<2>()); }, size,
      1e-4 * std::max(f.scale(), 1e-3 * size),
      100 * (surface.box().extent(0) + surface.box().extent(1)));
  flow.wrapFn = [&](VecX& x) { x.head<2>() = wrapUv(surface, x.head<2>()); };
  appendSurfaceBounds(surface, 0, flow.bounds_);
  VecX x = runFlow(flow, startUv, options, "surface/implicit initial point");
  UvEquation eq;
  eq.g = [&f](const SurfaceD2& d, Vec2& grad) {
    Vec3 gf;
    const double v = f.evaluate(d.p, gf);
    grad = Vec2(gf.dot(d.du), gf.dot(d.dv));
    return v;
  };
  UvCurve curve(surface, eq);
  if (!curve.project(x))
    throw NotConverged("surface/implicit initial point: Newton did not converge");
  return wrapUv(surface, x.head<2>());
}

Vec3 implicitInitialPoint(const ImplicitSurface& f, const ImplicitSurface& g, const Vec3& start,
                          const TraceOptions& options) {
  if (!start.allFinite()) throw InvalidInput("initial point: the start has NaN coordinates");
  auto onF = [&f](VecX& x) {
    return newtonProject(
        [&f](const VecX& y, VecX& F, MatX& J) {
          Vec3 gf;
          F.resize(1);
          F[0] = f.evaluate(y.head<3>(), gf);
          J = gf.transpose();
        },
        x, 1e-14);
  };
  VecX x0 = start;
  if (!onF(x0))
    throw NotConverged("implicit initial point: could not reach the first surface from the start");
  // phi = g on f = 0, grad = the part of grad g tangent to f.
  auto phi = [&](const VecX& x, VecX& grad) {
    Vec3 gf, gg;
    f.evaluate(x.head<3>(), gf);
    const double v = g.evaluate(x.head<3>(), gg);
    const Vec3 n = gf.normalized();
    grad = gg - gg.dot(n) * n;
    return v;
  };
  const double size = std::max(f.scale(), g.scale());
  PotentialFlow flow(
      3, phi, [](const VecX& x) { return Vec3(x.head<3>()); }, size, 1e-4 * size, 1e3 * size);
  flow.projectFn = onF;
  VecX x = runFlow(flow, x0, options, "implicit/implicit initial point");
  SpaceCurve curve(std::shared_ptr<const ImplicitSurface>(&f, [](const ImplicitSurface*) {}),
                   std::shared_ptr<const ImplicitSurface>(&g, [](const ImplicitSurface*) {}), size);
  if (!curve.project(x))
    throw NotConverged("implicit/implicit initial point: Newton did not converge");
  return x.head<3>();
}

}  // namespace tracer
