// Implicit surfaces f(x) = 0 with exact value, gradient and Hessian: FreeCAD's analytic faces
// (plane, sphere, cylinder, cone, torus) and any user function.
//
// Conventions: x is a point of R^3. Each f is scaled so that |grad f| is about 1 on the
// surface (a signed distance for the plane, sphere and cylinder), which keeps tolerances
// meaningful in length units.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <string>

#include "tracer/core/types.h"

namespace tracer {

using Mat3 = Eigen::Matrix3d;

class ImplicitSurface {
 public:
  virtual ~ImplicitSurface() = default;
  // f(x), and grad f(x) into `grad`.
  virtual double evaluate(const Vec3& x, Vec3& grad) const = 0;
  double value(const Vec3& x) const {
    Vec3 g;
    return evaluate(x, g);
  }
  // Hessian of f. The default takes central differences of the gradient (for user functions,
  // which give no Hessian); the primitives override it with the exact one.
  virtual Mat3 hessian(const Vec3& x) const;
  // A box that holds the whole surface; false when the surface is unbounded.
  virtual bool bounds(Vec3& lo, Vec3& hi) const {
    (void)lo;
    (void)hi;
    return false;
  }
  // A length scale (radius, size of the bounds); 1 when unknown.
  virtual double scale() const { return 1; }
  virtual std::string describe() const = 0;
};

using ImplicitPtr = std::shared_ptr<const ImplicitSurface>;

// (x - origin) . n / |n|. Throws InvalidInput for a zero normal.
ImplicitPtr makeImplicitPlane(const Vec3& origin, const Vec3& normal);
// (|x - c|^2 - r^2) / (2 r). Throws InvalidInput for r <= 0.
ImplicitPtr makeImplicitSphere(const Vec3& centre, double radius);
// (|w|^2 - (w.a)^2 - r^2) / (2 r), w = x - origin, a the unit axis.
ImplicitPtr makeImplicitCylinder(const Vec3& origin, const Vec3& axis, double radius);
// (|w_perp|^2 cos^2 - (w.a)^2 sin^2) / 2, w = x - apex, half angle in (0, pi/2): both nappes
// (f is smooth through the apex, but the surface is singular there).
ImplicitPtr makeImplicitCone(const Vec3& apex, const Vec3& axis, double halfAngle);
// ((|w|^2 + R^2 - r^2)^2 - 4 R^2 |w_perp|^2) / (8 R^2 r), w = x - centre: the quartic torus,
// R > r > 0 (a ring torus).
ImplicitPtr makeImplicitTorus(const Vec3& centre, const Vec3& axis, double major, double minor);
// A user function: fn(x, grad) returns f(x) and writes grad f(x). `scale` is a length scale
// for tolerances; `lo`, `hi` an optional bounding box (ignored when lo > hi).
using ImplicitFunction = std::function<double(const Vec3& x, Vec3& grad)>;
ImplicitPtr makeImplicitFunction(ImplicitFunction fn, double scale = 1,
                                 const Vec3& lo = Vec3::Constant(1),
                                 const Vec3& hi = Vec3::Constant(-1));

}  // namespace tracer
