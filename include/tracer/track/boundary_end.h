// End points of intersection segments on the boundary of a face (FORMULATION §6): the exact
// end point on a boundary curve, its evolution in time, and which boundary a chord crosses.
//
// On a boundary curve s = c(w) of surface O (the "own" side; H is the other surface) an end
// point solves the 3x3 system
//     F(w, s_H) = X_H(s_H, t) - X_O(c(w), t) = 0,   J = ( -X_O,s c'(w), X_H,0, X_H,1 ),
// so it stays exactly on the boundary. Differentiating F in t gives its velocity
//     J (w', s_H') = -(U_H - U_O),
// which is the tangent of I's boundary curve normalised to unit t-speed (FORMULATION §6 gives
// it, for s1 = c1 on A, as (T^{0^1^d}, 0, -T^{01^d}, T^{00^d}, -T^{00^1^}) up to scale; the
// tests check both against finite differences).
#pragma once

#include "tracer/geometry/boundary.h"
#include "tracer/track/loop.h"

namespace tracer {

// The surface of `side` (0: A, 1: B) and a sample's parameters on it.
const DeformingSurface& sideSurface(const IntersectionPair& pair, int side);
Vec2& sideParameters(Sample& q, int side);
const Vec2& sideParameters(const Sample& q, int side);

// The boundary curve `end` refers to (throws InvalidInput if the surface has no such curve).
BoundaryCurve endCurve(const IntersectionPair& pair, const CurveEnd& end);

// Newton on F = 0 from q's parameters: on success q lies on the curve (its fixed coordinate
// exactly the bound), within `tolerance` of both surfaces, with point and tangent set.
bool solveEnd(const IntersectionPair& pair, double t, const CurveEnd& end, Sample& q,
              double tolerance, int maxIterations = 12);

// (dw/dt, ds_H/dt) of the end point q; false where J is singular (the curve touches the
// boundary: a boundary transition point).
bool endVelocity(const IntersectionPair& pair, double t, const CurveEnd& end, const Sample& q,
                 double& dw, Vec2& dsOther);

// True if q lies in both parameter domains (up to slack in parameters).
bool insideDomains(const IntersectionPair& pair, const Sample& q, double slack = 0);

// A boundary curve crossed by the parameter chord from `in` to `out`, at `fraction` of it.
struct Crossing {
  CurveEnd end;
  double fraction = 0;
};
// Every boundary curve (of either surface) whose bound the chord from `in` (inside both domains)
// to `out` passes, nearest first. Empty if `out` is inside.
std::vector<Crossing> crossings(const IntersectionPair& pair, const Sample& in, const Sample& out);

// The exact end point where the curve through `in` (inside) and `out` (outside, both on the
// intersection at t) leaves the domains: tries the crossed curves nearest first and keeps the
// first solved end inside both domains. Returns false if none.
bool exitPoint(const IntersectionPair& pair, double t, const Sample& in, const Sample& out,
               double tolerance, Sample& end, CurveEnd& where);

}  // namespace tracer
