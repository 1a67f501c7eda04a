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

// Surface::wrap, with the pole crossing done first: Surface::wrap (geometry/surface.cpp) drops
// the half-period turn after reflecting across a pole, because its periodic step restarts from
// the unreflected input. Reflecting here leaves it only the periodic step.
inline Vec2 wrapUv(const Surface& s, const Vec2& uv) {
  Vec2 r = uv;
  for (int dir = 0; dir < 2; ++dir) {
    const int other = 1 - dir;
    const double lo = s.box().lower(dir), hi = s.box().upper(dir);
    if (s.pole(dir, 0) && r[dir] < lo) {
      r[dir] = 2 * lo - r[dir];
      r[other] += 0.5 * s.period(other);
    } else if (s.pole(dir, 1) && r[dir] > hi) {
      r[dir] = 2 * hi - r[dir];
      r[other] += 0.5 * s.period(other);
    }
  }
  return s.wrap(r);
}

// The 3D vector of a uv tangent vector.
inline Vec3 tangent3(const SurfaceD1& d, const Vec2& t) { return d.du * t.x() + d.dv * t.y(); }

}  // namespace tracer
