// All roots of a square polynomial system f(x) = 0 in a box, by subdivision on Bernstein forms
// (Elber & Kim 2001, with Sherbrooke-Patrikalakis projected-polyhedron domain reduction and a
// Krawczyk uniqueness test).
//
// Written by hand: no packaged library here solves multivariate polynomial systems.
//
// Every equation keeps its own degrees (a system may mix a few big equations with many small
// ones): the boxes carry, restrict and split each f_i at its own degrees, and Newton evaluates
// them so. Per box: discard it when some f_i, or some row of the preconditioned system
// g = J^-1 f (J the Jacobian at the box centre), has coefficients of one sign; shrink it to
// where the convex hulls of the coefficients of g meet zero (projected polyhedron); accept it
// when the Krawczyk operator maps a slightly inflated copy into its own interior (then exactly
// one root lies there, and Newton polishes it); otherwise split it. Roots found from
// neighbouring boxes (a root on a split plane) are merged. g_i, a combination of all
// equations, has the largest degrees of the equations it combines; it is formed per box (from
// partial sums of the equations of each degree vector) and not carried on. With mixed degrees
// the Krawczyk test encloses the Jacobian row by row from each f_i's own derivatives.
//
// Limits: a multiple root, or a root set of positive dimension, is reported as uncertified
// candidates (at the resolution `stallWidth` where the Jacobian is singular, else `minWidth`),
// not as one certified root.
#pragma once

#include <algorithm>
#include <Eigen/Core>
#include <vector>

#include "tracer/solver/bernstein.h"

namespace tracer {

struct SolverOptions {
  double minWidth = 1e-10;    // boxes narrower than this (relative to the domain) stop splitting
  double stallWidth = 1e-6;   // ... and from this width on, boxes whose Jacobian is singular
  double newtonTolerance = 1e-13;  // |f| of a polished root (relative to the coefficient scale)
  double mergeDistance = 1e-8;     // roots closer than this (relative) are one root
  long maxBoxes = 2000000;         // a guard: NotConverged beyond this many boxes
  double inflation = 0.02;    // the Krawczyk test works on the box grown by this fraction
  // The former behaviour, kept to measure against: every equation raised to the largest degree
  // of each variable first (so that the preconditioned forms always exist). Much slower for a
  // system of mixed degrees; the same roots.
  bool elevateToCommonDegree = false;
};

struct SolverRoot {
  Eigen::VectorXd x;       // in the domain's coordinates
  bool certified = false;  // proven unique in a box (Krawczyk); false: a candidate at minWidth
  double residual = 0;     // max |f_i(x)|
};

struct SolverStats {
  long boxes = 0;       // boxes examined
  long discarded = 0;   // removed by the sign tests
  long reductions = 0;  // projected-polyhedron reductions
  long certified = 0;   // boxes accepted by the Krawczyk test
  int maxDepth = 0;
  // Adds another solve's counts (the depth: the larger one).
  SolverStats& operator+=(const SolverStats& o) {
    boxes += o.boxes;
    discarded += o.discarded;
    reductions += o.reductions;
    certified += o.certified;
    maxDepth = std::max(maxDepth, o.maxDepth);
    return *this;
  }
};

// Solves f(x) = 0 for x in the box [lo, hi]. Each f_i is a Bernstein polynomial in local
// coordinates of that box (x = lo + y (hi - lo), y in [0,1]^n) of its own degrees; all must
// have n variables.
// Throws InvalidInput for a non-square system, NotConverged past maxBoxes.
std::vector<SolverRoot> solvePolynomialSystem(const std::vector<Bernstein>& f,
                                              const Eigen::VectorXd& lo, const Eigen::VectorXd& hi,
                                              const SolverOptions& options = {},
                                              SolverStats* stats = nullptr);

// A box [lo, hi] (in some outer box's local coordinates) with polynomials in its own local
// coordinates, each of its own degrees.
struct BernsteinBox {
  Eigen::VectorXd lo, hi;
  std::vector<Bernstein> f;
};

// The widest direction of [lo, hi] (the first of equal ones).
int widestDirection(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi);

// Halves `box` across its widest direction: returns the lower half and leaves the upper half in
// `box`, each polynomial restricted to its half (the solver's split step).
BernsteinBox bisectWidest(BernsteinBox& box);

}  // namespace tracer
