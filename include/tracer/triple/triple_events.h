// Pair events of triple points: a pair of triple points is created or annihilated where the
// time t is extremal along the curve T of triple points in R^7, i.e. where [N N^ N~] = 0 (the
// intersection curve of two surfaces touches the third). The 7 equations X^ = X, X~ = X,
// [N N^ N~] = 0 in the 7 unknowns (s, s^, s~, t) are solved by the subdivision solver on
// their Bernstein forms over the time interval (triple_system.h), then polished by Newton.
//
// Local shape (paper eq. 5.3): along T, with the tangent T of triple_point.h, the height is
// t = t_e + 1/2 g sigma^2 + O(sigma^3), g = grad([N N^ N~]) . T, so at t_e + dt the pair is
// y(+-) ~ p +- sqrt(2 dt / g) T. g > 0: t is minimal on T, a pair is created as time runs
// forward; g < 0: a pair is annihilated.
#pragma once

#include <array>
#include <vector>

#include "tracer/solver/subdivision.h"
#include "tracer/triple/triple_point.h"
#include "tracer/triple/triple_system.h"

namespace tracer {

struct TripleEvent {
  TriplePoint point;  // where the two triple points coincide, at the event time point.t
  TripleVector tangent = TripleVector::Zero();  // T there (its t-component ~ 0)
  double curvature = 0;    // g = grad([N N^ N~]) . T: d2t/dsigma2 along T
  bool certified = false;  // the solver proved the root unique in its box
  // g = 0 too: no generic pair event (T has an inflexion in t there, or worse); the tracker
  // reports it as 'degenerate' and finds the triple points after it afresh.
  bool degenerate = false;
  // True if a pair appears there when time increases.
  bool createsForward() const { return curvature > 0; }
};

struct TripleEventOptions {
  SolverOptions solver;        // the subdivision solver's options
  double tolerance = 1e-13;    // Newton residual, relative to size()
  double mergeDistance = 1e-8; // events this close in 3D (relative to size()) and time are one
};

// Every pair event with t in [min(t0,t1), max(t0,t1)], sorted by time; roots where g = 0 too
// are marked degenerate.
std::vector<TripleEvent> findTripleEvents(const TripleSurfaces& s, double t0, double t1,
                                          const TripleEventOptions& options = {},
                                          TripleSolveStats* stats = nullptr);

// The two triple points of the pair of event e at time t (on the side of e where they exist:
// (t - t_e) g > 0), from the osculating parabola, refined by Newton at fixed t. Throws
// InvalidInput on the wrong side, NotConverged if Newton fails or both land on one point.
std::array<TriplePoint, 2> eventPair(const TripleSurfaces& s, const TripleEvent& e, double t,
                                     double tolerance);

// The time offset from e at which the pair's points are `radius` apart from e in 3D (by the
// parabola): |dt| = g sigma^2 / 2 with sigma |dP/dsigma| = radius.
double eventTimeScale(const TripleSurfaces& s, const TripleEvent& e, double radius);

}  // namespace tracer
