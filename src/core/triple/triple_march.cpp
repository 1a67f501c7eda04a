#include "tracer/triple/triple_march.h"

#include <algorithm>
#include <cmath>

#include "tracer/core/error.h"

namespace tracer {
namespace {

// dy/dt along T at unit t-speed (the t-component 1). False where T[6] = 0.
bool velocity(const TripleSurfaces& s, const TripleVector& y, TripleVector& v) {
  const TripleVector T = s.tangent(y);
  if (!(std::abs(T(6)) > 0)) return false;
  v = T / T(6);
  return v.allFinite();
}

// Parameter-space distance of two points scaled to 3D by each surface's speed.
double distance3d(const TripleSurfaces& s, const TripleVector& a, const TripleVector& b) {
  double d = 0;
  for (int k = 0; k < 3; ++k) {
    const Surface& base = s.owner(2 * k).base();
    const Vec2 ds = base.delta(a.segment<2>(2 * k), b.segment<2>(2 * k));
    d = std::max(d, std::abs(ds.x()) * base.speed(0) + std::abs(ds.y()) * base.speed(1));
  }
  return d;
}

}  // namespace

TripleMarchStatus marchTriplePoint(const TripleSurfaces& s, TripleVector& y, double tTarget,
                                   const TripleMarchOptions& o, TripleMarchStats* statsOut) {
  TripleMarchStats st;
  const double tol = o.tolerance * s.size(), errTol = o.stepError * s.size();
  const double sign0 = s.tripleProduct(y) >= 0 ? 1 : -1;
  double h = std::min(o.maxStep, std::abs(tTarget - y(6)));
  TripleMarchStatus status = TripleMarchStatus::Reached;
  while (y(6) != tTarget) {
    if (st.steps + st.rejected > o.maxSteps) throw NotConverged("triple points: too many marching steps");
    const double dir = tTarget > y(6) ? 1 : -1;
    const double remaining = std::abs(tTarget - y(6));
    bool last = h >= remaining;
    double dt = last ? remaining : h;
    TripleVector v0;
    if (!velocity(s, y, v0))
      throw NotConverged("triple points: the curve of triple points is tangent to a time level at t = " +
                         std::to_string(y(6)) + " (an unexpected pair event)");
    // Limit the parameter change per step: the predictor must stay near its branch.
    double rate = 0;
    for (int k = 0; k < 6; ++k) rate = std::max(rate, std::abs(v0(k)) / s.owner(k).base().box().extent(k % 2));
    if (rate * dt > o.maxParameterStep) {
      dt = o.maxParameterStep / rate;
      last = false;
    }
    if (dt < o.minStep && !last)
      throw NotConverged("triple points: marching step below minStep at t = " + std::to_string(y(6)));
    // Heun: Euler predictor, then the mean of the two slopes.
    TripleVector yp = y + dir * dt * v0, v1;
    yp(6) = last ? tTarget : y(6) + dir * dt;
    bool ok = velocity(s, yp, v1);
    TripleVector z = y;
    if (ok) {
      z = y + dir * dt * 0.5 * (v0 + v1);
      z(6) = yp(6);
      const TripleVector predicted = z;
      const TripleRefineResult r = refineTriplePoint(s, z, tol, 6);
      st.newtonIterations += r.iterations;
      const double err = distance3d(s, predicted, z);
      ok = r.converged && err <= errTol && (s.tripleProduct(z) >= 0 ? 1 : -1) == sign0;
      if (ok && err > 0) h = dt * std::clamp(0.9 * std::cbrt(errTol / err), 0.2, 2.0);
      else if (ok) h = 2 * dt;
    }
    if (!ok) {
      ++st.rejected;
      h = 0.5 * dt;
      if (h < o.minStep)
        throw NotConverged("triple points: marching step below minStep at t = " + std::to_string(y(6)));
      continue;
    }
    ++st.steps;
    h = std::min(h, o.maxStep);
    if (!s.inside(z)) {
      status = TripleMarchStatus::LeftDomain;
      break;
    }
    y = z;
  }
  if (statsOut) {
    statsOut->steps += st.steps;
    statsOut->rejected += st.rejected;
    statsOut->newtonIterations += st.newtonIterations;
  }
  return status;
}

}  // namespace tracer
