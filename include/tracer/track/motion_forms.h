// A rigid motion g(t) y = R(t) y + p(t) on a time piece as Bernstein polynomials in the
// piece's local time, for the event systems (transition_system.h, boundary_pieces.h,
// triple_system.h).
//
// Which form, and why. On a screw piece R(t) = R_k(omega (t - t_i)) R_i and p(t) is affine in
// R_k plus the advance v (t - t_i) k. The half-angle substitution tau = tan(theta/2) makes a
// pure rotation rational of degree 2 in tau, but not the advance (t = 2 atan(tau)/omega is no
// polynomial), nor any other field of the pair (a translation or normal offset of the other
// face, linear in t), nor two faces turning at different rates. So every system stays in t,
// the one time variable the solver and every caller already use: cos theta(t) and sin theta(t)
// are their Taylor polynomials at the middle of the piece, of the lowest degree n whose
// Lagrange remainder |theta - theta_m|^(n+1)/(n+1)! is below 2^-56 (1.4e-17) over the piece.
// That truncation is below the rounding unit of the coefficients the systems are built from
// (and below the rounding of their own products), so the polynomial system is the exact one
// to working precision: no root is lost or moved beyond what rounding already does. Roots are
// then polished by Newton on the exact closed-form residual (DeformingSurface::d1, d2). Time
// pieces turn by at most kMaxPieceTurn (30 degrees): n <= 12. The cost is a degree of 12 in
// t where a rotation in tau would have 2 to 4 (with the denominator 1 + tau^2 multiplied out);
// the systems stay of degree 1 in the face's own variables' products as before.
#pragma once

#include "tracer/geometry/rigid_motion.h"
#include "tracer/solver/bernstein.h"

namespace tracer {

struct MotionForms {
  Bernstein R[3][3];  // one variable: the local time of [t0, t1]
  Bernstein p[3];
};

// The forms of `motion` on [t0, t1] (t0 < t1, or t0 == t1: constant forms of degree 0), which
// must lie in one screw piece (no keyframe strictly inside; InternalError otherwise). With
// `inverse`, the forms of g(t)^-1 (X -> R^T (X - p)), of the same degree: written from the
// screw itself (R_i^T R_k(-theta) and its translation), not as products of the forward forms,
// which would double the degree in t.
MotionForms motionForms(const RigidMotion& motion, double t0, double t1, bool inverse = false);

// The degree of the Taylor forms of cos and sin over a half-width h (radians).
int taylorDegree(double h);

// N <- R N + p D for homogeneous forms N / D in `vars` variables whose local time is variable
// tVar: the moved numerators (D is unchanged: the motion is affine).
void applyMotion(const MotionForms& m, Bernstein (&N)[3], const Bernstein& D, int vars, int tVar);

}  // namespace tracer
