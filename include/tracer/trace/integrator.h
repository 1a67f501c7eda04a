// The integrator under every curve: Dormand-Prince 4(5) from Boost.Odeint (controlled steps,
// dense output) with event location on the dense output, projection back onto the curve's
// constraint after each step, periodic wrap, and a jump across simple singular points.
//
// Written by hand (odeint has none of it): the events (toms748 on the dense output between the
// two steps where a stopping function changes sign), the projection and the node jump.
//
// Limits: the jump assumes a simple node (the regularity falls linearly, two branches cross
// transversally); a tangency of higher order, or a branch that ends at a cusp, stops the curve
// as Singular or leaves it at the node. The polyline across a jump is made of projected
// points, so its length there is a chord length (about 1e-6 relative over a sphere's poles).
// Events are not looked for inside a jump. Closing is tested against the plane through the
// start normal to the start tangent, within TraceOptions::closeTol.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "tracer/trace/traced_curve.h"

namespace tracer {

using VecX = Eigen::VectorXd;
using MatX = Eigen::MatrixXd;

// A bound of the domain: side * (x[coord] - value) >= 0 inside (side = +1 for a lower bound,
// -1 for an upper one).
struct DomainBound {
  int coord;
  double value;
  int side;
};

// An ODE curve x'(s) = V(x) in a state space of dimension dim() (2: uv; 3: xyz; 4: two uv
// pairs or a uv point with its velocity).
class OdeCurve {
 public:
  virtual ~OdeCurve() = default;
  virtual int dim() const = 0;
  // V(x) into v (resized by the caller). False where V is undefined (singular point).
  virtual bool velocity(const VecX& x, VecX& v) const = 0;
  // Back onto the constraint after a step. False if that failed (the curve stops: Singular).
  virtual bool project(VecX& x) const {
    (void)x;
    return true;
  }
  // |F(x)| for curves with defining equations (0 for the others).
  virtual double residual(const VecX& x) const {
    (void)x;
    return 0;
  }
  // Onto bound b exactly (x[b.coord] = b.value) and onto the constraint.
  virtual void projectOnBound(VecX& x, const DomainBound& b) const { x[b.coord] = b.value; }
  // Onto the constraint with point(x) on the plane through `origin` normal to `normal` (the
  // jump across a singular point lands so: there the parameters of one surface are
  // ill-determined, and an unconstrained projection can fall onto the singular point itself).
  virtual bool projectOnPlane(VecX& x, const Vec3& origin, const Vec3& normal) const {
    (void)origin;
    (void)normal;
    return project(x);
  }
  // Periodic coordinates into their period.
  virtual void wrap(VecX& x) const { (void)x; }
  // The 3D point of a state.
  virtual Vec3 point(const VecX& x) const = 0;
  // Surface parameters of a state: surface 0 (uv) and, for pairs, 1 (uvB).
  virtual int uvCount() const { return 0; }
  virtual Vec2 uv(const VecX& x, int which) const {
    (void)which;
    return x.head<2>();
  }
  virtual std::vector<DomainBound> bounds() const { return {}; }
  // Curve-specific stops: the curve stops where stopValue(k, x) becomes <= 0, for the reason
  // stopReason(k) (the helix discriminant, the gradient of a flow vanishing).
  virtual int stopCount() const { return 0; }
  virtual double stopValue(int k, const VecX& x) const {
    (void)k;
    (void)x;
    return 1;
  }
  virtual StopReason stopReason(int k) const {
    (void)k;
    return StopReason::Event;
  }
  // True for flows towards a stationary point (gradient curves): where the velocity turns back
  // (V(x) . V(step start) changes sign) the curve passed the point and stops there (Stationary).
  virtual bool stopsOnReversal() const { return false; }
  // A regularity measure that goes to 0 linearly at a simple singular point (a node, where
  // two branches cross); infinity when the curve has none. The integrator jumps across nodes.
  virtual double regularity(const VecX& x) const {
    (void)x;
    return std::numeric_limits<double>::infinity();
  }
  // Length scale (for tolerances and the default largest step).
  virtual double size() const = 0;
  // Scale of the independent variable, for the default largest and first steps: size() for
  // 3D arc length, the uv box for arc length in the uv plane.
  virtual double stepScale() const { return size(); }
  // True if the state space distance is the arc length (velocity of unit 3D speed).
  virtual bool arcLength() const { return true; }
  // False for flows whose length nobody reads (closest points, initial points): their length
  // is then the polyline's, without quadrature.
  virtual bool wantsLength() const { return true; }
};

// States of one integration in order, with the ODE variable and the 3D arc length at each.
struct OdePath {
  std::vector<VecX> states;
  std::vector<double> s, length;
  StopReason stop = StopReason::MaxSteps;
  bool closed = false;
};

// Integrates from x0 along sign * V until a stop (see StopReason). x0 must be on the
// constraint. `detectClosing` turns on the return-to-start test.
OdePath integrate(const OdeCurve& curve, const VecX& x0, double sign, const TraceOptions& options,
                  bool detectClosing = true);

// Integrates both ways from x0 (unless the forward run closes or options.bothDirections is
// off) and converts the states into a TracedCurve.
TracedCurve traceCurve(const OdeCurve& curve, const VecX& x0, const TraceOptions& options,
                       double sign = 1);

// The TracedCurve of a path.
TracedCurve toTracedCurve(const OdeCurve& curve, const OdePath& path);

}  // namespace tracer
