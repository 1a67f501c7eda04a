// Marching along the intersection curve of two surfaces frozen at time t: the classical
// predictor (a step along the tangent N x N^) and corrector (Newton on the plane normal to the
// step). Tracer uses it once per loop at the start time, to turn one seed point into a whole
// loop, so that a static intersection that misses a piece of a loop cannot lose it.
#pragma once

#include "tracer/track/loop.h"

namespace tracer {

struct MarchOptions {
  SpacingOptions spacing;     // step lengths follow maxSpacing and maxTurning
  double tolerance = 1e-7;    // corrector tolerance on |X^ - X|
  int maxSteps = 200000;      // guard against a curve that never closes
};

// Traces the whole curve through `start`: a closed loop, or an open segment that runs from
// one boundary to another (its ends are the exact end points on the boundary curves, with
// `Loop::ends` saying which).
// Throws NotConverged if the corrector fails even with tiny steps.
Loop marchCurve(const IntersectionPair& pair, double t, const Sample& start,
                const MarchOptions& options);

// Marches from `start` along sign * tangent until one of `targets` lies just ahead on a curve
// running along (returns its index; the start itself counts once two steps are made), or
// until the curve leaves a face (returns -1; the last sample of `path` is then the exact end
// point on the boundary, and `exit`, if given, says which boundary). Appends the samples after
// `start` and before the target to `path`. Throws NotConverged if the end point cannot be solved.
int marchToTargets(const IntersectionPair& pair, double t, const Sample& start, double sign,
                   const std::vector<Sample>& targets, const MarchOptions& options,
                   std::vector<Sample>& path, CurveEnd* exit = nullptr);

}  // namespace tracer
