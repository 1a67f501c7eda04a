// Surface-surface intersection curves traced by ODE, in every representation pairing:
// - implicit/implicit: f = g = 0, tangent grad f x grad g;
// - parametric/implicit: g(u, v) = f(S(u, v)) = 0, (S_u . grad f) u' + (S_v . grad f) v' = 0;
// - parametric/parametric: S1(u1, v1) = S2(u2, v2) in R^4, whose tangent is the null vector of
//   [S1_u S1_v -S2_u -S2_v] (equivalent to the paper's (S1_u1 . N2) u1' + (S1_v1 . N2) v1' = 0,
//   (S2_u2 . N1) u2' + (S2_v2 . N1) v2' = 0 with the first fundamental forms).
// Initial points come from gradient flows (initial_points.h) from the user's start, or from
// grid seeds for every component.
#pragma once

#include <optional>

#include "tracer/geometry/surface.h"
#include "tracer/trace/implicit_surface.h"
#include "tracer/trace/traced_curve.h"

namespace tracer {

// The start of a trace: a 3D point near the curve (flowed onto it first), or surface
// parameters (uv of the parametric surface; for two parametric surfaces uv of the first and
// uvB of the second, uvB found by closest point when unset).
struct IntersectionStart {
  std::optional<Vec3> point;
  std::optional<Vec2> uv, uvB;
};

// Every component (or the one through `start`). The curves' points lie on both surfaces.
// Throws NotConverged when the start does not flow onto the intersection (no solution near
// it), InvalidInput for an unbounded implicit/implicit pair without a box.
std::vector<TracedCurve> intersect(const ImplicitPtr& a, const ImplicitPtr& b,
                                   const TraceOptions& options = {},
                                   const std::optional<IntersectionStart>& start = {});
std::vector<TracedCurve> intersect(const Surface& a, const ImplicitPtr& b,
                                   const TraceOptions& options = {},
                                   const std::optional<IntersectionStart>& start = {});
std::vector<TracedCurve> intersect(const Surface& a, const Surface& b,
                                   const TraceOptions& options = {},
                                   const std::optional<IntersectionStart>& start = {});

}  // namespace tracer
