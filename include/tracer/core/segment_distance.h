// Distance from a point to a segment.
#pragma once

#include <algorithm>

#include "tracer/core/types.h"

namespace tracer {

// Distance from q to the segment [a, b] (to a when a == b).
inline double segmentDistance(const Vec3& a, const Vec3& b, const Vec3& q) {
  const Vec3 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double u = len2 > 0 ? std::clamp((q - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + u * ab - q).norm();
}

}  // namespace tracer
