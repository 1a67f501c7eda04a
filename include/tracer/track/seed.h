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
  // Snapshots of the faces at t (DeformingSurface::snapshot) whose fit missed its tolerance:
  // the finest fit was intersected instead (a fallback, counted; the seeds are refined onto
  // the exact surfaces all the same, so only a curve smaller than the miss could be lost).
  int looseSnapshots = 0;
  // True if nothing failed: every seed's curve is in the result.
  bool complete() const { return (!intssFailed || solverBackup) && failedMarches == 0; }
};

// @return the curves at time t, each resampled to `march.spacing`.
std::vector<Loop> seedLoops(const IntersectionPair& pair, double t, const MarchOptions& march,
                            const SeedOptions& options = {}, SeedReport* report = nullptr);

// Does the curve `loop` (of `pair` at time t) pass within `tolerance` of q? Exact, not a
// bound from the samples: q near a chord (a, b) is compared with the curve's own point in the
// plane through q across the chord (Newton from between a and b, refined to 1e-3 tolerance).
// A bound from the chord's sagitta (length x turning / 8) is wrong both ways where the curve
// bends in an S between two samples (their tangents parallel): a seed on the curve 1.4e-3 off
// a chord was taken for another curve and marched it twice (bicubic_sheet seed 36; rigid_tool
// seed 0: 8.6e-5 off a 0.16 chord), and a point on the chord 0.28 off the curve would pass. Where the refinement fails for a chord,
// that chord falls back to the sagitta bound.
bool loopCovers(const IntersectionPair& pair, double t, const Loop& loop, const Vec3& q, double tolerance);

}  // namespace tracer
