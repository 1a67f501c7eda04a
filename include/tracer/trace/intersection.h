// Surface-surface intersection curves traced by ODE, in every representation pairing:
// - implicit/implicit: f = g = 0, tangent grad f x grad g;
// - parametric/implicit: g(u, v) = f(S(u, v)) = 0, (S_u . grad f) u' + (S_v . grad f) v' = 0;
// - parametric/parametric: S1(u1, v1) = S2(u2, v2) in R^4, whose tangent is the null vector of
//   [S1_u S1_v -S2_u -S2_v] (equivalent to the paper's (S1_u1 . N2) u1' + (S1_v1 . N2) v1' = 0,
//   (S2_u2 . N1) u2' + (S2_v2 . N1) v2' = 0 with the first fundamental forms).
// Initial points come from gradient flows (initial_points.h) from the user's start; for every
// component of two parametric surfaces, from the subdivision solver (intersection_seeds.h:
// boundary and seam crossings, critical points of A's parameters along the curves; and the
// curves through tangent contacts, contact_points.h) and a grid; other pairings from a grid.
#pragma once

#include <optional>

#include "tracer/geometry/surface.h"
#include "tracer/trace/contact_points.h"
#include "tracer/trace/implicit_surface.h"
#include "tracer/trace/intersection_seeds.h"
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

// The whole static intersection of two faces: every curve, and the isolated contact points
// (where the faces touch without crossing; contact_points.h), none of which lies on a curve.
// contacts.overBudget > 0 says that it is incomplete: the faces touch along a curve or over an
// area somewhere (a torus lying on a plane, coplanar faces), which is not reported.
struct StaticIntersection {
  std::vector<TracedCurve> curves;
  std::vector<ContactPoint> points;
  ContactStats contacts;  // the contact search's work
  SeedStats seeds;        // the seed search's work
};
// A seed is traced unless it lies on a curve already traced (within 5% of the nearest chord,
// far below the distance between two components unless they nearly touch), or within 1e-6 of
// the size of a pole (the curve through it has other seeds). Curves of no length (a seed on a
// corner where a curve only grazes the face) are dropped.
StaticIntersection intersectFaces(const Surface& a, const Surface& b, const TraceOptions& options = {},
                                  const ContactOptions& contacts = {});

}  // namespace tracer
