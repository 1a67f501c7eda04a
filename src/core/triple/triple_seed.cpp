#include "tracer/triple/triple_seed.h"

namespace tracer {

std::vector<TriplePoint> findTriplePoints(const TripleSurfaces& s, double t,
                                          const TripleSeedOptions& o, TripleSolveStats* stats) {
  std::vector<TriplePoint> points;
  for (TripleVector y : solveTripleSystems(s, t, t, false, o.solver, stats)) {
    // The solver polished in the cell's Bernstein form; polish again on the surfaces themselves.
    // Newton may stop short at a double root (an event at t): keep the solver's point then.
    TripleVector z = y;
    if (refineTriplePoint(s, z, o.tolerance * s.size()).converged) y = z;
    const TriplePoint p = s.point(y);
    bool duplicate = false;
    for (const TriplePoint& q : points) duplicate = duplicate || (q.point - p.point).norm() <= o.mergeDistance * s.size();
    if (!duplicate) points.push_back(p);
  }
  return points;
}

}  // namespace tracer
