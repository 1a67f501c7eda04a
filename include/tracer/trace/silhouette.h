// Silhouettes (contour generators). From a viewpoint Q (central view): (S - Q) . (S_u x S_v)
// = 0, a curve g(u, v) = 0 traced like a section; along a direction D (parallel view):
// D . (S_u x S_v) = 0. Implicit f: f = 0 and (x - Q) . grad f = 0, or D . grad f = 0, whose
// gradients need the Hessian of f.
#pragma once

#include <optional>

#include "tracer/geometry/surface.h"
#include "tracer/trace/implicit_surface.h"
#include "tracer/trace/traced_curve.h"

namespace tracer {

// How the surface is viewed: from `eye` (central) or along `direction` (parallel); exactly one
// is set.
struct View {
  std::optional<Vec3> eye;
  std::optional<Vec3> direction;
};

// Every component of the silhouette. Throws InvalidInput unless exactly one of eye and
// direction is given (or for a zero direction). Over a sphere's poles the uv form vanishes
// identically (S_u x S_v = 0): curves through a pole stop there as Singular.
std::vector<TracedCurve> silhouette(const Surface& surface, const View& view,
                                    const TraceOptions& options = {});
// In the box of options (or the surface's bounds), as for implicit sections.
std::vector<TracedCurve> silhouette(const ImplicitPtr& surface, const View& view,
                                    const TraceOptions& options = {});

}  // namespace tracer
