// Initial intersection points by gradient flows (paper §5.3):
// - two parametric surfaces: walk down -grad D^2, D^2 = |S1(u1, v1) - S2(u2, v2)|^2, in R^4
//   until D vanishes (or stalls at a positive minimum: no intersection near the start);
// - a surface point and an implicit g: walk along -+grad g projected on the surface (the sign
//   that decreases |g|) until g changes sign.
// Each flow is integrated by the same Dormand-Prince stepper, then finished by Newton.
#pragma once

#include "tracer/geometry/surface.h"
#include "tracer/trace/implicit_surface.h"
#include "tracer/trace/integrator.h"

namespace tracer {

// (u1, v1, u2, v2) of an intersection point of a and b, flowed from `start`. Throws
// NotConverged if the flow ends at a positive distance ("no intersection near the start").
VecX pairInitialPoint(const Surface& a, const Surface& b, const VecX& start,
                      const TraceOptions& options = {});
// uv on `surface` where g(S(uv)) = 0, flowed from `startUv` along -+ the projected gradient of g.
Vec2 surfaceImplicitInitialPoint(const Surface& surface, const ImplicitSurface& g,
                                 const Vec2& startUv, const TraceOptions& options = {});
// A point on f = 0 and g = 0: first onto f (Newton along grad f), then the flow of -+ grad g
// projected on f's tangent plane.
Vec3 implicitInitialPoint(const ImplicitSurface& f, const ImplicitSurface& g, const Vec3& start,
                          const TraceOptions& options = {});

}  // namespace tracer
