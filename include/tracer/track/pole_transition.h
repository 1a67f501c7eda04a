// Transition points at a pole of a parametrisation: a row of a face's (u, v) box that the
// surface collapses to one point where it still has a tangent plane (Surface::pole and not
// Surface::apex: a sphere's poles, a revolution closed on its axis, a B-spline face with a
// collapsed row). There X_u x X_v = 0 along the whole row, so the transition system holds on
// all of it and its roots there are dropped (transition.h, singularRoots); yet it is where a
// ball in FreeCAD's default orientation first touches every horizontal face.
//
// Found as the apex points are (boundary_transition.h): the pole point X_O(pole, t) of side O
// on the other side H, three equations in (s_H, t) on H's cells (pointOnOtherFace). At each
// root the normals decide:
//  - transversal (H's normal not parallel to O's at the pole): a curve passes over the pole,
//    no event (counted as a pass);
//  - tangent (|n_O x n_H| <= 1e-6, the interior search's test): a transition. Near it both
//    surfaces are graphs over the common tangent plane, z = 1/2 x^T II x + (n.U) dt, so on I
//        t - t_p = 1/2 x^T M x,    M = (II_A - II_B) / (n.(U_B - U_A)),
//    II the second fundamental forms w.r.t. the one unit normal n in an orthonormal basis of
//    the tangent plane (the sign of n cancels). On the pole side II comes from the meridians,
//    which are regular curves through the pole: kappa(d) = n.X_dd / |X_d|^2 along 16 of them,
//    fitted by least squares; on the other side from its parameters. M is the transition's
//    Hessian in that 3D basis (TransitionPoint::frame, poleSide): its signs give Minimum,
//    Maximum, Saddle or Degenerate, and the surgery (events.h) works in 3D there.
//
// A pole of one face on a pole of the other (two balls stacked on one axis) is not a root of
// that system (it holds along the other's pole row too): there the two pole points, each on its
// own path in time, coincide, found as zeros of their distance (a grid of 256 steps, golden
// sections), with both second forms from the meridians.
//
// Limits: a pole row that the field opens (a normal offset) or that is not one point under it
// is skipped, as for apexes; two poles that meet for less than 1/256 of the run between grid
// points where their distance has no local minimum are missed.
#pragma once

#include <vector>

#include "tracer/track/boundary_transition.h"
#include "tracer/track/transition.h"

namespace tracer {

struct PoleStats {
  long systems = 0;  // cell systems given to the solver
  long roots = 0;    // pole points on the other face (before merging)
  long passes = 0;   // transversal roots: a curve passes over the pole, no event
};

// Every tangent pole point with t in [min(t0,t1), max(t0,t1)], sorted by time, classified
// (TransitionPoint::poleSide >= 0).
std::vector<TransitionPoint> findPoleTransitions(const IntersectionPair& pair, double t0, double t1,
                                                 const TransitionOptions& options = {},
                                                 PoleStats* stats = nullptr);

// Starting parameters for a sample near the pole transition p: the point p.point + x (x in the
// tangent plane, 3D) on both faces at time t, from the meridian nearest x's direction on the
// pole side and from the tangent plane on the other (not refined).
Sample poleOffsetSample(const IntersectionPair& pair, const TransitionPoint& p, const Vec3& x, double t);

}  // namespace tracer
