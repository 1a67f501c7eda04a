// Helices on a surface: curves at a constant angle phi to a unit direction D,
// (dC/ds) . D = cos phi with |dC/ds| = 1 in the tangent plane. With D_t the tangential part of
// D, e = D_t / |D_t| and b = N x e: T = a e + sigma sqrt(1 - a^2) b, a = cos phi / |D_t|. The
// discriminant 1 - a^2 is negative where |D_t| < |cos phi|: no helix passes there, and the
// curve stops (NoHelix) on its zero. sigma = +-1 selects one of the two helices.
// Parametric S: (u', v') = G^-1 (S_u . T, S_v . T); implicit f: x' = T with N = grad f / |grad f|,
// projected back onto f = 0.
#pragma once

#include "tracer/geometry/surface.h"
#include "tracer/trace/implicit_surface.h"
#include "tracer/trace/traced_curve.h"

namespace tracer {

struct HelixOptions {
  TraceOptions trace;
  int sign = 1;  // sigma: which of the two helices
};

// Throws InvalidInput for a zero/NaN direction or an angle outside [0, pi], DegenerateGeometry
// when no helix exists at the start (negative discriminant; the message gives it), including a
// direction parallel to the normal there.
TracedCurve helix(const Surface& surface, const Vec2& startUv, const Vec3& direction, double angle,
                  const HelixOptions& options = {});
// The start must be on the surface (InvalidInput otherwise). The curve stays in the box of
// options.trace or the surface's bounds when it has any.
TracedCurve helix(const ImplicitPtr& surface, const Vec3& start, const Vec3& direction,
                  double angle, const HelixOptions& options = {});

}  // namespace tracer
