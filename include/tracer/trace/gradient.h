// Gradient curves on a surface of a constant vector field D (steepest descent of the height
// -D . x, water-drop paths): the field projected on the tangent plane,
// T = (N . N) D - (N . D) N, in uv from the first fundamental form
// [E F; F G] (u', v') = (S_u . D, S_v . D), at unit 3D speed.
// Closest point to Q: the gradient flow of |S - Q|^2, finished by Newton on
// (S - Q) . S_u = (S - Q) . S_v = 0.
#pragma once

#include <optional>

#include "tracer/geometry/surface.h"
#include "tracer/trace/traced_curve.h"

namespace tracer {

// The curve from startUv along the tangential part of `direction` until it leaves the face,
// reaches a stationary point (Stationary: the tangential part vanishes, or the flow turns back
// past it) or a stop of options. With options.bothDirections (the default) it is traced
// against the field too, and the downhill part is the end of the curve (points after the
// start); set it false for the downhill path alone.
// Throws InvalidInput for a zero or NaN direction, DegenerateGeometry when the direction is
// parallel to the surface normal at the start.
TracedCurve gradientCurve(const Surface& surface, const Vec3& direction, const Vec2& startUv,
                          const TraceOptions& options = {});

struct ClosestPoint {
  Vec3 point;
  Vec2 uv;
  double distance = 0;
  bool onBoundary = false;  // the minimum is on the face's boundary (constrained there)
};

struct ClosestPointOptions {
  int grid = 16;          // samples per direction for the start when none is given
  double flowTol = 1e-5;  // tolerance of the flow (Newton finishes)
  double tol = 1e-14;     // Newton step tolerance, relative to the surface size
};

// The point of the face nearest to q, from startUv or the nearest grid sample. Throws
// InvalidInput for NaN, NotConverged when Newton fails.
ClosestPoint closestPoint(const Surface& surface, const Vec3& q,
                          std::optional<Vec2> startUv = std::nullopt,
                          const ClosestPointOptions& options = {});

}  // namespace tracer
