#include "tracer/trace/parallel.h"

#include <cmath>

#include "tracer/core/error.h"
#include "tracer/trace/constrained_curve.h"
#include "tracer/trace/geodesic.h"
#include "tracer/trace/tangent_uv.h"

namespace tracer {
namespace {

// The end of an arc of length L from uv, leaving along the surface tangent `dir`: a geodesic,
// or the normal section whose plane holds dir and the surface normal. False if the arc left the
// face (or stopped otherwise) before L.
bool arcEnd(const Surface& surface, const Vec2& uv, const Vec3& dir, double length,
            const DistanceOptions& options, Vec3& point, Vec2& endUv) {
  TraceOptions o = options.trace;
  o.maxLength = length;
  o.bothDirections = false;
  TracedCurve c;
  if (options.method == DistanceMethod::Geodesic) {
    c = geodesic(surface, uv, dir, length, o);
  } else {
    const SurfaceD1 d = surface.d1(uv);
    const Vec3 n = d.normal().normalized();
    const Vec3 planeNormal = n.cross(dir).normalized();
    const Vec3 origin = d.p;
    UvEquation eq;
    eq.g = [origin, planeNormal](const SurfaceD2& e, Vec2& grad) {
      grad = Vec2(e.du.dot(planeNormal), e.dv.dot(planeNormal));
      return (e.p - origin).dot(planeNormal);
    };
    UvCurve curve(surface, eq);
    VecX x0 = uv, v(2);
    if (!curve.velocity(x0, v))
      throw DegenerateGeometry(
          "normal section: singular at the base point (degenerate surface there)");
    // Leave along dir: orient the section's tangent.
    const double sign = tangent3(d, v).dot(dir) >= 0 ? 1 : -1;
    c = toTracedCurve(curve, integrate(curve, x0, sign, o, false));
  }
  if (c.stop != StopReason::Length) return false;
  point = c.points.back();
  endUv = c.uv.back();
  return true;
}

}  // namespace

TracedCurve parallelCurve(const Surface& surface, const std::vector<Vec2>& baseUv, double distance,
                          const DistanceOptions& options) {
  if (baseUv.size() < 2)
    throw InvalidInput("parallel curve: the base curve needs at least 2 points");
  if (!(std::abs(distance) > 0) || !std::isfinite(distance))
    throw InvalidInput("parallel curve: the distance must be finite and non-zero");
  std::vector<Vec3> base;
  for (const Vec2& uv : baseUv) {
    if (!uv.allFinite()) throw InvalidInput("parallel curve: the base curve has NaN parameters");
    base.push_back(surface.point(uv));
  }
  const size_t n = base.size();
  const bool closed = (base.front() - base.back()).norm() <= 1e-9 * surface.size();
  TracedCurve result;
  result.stop = result.startStop = StopReason::Length;
  for (size_t i = 0; i < n; ++i) {
    // C0's tangent by central differences of its points (exact for evenly spaced points of a
    // circle), second-order one-sided differences at open ends.
    Vec3 t;
    if (closed || (i > 0 && i + 1 < n)) {
      const size_t prev = i > 0 ? i - 1 : n - 2;
      const size_t next = i + 1 < n ? i + 1 : 1;
      t = (base[next] - base[prev]).normalized();
    } else if (n == 2) {
      t = (base[1] - base[0]).normalized();
    } else if (i == 0) {
      t = (4 * base[1] - 3 * base[0] - base[2]).normalized();
    } else {
      t = (3 * base[n - 1] - 4 * base[n - 2] + base[n - 3]).normalized();
    }
    const SurfaceD1 d = surface.d1(baseUv[i]);
    const Vec3 nrm = d.normal().normalized();
    Vec3 dir = nrm.cross(t);
    if (distance < 0) dir = -dir;
    Vec3 p;
    Vec2 uv;
    if (!arcEnd(surface, baseUv[i], dir, std::abs(distance), options, p, uv)) {
      result.stop = StopReason::Boundary;  // this arc left the face before the distance
      continue;
    }
    result.points.push_back(p);
    result.uv.push_back(uv);
  }
  for (size_t i = 1; i < result.points.size(); ++i)
    result.length += (result.points[i] - result.points[i - 1]).norm();
  result.closed = closed && result.points.size() == n;
  return result;
}

TracedCurve isoDistanceCurve(const Surface& surface, const Vec2& poleUv, double distance,
                             const DistanceOptions& options) {
  if (!poleUv.allFinite()) throw InvalidInput("iso-distance curve: the pole has NaN parameters");
  if (!(distance > 0) || !std::isfinite(distance))
    throw InvalidInput("iso-distance curve: the distance must be > 0");
  if (options.samples < 3) throw InvalidInput("iso-distance curve: at least 3 samples");
  const SurfaceD1 d = surface.d1(poleUv);
  const Vec3 n = d.normal();
  if (!(n.norm() > 1e-12 * d.du.norm() * d.dv.norm()) || !(n.norm() > 0))
    throw DegenerateGeometry(
        "iso-distance curve: the surface is singular at the pole (normal vanishes)");
  // The rotating directions of the paper's plane family, from S_u in the tangent plane.
  const Vec3 e1 = d.du.normalized(), e2 = n.normalized().cross(e1);
  TracedCurve result;
  result.stop = result.startStop = StopReason::Closed;
  for (int k = 0; k < options.samples; ++k) {
    const double a = 2 * M_PI * k / options.samples;
    Vec3 p;
    Vec2 uv;
    if (!arcEnd(surface, poleUv, std::cos(a) * e1 + std::sin(a) * e2, distance, options, p, uv)) {
      result.stop = StopReason::Boundary;
      continue;
    }
    result.points.push_back(p);
    result.uv.push_back(uv);
  }
  result.closed = result.stop == StopReason::Closed && !result.points.empty();
  if (result.closed) {
    result.points.push_back(result.points.front());
    result.uv.push_back(result.uv.front());
  }
  for (size_t i = 1; i < result.points.size(); ++i)
    result.length += (result.points[i] - result.points[i - 1]).norm();
  return result;
}

}  // namespace tracer
