#include "tracer/trace/cell_solve.h"

#include <algorithm>

#include "tracer/core/error.h"

namespace tracer {

CellSolve solveCells(std::vector<Bernstein> f, const std::vector<CellVariable>& vars,
                     const SolverOptions& options, long budget) {
  const int n = static_cast<int>(vars.size());
  Eigen::VectorXd lo(n), hi(n);
  for (int k = 0; k < n; ++k) {
    const CellVariable& v = vars[k];
    const double a = v.shrinkLo ? kCellSliver : -kCellSliver, b = v.shrinkHi ? 1 - kCellSliver : 1 + kCellSliver;
    for (Bernstein& p : f) p.restrictTo(k, a, b);
    const double w = v.hi - v.lo;
    lo(k) = v.lo + a * w;
    hi(k) = v.lo + b * w;
  }
  CellSolve out;
  SolverOptions o = options;
  o.maxBoxes = std::min(options.maxBoxes, budget);
  try {
    out.roots = solvePolynomialSystem(f, lo, hi, o, &out.stats);
  } catch (const NotConverged&) {
    out.overBudget = true;
    out.roots.clear();
  }
  return out;
}

}  // namespace tracer
