// Degenerate transitions: transition points where the generic picture (a non-degenerate
// minimum, maximum or saddle of the height t on I) fails.
//
// - Isolated but singular points (parabolic: det H = 0; a monkey saddle: H = 0), where the
//   transition system's Jacobian is singular: the subdivision solver returns uncertified
//   candidates there, which are polished by minimum-norm Gauss-Newton and marked Degenerate.
//   Their local picture is read off by sampling the relative height on a small circle around
//   the point at the event time (`branchCount`: 0 for an extremum, 4 through a saddle, 6
//   through a monkey saddle).
// - Non-isolated root sets (a torus lowered flat onto a plane touches it along a circle;
//   coplanar patches touch over an area): the solver's box budget runs out on such a cell pair.
//   The pair is then explored by minimum-norm Gauss-Newton from a grid of starts
//   (`exploreRootSet`); where the converged points share one time and the Jacobian has rank
//   5 - d there, the set (of dimension d) is reported as one Degenerate point with the set's
//   time, a representative point on it and the bounding box of the points found.
//
// The tracker applies a Degenerate point by re-seeding the curves just after it (seed.h), so
// that the topology after it is right whatever happened, and reports an event of kind
// 'degenerate' (tracker.h).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "tracer/track/intersection_pair.h"
#include "tracer/track/loop.h"
#include "tracer/track/march.h"

namespace tracer {

struct TransitionPoint;

// The transition system of the pair in the physical form used for polishing:
//   F = ( X^(s^,t) - X(s,t)  (3),  N^ . X_0,  N^ . X_1 ),  N^ = X^_0 x X^_1 / |X^_0 x X^_1|,
// with the last two rows divided by |X_0|, |X_1| (so every row is a length), and its Jacobian in
// (s0, s1, s^0, s^1, t).
struct TransitionResidual {
  Eigen::Matrix<double, 5, 1> f;
  Eigen::Matrix<double, 5, 5> jacobian;
};
TransitionResidual transitionResidual(const IntersectionPair& pair, const Vec2& s, const Vec2& sh, double t);

// Minimum-norm Gauss-Newton on F from (s, sh, t): converges to a nearby root (linearly at a
// singular one, quadratically onto a smooth root set). Returns false where it does not reach
// |F| <= tolerance (relative to the pair's size). `rank`, if given, receives the numerical
// rank of the Jacobian at the end (5 at a regular root; 5 - d on a d-dimensional root set).
bool polishTransition(const IntersectionPair& pair, Vec2& s, Vec2& sh, double& t, int* rank = nullptr,
                      double tolerance = 1e-13);

// A point of a root set of the transition system found by exploration.
struct RootSetPoint {
  Vec2 s, sh;
  double t = 0;
  Vec3 point;
  int rank = 5;
};

// Explores the cell pair (boxA of A, boxB of B) over [t0, t1] for points of a root set: from an
// n x n grid of starts on boxA (with B's parameters projected from A's point and t at the middle
// of the range), polishes onto the transition system and keeps the points that lie in both
// faces' domains and in [t0, t1].
std::vector<RootSetPoint> exploreRootSet(const IntersectionPair& pair, const ParamBox& boxA,
                                         double t0, double t1, int n = 9);

// Turns the points found on one or more cell pairs into Degenerate transition points: groups
// them by time (within timeTolerance), and for every group that holds a root set (points that
// are distinct and where the Jacobian is rank deficient) returns one point: the set's time (the
// median of the group's), a representative point (the found point nearest the group's centre),
// its dimension and the bounding box of the found points. Groups that show no set (a single
// isolated root) are left out: the caller solves their pair again without a budget.
std::vector<TransitionPoint> rootSets(const IntersectionPair& pair, const std::vector<RootSetPoint>& found,
                                      double timeTolerance);

// The number of branches of I(t) through the point p at its own time: the sign changes of the
// relative height of A over B along a circle around p.s on A of 3D radius `radius` (shrunk to
// stay inside A's box). 0: an isolated point (an extremum); 4: two crossing arcs (a saddle); 6:
// three (a monkey saddle). -1 where the height cannot be sampled (a projection fails).
int branchCount(const IntersectionPair& pair, const TransitionPoint& p, double radius, int samples = 96);

// The smallest singular value of the transition system's Jacobian at (s, sh, t) over its
// largest (unknowns scaled to lengths): near 0 at a singular root.
double transitionSingularity(const IntersectionPair& pair, const Vec2& s, const Vec2& sh, double t);

// Curves at time t near the degenerate point p (t just after it) that no curve of `loops`
// covers: marched from seeds next to it (on a root set, from every point found on it, offset to
// the contour of the Hessian's non-zero eigenvalue, as Algorithm 3 does at an extremum; at an
// isolated point, from the zeros of the relative height on circles of growing radius round it).
// Each returned curve is marched whole and resampled. A static intersection (seed.h) can miss
// curves this close to a degenerate contact; these seeds do not depend on it.
std::vector<Loop> seedNearDegenerate(const IntersectionPair& pair, const TransitionPoint& p, double t,
                                     const std::vector<Loop>& loops, const MarchOptions& march);

// What a degenerate event did, from the point and the curve counts just before and after it
// (tracker.h's Event::detail).
std::string degenerateDetail(const TransitionPoint& p, int curvesBefore, int curvesAfter);

// The time offset of a degenerate event whose nearest curves lie about `radius` (3D) from it:
// from the Hessian's largest eigenvalue where it has one (a parabolic point, a contact curve),
// and never below `fallback` (the only one at a monkey saddle, H = 0).
double degenerateOffset(const IntersectionPair& pair, const TransitionPoint& p, double radius, double fallback);

}  // namespace tracer
