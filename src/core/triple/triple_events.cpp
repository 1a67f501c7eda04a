#include "tracer/triple/triple_events.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "tracer/core/error.h"

namespace tracer {
namespace {

// Newton on the full 7x7 system (F, [N N^ N~]) = 0 from y.
bool polishEvent(const TripleSurfaces& s, TripleVector& y, double tolerance) {
  for (int it = 0; it < 20; ++it) {
    Eigen::Matrix<double, 7, 1> f;
    f.head<6>() = s.residual(y);
    f(6) = s.tripleProduct(y);
    Eigen::Matrix<double, 7, 7> J;
    J.topRows<6>() = s.jacobian(y);
    J.row(6) = s.tripleProductGradient(y).transpose();
    // The triple product has units length^6: compare its Newton step, not its value.
    const Eigen::FullPivLU<Eigen::Matrix<double, 7, 7>> lu(J);
    if (!lu.isInvertible()) return false;
    const Eigen::Matrix<double, 7, 1> step = lu.solve(f);
    y -= step;
    y = s.wrap(y);
    if (f.head<6>().cwiseAbs().maxCoeff() <= tolerance && step.cwiseAbs().maxCoeff() <= 1e-14 * (1 + y.cwiseAbs().maxCoeff()))
      return true;
  }
  return s.residual(y).cwiseAbs().maxCoeff() <= 10 * tolerance;
}

// dP/dsigma along T: the 3D speed of the point per unit of the tangent's parameter.
Vec3 pointSpeed(const TripleSurfaces& s, const TripleEvent& e) {
  const DeformedD1 x = s.a().d1(e.point.uvA, e.point.t);
  return x.X0 * e.tangent(0) + x.X1 * e.tangent(1) + x.U * e.tangent(6);
}

}  // namespace

std::vector<TripleEvent> findTripleEvents(const TripleSurfaces& s, double t0, double t1,
                                          const TripleEventOptions& o, TripleSolveStats* stats) {
  const double lo = std::min(t0, t1), hi = std::max(t0, t1);
  std::vector<TripleEvent> events;
  for (TripleVector y : solveTripleSystems(s, t0, t1, true, o.solver, stats)) {
    TripleVector z = y;
    if (polishEvent(s, z, o.tolerance * s.size())) y = z;
    if (y(6) < lo - 1e-12 * (hi - lo) || y(6) > hi + 1e-12 * (hi - lo)) continue;
    TripleEvent e;
    e.point = s.point(y);
    e.tangent = s.tangent(y);
    e.curvature = s.tripleProductGradient(y).dot(e.tangent);
    e.certified = true;
    // Not a fold of T if the tangent itself vanishes (J loses rank: two surfaces tangent at
    // the point): that is a transition of a pair, not a triple-point event.
    if (!(e.tangent.head<6>().norm() > 0)) continue;
    // Scale of g: the triple product's gradient, or (where that vanishes too, as at a double
    // zero of [N N^ N~]) the product of the normals' lengths per unit of the surfaces' size.
    const double normals = s.a().d1(e.point.uvA, e.point.t).normal().norm() *
                           s.b().d1(e.point.uvB, e.point.t).normal().norm() *
                           s.c().d1(e.point.uvC, e.point.t).normal().norm();
    const double gScale = std::max(s.tripleProductGradient(y).norm(), normals / s.size()) * e.tangent.norm();
    // g = 0 makes the 7x7 system's root multiple (g is the event equation's derivative along the
    // kernel T of the other six): the solver locates it only to about the square root of its
    // tolerance, where g is that small relative to its scale, not zero.
    e.degenerate = !(std::abs(e.curvature) > 1e-4 * gScale);
    bool duplicate = false;
    for (const TripleEvent& q : events)
      duplicate = duplicate || ((q.point.point - e.point.point).norm() <= o.mergeDistance * s.size() &&
                                std::abs(q.point.t - e.point.t) <= 1e-9 * std::max(hi - lo, 1e-300));
    if (!duplicate) events.push_back(e);
  }
  std::sort(events.begin(), events.end(),
            [](const TripleEvent& a, const TripleEvent& b) { return a.point.t < b.point.t; });
  return events;
}

double eventTimeScale(const TripleSurfaces& s, const TripleEvent& e, double radius) {
  const double speed = pointSpeed(s, e).norm();
  if (!(speed > 0)) return 0;
  const double sigma = radius / speed;
  return 0.5 * std::abs(e.curvature) * sigma * sigma;
}

std::array<TriplePoint, 2> eventPair(const TripleSurfaces& s, const TripleEvent& e, double t,
                                     double tolerance) {
  const double dt = t - e.point.t;
  if (dt * e.curvature < 0) throw InvalidInput("triple points: asked for an event's pair on the side where it does not exist");
  const double sigma = std::sqrt(2 * dt / e.curvature);
  std::array<TriplePoint, 2> out;
  if (sigma == 0) {
    out[0] = out[1] = e.point;
    return out;
  }
  const TripleVector p = e.point.vector();
  TripleVector y[2];
  for (int k = 0; k < 2; ++k) {
    y[k] = p + (k == 0 ? -sigma : sigma) * e.tangent;
    y[k](6) = t;
    // Near the fold the 6x6 block is nearly singular (its smallest singular value ~ sigma):
    // allow a few more iterations than for a regular point.
    if (!refineTriplePoint(s, y[k], tolerance, 30).converged)
      throw NotConverged("triple points: Newton failed on a pair near the event at t = " + std::to_string(e.point.t));
    out[k] = s.point(y[k]);
  }
  const double expected = 2 * sigma * pointSpeed(s, e).norm();
  if (!((out[0].point - out[1].point).norm() > 0.25 * expected))
    throw NotConverged("triple points: both points of the pair near the event at t = " + std::to_string(e.point.t) +
                       " converged to one point");
  return out;
}

}  // namespace tracer
