// The vocabulary shared by every curve of the trace module: how to integrate (TraceOptions)
// and what comes back (TracedCurve, StopReason).
//
// Every curve is an explicit first-order ODE x'(s) = V(x) from an initial point, integrated
// with Dormand-Prince 4(5) (Boost.Odeint) with step control and dense output; s is the arc
// length on the surface unless a curve says otherwise.
#pragma once

#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "tracer/core/types.h"

namespace tracer {

// Why a traced curve ended.
enum class StopReason {
  Boundary,    // left the parameter domain (or the box); the last point is on the boundary
  Closed,      // came back to its start; the last point is the start itself
  Length,      // reached TraceOptions::maxLength (or the curve's own length)
  Event,       // the user stopping function changed sign; the last point is on its zero
  MaxSteps,    // the step-count guard
  Singular,    // the direction field vanished (a tangency or a degenerate parametrisation)
  Stationary,  // a gradient flow reached a stationary point (its field vanished)
  NoHelix,     // a helix reached a point where its discriminant is negative
  Converged,   // a search (closest point, initial point) converged
};

// 'boundary', 'closed', 'length', 'event', 'max_steps', 'singular', 'stationary', 'no_helix',
// 'converged'.
const char* stopName(StopReason reason);

struct TraceOptions {
  double absTol = 1e-10;  // Dormand-Prince absolute error tolerance per step
  double relTol = 1e-10;  // ... and relative
  double maxStep = 0;     // largest step (arc length); 0: the surface size / 32
  // Stop after this length, per direction of a two-sided trace.
  double maxLength = std::numeric_limits<double>::infinity();
  int maxSteps = 20000;        // guard: at most this many steps per direction
  double closeTol = 1e-7;      // closing on the start: distance relative to the size
  bool bothDirections = true;  // an open curve is traced backward from its start too
  int grid = 32;               // seed grid per parameter direction (components without a start)
  // The user's stopping function of the 3D point: the curve stops where it changes sign.
  std::function<double(const Vec3&)> stop;
  // A box for curves of implicit surfaces only (unbounded planes, cylinders, cones); unused
  // when boxMin > boxMax in any coordinate (the default).
  Vec3 boxMin = Vec3::Constant(1), boxMax = Vec3::Constant(-1);
  bool hasBox() const { return (boxMin.array() <= boxMax.array()).all(); }
};

// A traced curve, in the order it was traced. uv holds the surface parameters (of the first
// surface for intersections); uvB those of the second surface of a parametric/parametric
// intersection. Both are empty where there is no parametric surface.
struct TracedCurve {
  std::vector<Vec3> points;
  std::vector<Vec2> uv, uvB;
  double length = 0;                            // arc length on the surface (3D)
  StopReason stop = StopReason::MaxSteps;       // why the end (last point) stopped
  StopReason startStop = StopReason::MaxSteps;  // why the beginning stopped (two-sided traces;
                                                // equals stop for one-sided and closed ones)
  bool closed = false;                          // the last point is the first
  std::string stopString() const { return stopName(stop); }
};

}  // namespace tracer
