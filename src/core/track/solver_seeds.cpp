#include "tracer/track/solver_seeds.h"

#include "tracer/trace/intersection_seeds.h"

namespace tracer {

std::vector<Sample> solverSeeds(const IntersectionPair& pair, double t, double tolerance) {
  auto at = [&](const DeformingSurface& d) {
    return d.isStatic() || t == 0 ? d.base() : Surface(d.snapshot(t, 0.1 * tolerance), d.base().box());
  };
  const Surface a = at(pair.a()), b = at(pair.b());
  std::vector<Sample> out;
  for (const VecX& x : intersectionSeeds(a, b)) {
    Sample q;
    q.s = pair.a().base().wrap(Vec2(x(0), x(1)));
    q.sh = pair.b().base().wrap(Vec2(x(2), x(3)));
    if (!pair.refine(q, t, tolerance, 20).converged) continue;
    if (!pair.a().base().contains(q.s) || !pair.b().base().contains(q.sh)) continue;
    out.push_back(q);
  }
  return out;
}

}  // namespace tracer
