// Transition points of two deforming surfaces: the critical points of the height t on the
// intersection manifold I (FORMULATION §5), found by the subdivision solver on the Bernstein
// transition system of every pair of cells, then classified by the Hessian of t on I.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "tracer/solver/subdivision.h"
#include "tracer/track/intersection_pair.h"

namespace tracer {

enum class TransitionType {
  Minimum,     // elliptic, t has a local minimum on I: a loop appears as t increases
  Maximum,     // elliptic, local maximum: a loop vanishes as t increases
  Saddle,      // hyperbolic: two arcs exchange partners (split or merge)
  Degenerate,  // parabolic or worse (det of the Hessian ~ 0), or a root set (degenerate.h)
};

std::string toString(TransitionType type);

struct TransitionPoint {
  Vec2 s = Vec2::Zero(), sh = Vec2::Zero();  // parameters on A and B
  double t = 0;                              // time
  Vec3 point = Vec3::Zero();
  // Near the point, I is a graph over A's parameters s: s^ = s^(s), t = t(s). `hessian` is
  // d2t/ds2 there (the second fundamental form of I w.r.t. the height t, in the basis of s) and
  // `sigma` is ds^/ds (Algorithm 3's map of tangent coordinates to B's parameters).
  Eigen::Matrix2d hessian = Eigen::Matrix2d::Zero();
  Eigen::Matrix2d sigma = Eigen::Matrix2d::Zero();
  TransitionType type = TransitionType::Degenerate;
  bool certified = false;  // the solver proved the root unique in its box
  // Degenerate points (degenerate.h): 0 for an isolated point; 1 or 2 for a root set of that
  // dimension (a contact along a curve or over an area), all at the one time t, for which
  // `point` is a representative point on the set and [extentLo, extentHi] the bounding box of
  // the set's points found (a lower bound of its extent).
  int dimension = 0;
  Vec3 extentLo = Vec3::Zero(), extentHi = Vec3::Zero();
  // Isolated degenerate points: the branches of I(t) through the point (degenerate.h's
  // branchCount: 0 an extremum, 4 a saddle, 6 a monkey saddle); -1 unknown or not computed.
  int branches = -1;
  // Root sets: the points found on the set (their s, sh; all at time t), to seed from.
  std::vector<Sample> set;
  // Points at a pole of a parametrisation (pole_transition.h): the side (0 A, 1 B) on whose
  // pole row the point lies, -1 for none. The pole side's parameters give no directions there,
  // so `hessian` is d2t/dx2 in the orthonormal basis `frame` of the common tangent plane (its
  // columns, 3D) instead of A's parameters, and sigma is unused (zero).
  int poleSide = -1;
  Eigen::Matrix<double, 3, 2> frame = Eigen::Matrix<double, 3, 2>::Zero();
};

struct TransitionOptions {
  SolverOptions solver;        // the subdivision solver's options
  double degenerateRatio = 1e-8;  // |det H| below this times |H|^2: Degenerate
  // Boxes per cell pair before the pair is examined for a root set of positive dimension
  // (degenerate.h); where none is found there, the pair is solved again with solver.maxBoxes.
  long setBudget = 1000;
  // Boxes per cell pair at most when it is solved again in full (a guard against a degenerate
  // pair that is no recognised root set, such as two patches sharing a boundary line): past
  // it the search throws NotConverged, and the tracker seeds every frame afresh instead.
  long pairBudget = 20000;
  // Skip the cell pairs whose normal cones hold no parallel normals, before their system is
  // built (false: every pair whose bounding boxes meet is solved, as a check).
  bool normalCones = true;
  // Two rigidly translating (or static) surfaces: solve the four equations in (s, s^) with t
  // eliminated (transition_system.h, translationSystem) and recover t at each root (false: the
  // general five equations in (s, s^, t), as a check; the same points).
  bool eliminateTime = true;
};

struct TransitionStats {
  long cellPairs = 0;      // pairs of cells considered
  long pairsConeCulled = 0;  // pairs whose boxes overlap but whose normals are never parallel
  long pairsSolved = 0;    // pairs whose bounding boxes overlap, given to the solver
  long rootsFound = 0;     // solver roots before merging across cells
  long rootSetPairs = 0;   // pairs over the set budget that hold a root set of positive dimension
  long singularRoots = 0;  // roots at singular points of a parametrisation, dropped (a real
                           // transition exactly at a sphere's pole is found by the pole
                           // search instead: pole_transition.h)
  SolverStats solver;      // summed over pairs
  bool timeEliminated = false;  // the search solved translationSystem (t eliminated)
  long systems = 0;        // systems solved (translations: on pairs of cell parts, each
                           // surviving cell pair quartered until the cones or boxes part)
};

// Every transition point with t in [min(t0,t1), max(t0,t1)], sorted by time. The cell pairs
// are solved in parallel (TBB); the result does not depend on the number of threads (the
// pairs' roots are merged in pair order). Uncertified
// candidates where the system's Jacobian is singular (an isolated degenerate point) are polished
// and merged into one Degenerate point; a root set of positive dimension gives one Degenerate
// point per time (degenerate.h).
std::vector<TransitionPoint> findTransitionPoints(const IntersectionPair& pair, double t0, double t1,
                                                  const TransitionOptions& options = {},
                                                  TransitionStats* stats = nullptr);

// Fills hessian, sigma and type of a transition point from the surfaces' second derivatives:
// with X_i = X^_a sigma_ai (first order) and T^{0^1^d} = [X^_0 X^_1 dU],
//     H_ij = ( N^.X_ij - sigma_ai sigma_bj N^.X^_ab ) / T^{0^1^d}.
// At a knot of a rational parametrisation (C1 only) the Hessian is the one-sided one of the
// patch the point was found in; its signs, and so the type, are the same on both sides.
// Throws DegenerateGeometry where T^{0^1^d} = 0 (the relative motion is tangent).
void classifyTransition(const IntersectionPair& pair, TransitionPoint& p, double degenerateRatio = 1e-8);

// The type a Hessian gives (the signs of its eigenvalues): Degenerate where |det H| is below
// degenerateRatio |H|^2, else Saddle, Minimum or Maximum.
TransitionType hessianType(const Eigen::Matrix2d& hessian, double degenerateRatio);

}  // namespace tracer
