// Initial loops at the start time: OCCT's GeomAPI_IntSS on the two surfaces frozen at t0
// gives seed points, each refined onto the exact intersection; from every seed that no loop
// covers yet, the whole curve is marched (march.h). IntSS may return a loop with a piece
// missing, or one loop in several pieces across the seams; marching makes every seeded curve
// close on itself or end on a boundary regardless. The boundary curves of both faces are
// intersected with the other face too (GeomAPI_IntCS), and those points seed first: every
// open segment ends there, however short it is (a segment across a corner).
#pragma once

#include <vector>

#include "tracer/track/loop.h"
#include "tracer/track/march.h"

namespace tracer {

struct SeedOptions {
  double intssTolerance = 1e-7;  // tolerance passed to GeomAPI_IntSS
  int pointsPerLine = 12;        // seed points taken from each IntSS line
};

struct SeedReport {
  int intssLines = 0;    // lines GeomAPI_IntSS returned
  int seedPoints = 0;    // refined seed points
  int marched = 0;       // curves traced from them
};

// @return the curves at time t, each resampled to `march.spacing`.
std::vector<Loop> seedLoops(const IntersectionPair& pair, double t, const MarchOptions& march,
                            const SeedOptions& options = {}, SeedReport* report = nullptr);

// Distance-based test: does the curve `loop` pass through q (within its chord sagitta)?
bool loopCovers(const Loop& loop, const Vec3& q, double tolerance);

}  // namespace tracer
