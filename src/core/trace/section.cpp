#include "tracer/trace/section.h"

#include <cmath>

#include "tracer/core/error.h"
#include "tracer/trace/constrained_curve.h"

namespace tracer {
namespace {

Vec3 unitNormal(const Vec3& point, const Vec3& normal) {
  if (!point.allFinite())
    throw InvalidInput("plane section: the plane's point has NaN coordinates");
  const double n = normal.norm();
  if (!std::isfinite(n) || n == 0)
    throw InvalidInput("plane section: the plane normal is zero or NaN");
  return normal / n;
}

// The plane is tangent where its normal is parallel to the surface normal m.
void checkNotTangent(const Vec3& n, const Vec3& m) {
  if (n.cross(m).norm() <= 1e-9 * m.norm())
    throw DegenerateGeometry("plane section: the plane is tangent to the surface at the start");
}

void checkRegularStart(const ConstrainedCurve& curve, const VecX& x) {
  VecX v(curve.dim());
  if (!curve.velocity(x, v))
    throw DegenerateGeometry("plane section: the plane is tangent to the surface at the start");
}

}  // namespace

std::vector<TracedCurve> planeSection(const Surface& surface, const Vec3& point, const Vec3& normal,
                                      const SectionOptions& options, std::optional<Vec2> startUv) {
  const Vec3 n = unitNormal(point, normal);
  UvEquation eq;
  eq.g = [point, n](const SurfaceD2& d, Vec2& grad) {
    grad = Vec2(d.du.dot(n), d.dv.dot(n));
    return (d.p - point).dot(n);
  };
  UvCurve curve(surface, eq);
  curve.setStateArcLength(options.uvArcLength);
  if (startUv) {
    if (!startUv->allFinite()) throw InvalidInput("plane section: the start has NaN parameters");
    checkNotTangent(n, surface.d1(*startUv).normal());
    const VecX x = projectStart(curve, *startUv, "plane section (the start must be on the plane)");
    checkRegularStart(curve, x);
    return {traceCurve(curve, x, options.trace)};
  }
  const int grid = options.trace.grid;
  return traceComponents(curve, uvSeeds(curve, grid), surface.size() / grid, options.trace);
}

std::vector<TracedCurve> planeSection(const ImplicitPtr& surface, const Vec3& point,
                                      const Vec3& normal, const SectionOptions& options,
                                      std::optional<Vec3> start) {
  if (!surface) throw InvalidInput("plane section: null implicit surface");
  const Vec3 n = unitNormal(point, normal);
  const ImplicitPtr plane = makeImplicitPlane(point, n);
  Vec3 lo, hi;
  implicitBox({surface.get()}, options.trace, "plane section", lo, hi);
  SpaceCurve curve(surface, plane, (hi - lo).norm());
  curve.setBox(lo, hi);
  if (start) {
    checkOnSurface(*surface, *start, curve.size(), "plane section");
    Vec3 m;
    surface->evaluate(*start, m);
    checkNotTangent(n, m);
    const VecX x = projectStart(curve, *start, "plane section (the start must be on the plane)");
    checkRegularStart(curve, x);
    return {traceCurve(curve, x, options.trace)};
  }
  const int grid = options.trace.grid;
  return traceComponents(curve, spaceSeeds(curve, lo, hi, grid), curve.size() / grid,
                         options.trace);
}

}  // namespace tracer
