// Initial loops at the start time: OCCT's GeomAPI_IntSS on the two surfaces frozen at t0
// gives seed points, each refined onto the exact intersection; from every seed that no loop
// covers yet, the whole curve is marched (march.h). IntSS may return a loop with a piece
// missing, or one loop in several pieces across the seams; marching makes every seeded curve
// close on itself or end on a boundary regardless. The boundary curves of both faces are
// intersected with the other face too (GeomAPI_IntCS), and those points seed first: every
// open segment ends there, however short it is (a segment across a corner). A grid of seeds
// on both faces, refined onto the intersection, backs IntSS up (it misses small loops).
#pragma once

#include <vector>

#include "tracer/track/loop.h"
#include "tracer/track/march.h"

namespace tracer {

struct SeedOptions {
  double intssTolerance = 1e-7;  // tolerance passed to GeomAPI_IntSS
  int pointsPerLine = 12;        // seed points taken from each IntSS line
  // Grid seeds (the backstop for curves IntSS misses): nodes of a grid on each face at 4 per
  // Bezier patch and direction, at least gridLeast and at most gridMost per direction.
  bool grid = true;
  int gridLeast = 40, gridMost = 120;
};

struct SeedReport {
  int intssLines = 0;    // lines GeomAPI_IntSS returned
  int seedPoints = 0;    // refined seed points
  int marched = 0;       // curves traced from them
  int gridPoints = 0;    // refined grid seeds among the seed points
  int gridCurves = 0;    // curves traced from grid seeds: the ones OCCT's seeds missed
  bool intssFailed = false;  // GeomAPI_IntSS failed (the grid's and the boundaries' seeds only)
  // IntSS failed and the subdivision solver's seeds (solver_seeds.h) were found instead
  // (solverPoints of them), which reach every component.
  bool solverBackup = false;
  int solverPoints = 0;
  int failedMarches = 0;     // seeds whose curve could not be marched, on no curve marched
  int specks = 0;  // tiny curves round a contact point, no deeper than the tolerance: dropped
  // True if nothing failed: every seed's curve is in the result.
  bool complete() const { return (!intssFailed || solverBackup) && failedMarches == 0; }
};

// @return the curves at time t, each resampled to `march.spacing`.
std::vector<Loop> seedLoops(const IntersectionPair& pair, double t, const MarchOptions& march,
                            const SeedOptions& options = {}, SeedReport* report = nullptr);

// Distance-based test: does the curve `loop` pass through q (within its chord sagitta)?
bool loopCovers(const Loop& loop, const Vec3& q, double tolerance);

// The same, and where q lies near a chord but outside its sagitta (the arc between two samples
// whose tangents agree can still bend away from the chord and back), the exact curve between
// the chord's samples at time t, refined on the plane through q across the chord, passes
// within `tolerance` of q.
bool loopCovers(const IntersectionPair& pair, double t, const Loop& loop, const Vec3& q, double tolerance);

}  // namespace tracer
