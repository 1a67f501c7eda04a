#include "tracer/trace/geodesic.h"

#include <cmath>

#include "tracer/core/error.h"
#include "tracer/trace/constrained_curve.h"
#include "tracer/trace/tangent_uv.h"

namespace tracer {

bool GeodesicCurve::velocity(const VecX& x, VecX& v) const {
  const SurfaceD2 d = surface_.d2(x.head<2>());
  const double p = x[2], q = x[3];
  const Vec3 a = d.duu * p * p + 2 * d.duv * p * q + d.dvv * q * q;
  const Vec2 acc = -tangentialUv(d, a);  // -Gamma^k_ij x'^i x'^j
  v.resize(4);
  v << p, q, acc;
  return v.allFinite();
}

bool GeodesicCurve::project(VecX& x) const {
  const SurfaceD1 d = surface_.d1(x.head<2>());
  const double speed = tangent3(d, x.tail<2>()).norm();
  if (!(speed > 0) || !std::isfinite(speed)) return false;
  x.tail<2>() /= speed;
  return true;
}

void GeodesicCurve::wrap(VecX& x) const {
  // Over a pole the v-like coordinate is reflected: so is its rate.
  for (int dir = 0; dir < 2; ++dir) {
    const ParamBox& b = surface_.box();
    if ((surface_.pole(dir, 0) && x[dir] < b.lower(dir)) ||
        (surface_.pole(dir, 1) && x[dir] > b.upper(dir)))
      x[2 + dir] = -x[2 + dir];
  }
  x.head<2>() = wrapUv(surface_, x.head<2>());
}

std::vector<DomainBound> GeodesicCurve::bounds() const {
  std::vector<DomainBound> b;
  appendSurfaceBounds(surface_, 0, b);
  return b;
}

TracedCurve geodesic(const Surface& surface, const Vec2& uv, const Vec3& direction, double length,
                     const TraceOptions& options) {
  if (!uv.allFinite() || !direction.allFinite()) throw InvalidInput("geodesic: NaN input");
  if (!(length > 0)) throw InvalidInput("geodesic: the length must be > 0");
  const SurfaceD1 d = surface.d1(uv);
  const Vec2 t = tangentialUv(d, direction);
  const double speed = tangent3(d, t).norm();
  if (!(speed > 1e-9 * direction.norm()) || !t.allFinite())
    throw DegenerateGeometry(
        "geodesic: the direction is parallel to the surface normal at the start");
  GeodesicCurve curve(surface);
  VecX x0(4);
  x0 << uv, t / speed;
  TraceOptions o = options;
  o.maxLength = std::min(length, options.maxLength);
  return toTracedCurve(curve, integrate(curve, x0, 1, o, false));
}

}  // namespace tracer
