// Boundary events of two deforming surfaces (paper §5.1, FORMULATION §6): the points of the
// boundary of I where the topology of the segments changes.
//
// Tangency points: an intersection curve touches a boundary curve s = c(w) of surface O (the
// boundary's side; H is the other): t has a critical point on I's boundary curve. Unknowns
// (w, s_H, t), four equations:
//     X_H(s_H, t) - X_O(c(w), t) = 0,     [X_O,w  X_H,0  X_H,1] = 0,
// solved, like the interior transitions, by the subdivision solver on Bernstein forms (the
// homogeneous numerators of transition_system.h, sliced at the iso-line: this is the paper's
// 5x5 system with s1 = c1 substituted).
// Corner points: an intersection curve passes through a corner of O's domain: X_O(corner, t) =
// X_H(s_H, t), three equations in (s_H, t).
//
// Local shape (checked against finite differences in the tests). At a tangency point, with
// N_H = X_H,0 x X_H,1, dU = U_H - U_O, c' the curve's tangent and s_H' = ds_H/dw (X_H,a s_H,a' =
// X_O,s c'):
//     curvature   k = d2t/dw2 = ( N_H.(X_O,ss(c',c') + X_O,s c'') - N_H.X_H,ab s_H,a' s_H,b' ) /
//     N_H.dU inward slope g = dt/dn = N_H.(X_O,s n) / N_H.dU    (n: the inward normal in O's
//     parameters)
// Near the point, the curves at t_p + dt meet the boundary at w = w_p +- sqrt(2 dt / k) when
// dt / k > 0 and not at all otherwise; g k > 0: a short segment is created or annihilated there;
// g k < 0: an arc touches the boundary and splits into two ends (or two ends merge into an arc).
// At a corner, with slopes g_i = dt/d(delta) along each boundary curve into the domain, the
// curve at t_p + dt has an end on curve i at delta_i = dt / g_i where that is positive: g_0 g_1
// > 0 is an extreme vertex (a segment born or dying at the corner), g_0 g_1 < 0 a jump of an
// end from one curve to the other.
//
// Crossings: a boundary curve of A meets a boundary curve of B on the intersection (an end point
// lies on both at once): X_A(c_A(w_A), t) = X_B(c_B(w_B), t), three equations in (w_A, w_B, t).
// There I's boundary has a vertex like a face's corner: along A's edge of I the end moves into
// B's domain at the rate r_A = n_B . ds^/dt (end_velocity), along B's edge of I into A's domain
// at r_B = n_A . ds/dt; the slopes are g_i = 1 / r_i, with the corner rules above.
//
// Apex points: the other surface passes through an apex of O (Surface::apex: a pole row where
// O has no tangent plane, a cone's apex): X_O(apex, t) = X_H(s_H, t), three equations in (s_H,
// t), the corner system. No tangency is needed there, so the transition system never sees it.
// Near it O is a cone of unit generators d(phi) (phi along the row) and H a plane of normal
// N_H moving at N_H.dU relative to the apex: at t_p + dt the curves cross the generator d(phi)
// at the distance dt / g(phi) where that is positive, g = N_H.d / N_H.dU. Where g keeps one
// sign round the apex a loop round it is created or annihilated; where it changes sign the arcs
// near the apex jump from one side of it to the other, the count unchanged (two sign changes,
// as on a circular cone; more can change the count, which the tracker's reseed then shows).
//
// Limits: only iso-line boundaries (boundary.h); tangency exactly at a corner is not handled;
// an apex whose row stops being one point under the field (a normal offset of a cone) and the
// apex of a face that is not periodic round it (a partial cone: its degenerate edge is a
// boundary curve with two corners) get no apex points.
#pragma once

#include <string>
#include <vector>

#include "tracer/geometry/boundary.h"
#include "tracer/solver/subdivision.h"
#include "tracer/track/intersection_pair.h"
#include "tracer/track/transition_system.h"

namespace tracer {

enum class BoundaryPointKind { Tangency, Corner, Crossing, Apex };

struct BoundaryPoint {
  BoundaryPointKind kind = BoundaryPointKind::Tangency;
  int side = 0;      // the surface whose boundary it is: 0 A, 1 B (Crossing: 0)
  int curve = -1;    // Tangency: boundary curve index (boundary.h); Crossing: A's curve
  int curveB = -1;   // Crossing: B's curve
  int vertex = -1;   // Corner: index into boundaryVertices() of that surface; Apex: the pole
                     // row's iso index 2 dir + end
  std::string
      name;  // the curve's or the corner's name ("u0", "u1v0", ...); Crossing: "u0/v1" (A's/B's)
  Vec2 s = Vec2::Zero(), sh = Vec2::Zero();  // parameters on A and B
  double t = 0;
  Vec3 point = Vec3::Zero();
  // Tangency: k and g above; speed = |X_O,s c'|, the 3D length per unit w; inwardSpeed =
  // |X_O,s n|, the 3D length per unit parameter step into the domain.
  double curvature = 0, inwardSlope = 0, speed = 0, inwardSpeed = 0;
  // Corner: the slopes g_i and speeds |X_O,s along_i| along the corner's two curves. Crossing:
  // g_i along A's (0) and B's (1) edge of I, and speeds such that speeds_i / |g_i| is the 3D
  // speed of that end point. Apex: the least and the largest g(phi) above (3D distance per unit
  // time is 1 / |g|), speeds 1.
  double slopes[2] = {0, 0}, speeds[2] = {0, 0};
  bool certified = false;
};

// A boundary curve of one face lying on the other face at one instant (all of it that the
// check samples): a contact along a curve, no generic boundary event. The tracker takes it as a
// degenerate contact ('degenerate', detail 'contact_curve') and seeds the curves afresh after it.
struct EdgeContact {
  int side = 0;       // the face whose boundary curve it is
  int curve = -1;     // its index (boundary.h), and name
  std::string name;
  double t = 0;
  Vec2 s = Vec2::Zero(), sh = Vec2::Zero();  // a point of it on A and B
  Vec3 point = Vec3::Zero(), extentLo = Vec3::Zero(), extentHi = Vec3::Zero();
};

struct BoundaryStats {
  long systems = 0;  // cell systems given to the solver
  long roots = 0;    // roots before merging
  long parallel = 0; // edge/cell pairs skipped: the curve runs parallel to the edge there
  // Edges found lying on the other face at one instant (their tangency systems skipped above,
  // or over the solver's budget).
  std::vector<EdgeContact> edgeContacts;
};

// Every tangency and corner point of either surface's boundary, and every apex point, with t
// in [min(t0,t1), max(t0,t1)], sorted by time, classified.
std::vector<BoundaryPoint> findBoundaryPoints(const IntersectionPair& pair, double t0, double t1,
                                              const SolverOptions& options = {},
                                              BoundaryStats* stats = nullptr);

// The roots of the corner system: the times t in [lo, hi] and H's parameters sh where the
// point X_O(s, t) of side O (a corner, an apex, a pole) lies on the other side H, solved on
// H's cells `cellsH` over [lo, hi] (one rigid-motion time piece: timePieces). Roots outside
// H's domain or at H's singular points are the caller's to drop.
struct PointOnFace {
  Vec2 sh = Vec2::Zero();
  double t = 0;
  bool certified = false;
};
std::vector<PointOnFace> pointOnOtherFace(const IntersectionPair& pair, int side, const Vec2& s,
                                          const std::vector<DeformedCell>& cellsH, double lo, double hi,
                                          const SolverOptions& options, BoundaryStats& stats);

// Fills curvature, inwardSlope, speed (tangency) or slopes, speeds (corner) and point.
// Throws DegenerateGeometry where N_H.dU = 0 (the relative motion is tangent to H).
void classifyBoundaryPoint(const IntersectionPair& pair, BoundaryPoint& p);

// The number of end points near p on the boundary at time p.t + dt (dt != 0): 0 or 2 at a
// tangency, 0, 1 or 2 at a corner; at an apex 0 (it has no ends).
int endsNear(const BoundaryPoint& p, double dt);

// What an apex point does when the run goes through it with time offset dt from before to
// after it (dt's sign is the run's direction): 'create' or 'annihilate' (a loop round the apex
// exists only after or only before it), 'apex_pass' (arcs pass over it, the count unchanged).
std::string apexKind(const BoundaryPoint& p, double dt);

// A point of the curve near the apex point p at time t = p.t + dt on the side where there is
// one: on the generator where g (above) is largest for dt's sign, at the distance dt / g,
// refined onto the exact intersection (to `tolerance`). False where there is none or it does
// not refine.
bool apexCurvePoint(const IntersectionPair& pair, const BoundaryPoint& p, double t, double tolerance, Sample& q);

// The time offset at which the ends near p are `radius` (3D) away from it (an apex: at which
// the curves on both sides of the event keep at least `radius` from it).
double boundaryOffsetForRadius(const BoundaryPoint& p, double radius);
// The 3D distance of the ends from p at offset dt (the inverse of the above).
double boundaryRadius(const BoundaryPoint& p, double dt);
// How far from p the curves near it reach at offset dt, the disk a surgery or a frame at the
// event cuts out (2.5 times it): the ends' distance, and at a tangency the arc's depth into
// the face too (its inward speed over its inward slope); at an apex, three times the offset
// over the smaller slope (the curves on either side of it).
double boundaryReach(const BoundaryPoint& p, double dt);

}  // namespace tracer
