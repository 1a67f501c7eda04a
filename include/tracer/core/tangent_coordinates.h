// Coordinates of a vector in a (tangent) plane basis, by the 2x2 normal equations.
#pragma once

#include "tracer/core/types.h"

namespace tracer {

// Least-squares (a, b) with a e0 + b e1 ~ w. Returns false when e0 and e1 are (nearly)
// dependent, as at a singular point of a parametrisation.
inline bool tangentCoordinates(const Vec3& e0, const Vec3& e1, const Vec3& w, Vec2& ab) {
  const double g00 = e0.dot(e0), g01 = e0.dot(e1), g11 = e1.dot(e1);
  const double det = g00 * g11 - g01 * g01;
  if (!(det > 1e-24 * g00 * g11) || !(det > 0)) return false;
  const double r0 = e0.dot(w), r1 = e1.dot(w);
  ab = Vec2((g11 * r0 - g01 * r1) / det, (g00 * r1 - g01 * r0) / det);
  return true;
}

}  // namespace tracer
