// One static system solved on a box of cell variables by the subdivision solver
// (solver/subdivision.h), as the static searches (contact_points.h, intersection_seeds.h) do it:
// every variable's range is grown by a sliver, so that a root on a cell boundary (a knot, the
// box's edge, where symmetric geometry often puts it) is not lost to rounding in the boundary
// coefficients (the caller merges the copies found from both sides); a side on a pole row is
// shrunk by the sliver instead (there the equations hold along the whole row, a root set of
// positive dimension; limit: a root exactly on a pole row is not found by such a system). A box
// budget bounds the work on a root set of positive dimension (a contact along a curve, coplanar
// patches): past it the system's roots are not reported, and the result says so.
#pragma once

#include <vector>

#include "tracer/solver/bernstein.h"
#include "tracer/solver/subdivision.h"

namespace tracer {

struct CellVariable {
  double lo = 0, hi = 1;   // the variable's range (the polynomials' local [0, 1])
  bool shrinkLo = false;   // the lower side is a pole row: shrink instead of grow
  bool shrinkHi = false;   // ... the upper side
};

struct CellSolve {
  std::vector<SolverRoot> roots;  // in the variables' own coordinates (lo + y (hi - lo))
  bool overBudget = false;        // the box budget ran out: no roots reported
  SolverStats stats;
};

// Relative growth of each variable's range.
constexpr double kCellSliver = 1e-6;

// Solves f = 0 (each f_i a Bernstein form in the local coordinates of `vars`).
CellSolve solveCells(std::vector<Bernstein> f, const std::vector<CellVariable>& vars,
                     const SolverOptions& options, long budget);

}  // namespace tracer
