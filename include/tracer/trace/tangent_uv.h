// Tangent vectors of a parametric surface in uv: the first fundamental form solved for the
// parameters of a 3D vector's tangential part.
#pragma once

#include <cmath>

#include "tracer/geometry/surface.h"

namespace tracer {

// (a, b) with [E F; F G] (a, b) = (S_u . w, S_v . w): S_u a + S_v b is the tangential part of
// w. NaN where the first fundamental form is singular (a pole).
inline Vec2 tangentialUv(const SurfaceD1& d, const Vec3& w) {
  const double E = d.du.dot(d.du), F = d.du.dot(d.dv), G = d.dv.dot(d.dv);
  const double det = E * G - F * F;
  if (!(std::abs(det) > 1e-300)) return Vec2(std::nan(""), std::nan(""));
  const double a = d.du.dot(w), b = d.dv.dot(w);
  return Vec2((G * a - F * b) / det, (E * b - F * a) / det);
}

// Surface::wrap: periodic directions into their period, and across a pole (reflected, half a
// period turned, once per reflection).
inline Vec2 wrapUv(const Surface& s, const Vec2& uv) { return s.wrap(uv); }

// The 3D vector of a uv tangent vector.
inline Vec3 tangent3(const SurfaceD1& d, const Vec2& t) { return d.du * t.x() + d.dv * t.y(); }

}  // namespace tracer
