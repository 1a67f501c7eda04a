// Curves at a distance on a surface.
// Parallel curves of a base curve C0 (given by uv points): from each point of C0 a normal
// section (plane through the point with normal = C0's tangent) or a geodesic orthogonal to
// C0 is traced for the length L; its end points form the parallel curve. L > 0 goes to the
// side N x T (left of the curve seen from the normal side).
// Polar iso-distance curves (geodesic circles): the end points of arcs of length L from a pole
// in every direction, along normal sections through the pole (the paper's rotating planes,
// eq. 6.2-6.3) or along geodesics.
#pragma once

#include "tracer/geometry/surface.h"
#include "tracer/trace/traced_curve.h"

namespace tracer {

enum class DistanceMethod { Geodesic, NormalSection };

struct DistanceOptions {
  TraceOptions trace;
  DistanceMethod method = DistanceMethod::Geodesic;
  int samples = 64;  // iso-distance curves: number of directions around the pole
};

// One curve, a point per point of the base curve (fewer where an arc left the face before L;
// stop is then Boundary). Throws InvalidInput for fewer than 2 base points, or L = 0.
TracedCurve parallelCurve(const Surface& surface, const std::vector<Vec2>& baseUv, double distance,
                          const DistanceOptions& options = {});

// The closed curve of points at distance L from the pole (open, stop Boundary, if arcs leave
// the face). Throws InvalidInput for L <= 0, DegenerateGeometry at a singular pole.
TracedCurve isoDistanceCurve(const Surface& surface, const Vec2& poleUv, double distance,
                             const DistanceOptions& options = {});

}  // namespace tracer
