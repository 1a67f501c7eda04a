// Marching a triple point along the curve T of triple points in R^7 to a requested time:
// predictor along the tangent normalised to unit t-speed, dy/dt = T / T[6] (Heun's second-
// order scheme), corrector Newton at fixed t, with step control on the corrector's distance.
//
// Each step keeps the sign of T[6] = [N N^ N~]: the two points of a pair near its event have
// opposite signs, so a step that would jump onto the partner is rejected. The caller stops short
// of pair events (triple_events.h), where T[6] = 0 and the unit-t-speed field blows up.
#pragma once

#include "tracer/triple/triple_point.h"

namespace tracer {

struct TripleMarchOptions {
  double tolerance = 1e-13;      // Newton residual of each corrected point, relative to size()
  double stepError = 1e-5;       // accepted predictor-to-corrector distance in 3D, relative to size()
  double maxParameterStep = 0.1; // largest parameter change per step, relative to each box's extent
  double maxStep = 0.25;         // largest time step (absolute)
  double minStep = 1e-13;        // below this time step: NotConverged
  int maxSteps = 100000;         // a guard
};

struct TripleMarchStats {
  long steps = 0;      // accepted steps
  long rejected = 0;   // rejected steps (halved)
  long newtonIterations = 0;
};

enum class TripleMarchStatus {
  Reached,     // the point is at tTarget
  LeftDomain,  // it left a face's parameter box (an open face's boundary); y is the last point inside
};

// Marches y (a triple point, y(6) its time) to tTarget (either direction). Throws
// NotConverged when the step falls below minStep (a singular point on the way).
TripleMarchStatus marchTriplePoint(const TripleSurfaces& s, TripleVector& y, double tTarget,
                                   const TripleMarchOptions& options = {},
                                   TripleMarchStats* stats = nullptr);

}  // namespace tracer
