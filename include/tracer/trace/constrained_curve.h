// Curves defined by equations: F(x) = 0, m = dim - 1 equations in a state space of dimension
// dim, so that the tangent is the null vector of the m x dim Jacobian J. It is taken as the
// vector of signed maximal minors (the generalised cross product: perp(grad g) in 2D,
// grad f x grad g in 3D), which is smooth and keeps its orientation along a regular curve.
//
// Three kinds cover every curve of the paper that is a zero set:
// - UvCurve: g(u, v) = 0 on a parametric surface (plane sections, silhouettes, parametric /
//   implicit intersections);
// - SpaceCurve: f(x) = g(x) = 0 in R^3 (the same for implicit surfaces, implicit/implicit);
// - PairCurve: S1(u1, v1) = S2(u2, v2), three equations in R^4 (parametric/parametric).
// Newton projection (minimum-norm steps) keeps the traced points on F = 0.
#pragma once

#include <cmath>
#include <functional>

#include "tracer/geometry/surface.h"
#include "tracer/trace/implicit_surface.h"
#include "tracer/trace/integrator.h"
#include "tracer/trace/tangent_uv.h"

namespace tracer {

// F(x) into F (m) and its Jacobian into J (m x n).
using Equations = std::function<void(const VecX& x, VecX& F, MatX& J)>;

// Newton onto F = 0 with minimum-norm steps, keeping coordinate `fixed` (if >= 0) unchanged.
// Stops when a step is below tol; returns false if that does not happen in 30 iterations or
// the Jacobian is singular. `wrap`, if given, brings every iterate back into the domain's
// chart (periodic directions, and across a pole, where the coordinates reflect and the
// Jacobian of the unwrapped point would have the wrong sign).
bool newtonProject(const Equations& eq, VecX& x, double tol, int fixed = -1,
                   const std::function<void(VecX&)>& wrap = nullptr);

// The generalised cross product of the rows of J (m x (m+1)), m = 1, 2, 3.
VecX nullVector(const MatX& J);

class ConstrainedCurve : public OdeCurve {
 public:
  virtual void equations(const VecX& x, VecX& F, MatX& J) const = 0;
  // 3 x dim Jacobian of point(x), for the arc length on the surface.
  virtual MatX pointJacobian(const VecX& x) const = 0;

  bool velocity(const VecX& x, VecX& v) const override;
  bool project(VecX& x) const override;
  void projectOnBound(VecX& x, const DomainBound& b) const override;
  bool projectOnPlane(VecX& x, const Vec3& origin, const Vec3& normal) const override;
  double regularity(const VecX& x) const override;
  // Arc length in the state space (the uv plane) instead of on the surface.
  void setStateArcLength(bool on) { stateArc_ = on; }
  bool arcLength() const override { return !stateArc_; }
  // |F(x)|, for start checks.
  double residual(const VecX& x) const override;

 private:
  bool stateArc_ = false;
};

// g(u, v) = 0 on a surface. The function gets the surface's derivatives at (u, v) (second
// derivatives only when needsD2) and returns g, writing (g_u, g_v).
struct UvEquation {
  std::function<double(const SurfaceD2& d, Vec2& grad)> g;
  bool needsD2 = false;
};

class UvCurve : public ConstrainedCurve {
 public:
  UvCurve(const Surface& surface, UvEquation eq) : surface_(surface), eq_(std::move(eq)) {}
  int dim() const override { return 2; }
  void equations(const VecX& x, VecX& F, MatX& J) const override;
  MatX pointJacobian(const VecX& x) const override;
  Vec3 point(const VecX& x) const override { return surface_.point(x.head<2>()); }
  void wrap(VecX& x) const override { x.head<2>() = wrapUv(surface_, x.head<2>()); }
  int uvCount() const override { return 1; }
  std::vector<DomainBound> bounds() const override;
  double size() const override { return surface_.size(); }
  double stepScale() const override {
    return arcLength() ? size() : std::hypot(surface_.box().extent(0), surface_.box().extent(1));
  }
  double g(const Vec2& s, Vec2* grad = nullptr) const;
  const Surface& surface() const { return surface_; }

 private:
  const Surface& surface_;
  UvEquation eq_;
};

// f(x) = 0 and g(x) = 0 in R^3, each as an implicit surface, inside an optional box.
class SpaceCurve : public ConstrainedCurve {
 public:
  SpaceCurve(ImplicitPtr f, ImplicitPtr g, double size) : f_(f), g_(g), size_(size) {}
  void setBox(const Vec3& lo, const Vec3& hi) {
    lo_ = lo;
    hi_ = hi;
    boxed_ = true;
  }
  int dim() const override { return 3; }
  void equations(const VecX& x, VecX& F, MatX& J) const override;
  MatX pointJacobian(const VecX& /*x*/) const override { return MatX::Identity(3, 3); }
  Vec3 point(const VecX& x) const override { return x.head<3>(); }
  std::vector<DomainBound> bounds() const override;
  double size() const override { return size_; }

 private:
  ImplicitPtr f_, g_;
  double size_;
  bool boxed_ = false;
  Vec3 lo_, hi_;
};

// S1(u1, v1) - S2(u2, v2) = 0 in R^4 (x = u1, v1, u2, v2). Points are S1's.
class PairCurve : public ConstrainedCurve {
 public:
  PairCurve(const Surface& a, const Surface& b) : a_(a), b_(b) {}
  int dim() const override { return 4; }
  void equations(const VecX& x, VecX& F, MatX& J) const override;
  MatX pointJacobian(const VecX& x) const override;
  Vec3 point(const VecX& x) const override { return a_.point(x.head<2>()); }
  void wrap(VecX& x) const override;
  int uvCount() const override { return 2; }
  Vec2 uv(const VecX& x, int which) const override { return x.segment<2>(2 * which); }
  std::vector<DomainBound> bounds() const override;
  double size() const override { return std::max(a_.size(), b_.size()); }

 private:
  const Surface& a_;
  const Surface& b_;
};

// Bounds of a surface's box in its non-periodic directions, for coordinates offset, offset+1.
void appendSurfaceBounds(const Surface& s, int offset, std::vector<DomainBound>& out);
// Bounds of a 3D box for coordinates 0..2.
void appendBoxBounds(const Vec3& lo, const Vec3& hi, std::vector<DomainBound>& out);

// An ODE curve whose state starts with (u, v) on one surface: point, wrap, bounds and size
// come from the surface.
class SurfaceOdeCurve : public OdeCurve {
 public:
  explicit SurfaceOdeCurve(const Surface& s) : s_(s) {}
  Vec3 point(const VecX& x) const override { return s_.point(x.head<2>()); }
  void wrap(VecX& x) const override { x.head<2>() = wrapUv(s_, x.head<2>()); }
  int uvCount() const override { return 1; }
  std::vector<DomainBound> bounds() const override {
    std::vector<DomainBound> b;
    appendSurfaceBounds(s_, 0, b);
    return b;
  }
  double size() const override { return s_.size(); }

 protected:
  const Surface& s_;
};

// Seeds of g = 0 on a grid x grid sampling of the surface's box: the linear root estimate on
// every grid edge where g changes sign (not yet projected).
std::vector<VecX> uvSeeds(const UvCurve& curve, int grid);
// Seeds of f = g = 0 in a box: Gauss-Newton from the centre of every grid cell where both f
// and g change sign among the corners (projected).
std::vector<VecX> spaceSeeds(const SpaceCurve& curve, const Vec3& lo, const Vec3& hi, int grid);

// Traces every component through the seeds: a seed that lies near an already traced curve
// (within `near`, about a grid cell, in 3D) is skipped; the others are projected and traced.
// One curve per component found. Limits: a component that crosses no grid edge (smaller than a
// cell) is missed, and one that runs within `near` of another along its whole length is taken
// for it; raise TraceOptions::grid for such cases.
std::vector<TracedCurve> traceComponents(const ConstrainedCurve& curve,
                                         const std::vector<VecX>& seeds, double near,
                                         const TraceOptions& options);

// The box where curves of implicit surfaces are traced: options' box if set, else the
// surfaces' bounds (the intersection of those that have any), grown by 5% so that curves do not
// stop where a bounded surface touches its box. Throws InvalidInput ("`what`: ... unbounded")
// when neither gives one.
void implicitBox(const std::vector<const ImplicitSurface*>& surfaces, const TraceOptions& options,
                 const std::string& what, Vec3& lo, Vec3& hi);
// Throws InvalidInput if p is not on f = 0 within 1e-6 of `size` (first-order distance
// |f| / |grad f|): "`what`: the start point is off the surface (distance d)".
void checkOnSurface(const ImplicitSurface& f, const Vec3& p, double size, const std::string& what);

// Projects a user start onto the curve; throws InvalidInput naming the problem ("off the
// surface", "not on the plane", ...: `what`) when it moves more than 1e-6 of the size.
VecX projectStart(const ConstrainedCurve& curve, const VecX& start, const std::string& what);

}  // namespace tracer
