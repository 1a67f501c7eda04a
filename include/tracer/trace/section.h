// Plane sections: the curve of a surface in the plane through P with normal n.
// Parametric S(u, v): g(u, v) = (S - P) . n = 0, so (S_u . n) u' + (S_v . n) v' = 0, with the
// arc length on the surface (first fundamental form) or in the uv plane. Implicit f:
// f = 0 and (x - P) . n = 0, tangent grad f x n.
#pragma once

#include <optional>

#include "tracer/geometry/surface.h"
#include "tracer/trace/implicit_surface.h"
#include "tracer/trace/traced_curve.h"

namespace tracer {

struct SectionOptions {
  TraceOptions trace;
  bool uvArcLength = false;  // parametric only: s is the arc length in the uv plane
};

// Every component of the section (none when the plane misses the surface), or only the one
// through `startUv` when given. Throws InvalidInput for a zero normal or NaN, and for a start
// that is not on the plane (its distance is named); DegenerateGeometry when the plane is
// tangent to the surface at the start.
std::vector<TracedCurve> planeSection(const Surface& surface, const Vec3& point, const Vec3& normal,
                                      const SectionOptions& options = {},
                                      std::optional<Vec2> startUv = std::nullopt);

// The same for an implicit surface, in the box options.trace.boxMin/boxMax or, if that is
// unset, the surface's own bounds (InvalidInput for an unbounded surface without a box).
// A start (3D) must be on the surface and on the plane.
std::vector<TracedCurve> planeSection(const ImplicitPtr& surface, const Vec3& point,
                                      const Vec3& normal, const SectionOptions& options = {},
                                      std::optional<Vec3> start = std::nullopt);

}  // namespace tracer
