// Tracking the triple points of three deforming surfaces A, B, C over time (paper §5.2,
// FORMULATION §7): seeds at the first time (triple_seed.h), pair events over the whole run
// (triple_events.h), and marching along the curve of triple points (triple_march.h) from frame
// to frame, with each event applied at its exact time.
//
// Frames at an event's exact time: after a creation they hold the new pair as two coincident
// points; after an annihilation they no longer hold it. Within a short window around each event
// (where the pair's points are closer than `eventRadius`) the pair is computed from the
// osculating parabola and refined by Newton at the frame's time instead of being marched.
//
// Limits: triple points that cross the boundary of an open face leave the result (an event of
// kind 'triple_exit' at the last time marched inside, not the exact crossing time); triple
// points entering through a boundary are not found. Degenerate contacts (the curve of triple
// points tangent to a time level to higher order, or two surfaces tangent at a triple point)
// throw DegenerateGeometry.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "tracer/triple/triple_events.h"
#include "tracer/triple/triple_march.h"
#include "tracer/triple/triple_seed.h"

namespace tracer {

struct TripleTrackOptions {
  SolverOptions solver;           // the subdivision solver (seeds and events)
  double tolerance = 1e-13;       // Newton residual of every reported point, relative to size
  TripleMarchOptions march;       // marching between frames (its tolerance is set from ours)
  double eventRadius = 1e-3;      // pair windows: half-distance of a pair's points, relative to size
  bool events = true;             // false: no pair events (the points are only marched)
};

// One triple point event of a run. Kinds: 'triple_create', 'triple_annihilate' (in the direction
// the run's time goes), 'triple_exit' (the point left an open face) and 'degenerate' (where
// [N N^ N~] = 0 and its derivative along T vanish too: the points are marched up to a moment
// before it and found afresh by the seed search a moment after it; a point that cannot be
// marched across is replaced by a new one, ids[0] and ids[1] counting the points dropped and
// added).
struct TripleTrackEvent {
  std::string kind;
  double time = 0;
  TriplePoint point;       // where it happened (uvs on A, B, C and the 3D point)
  int ids[2] = {-1, -1};   // the points created or removed (the second is -1 for an exit)
};

struct TripleFrame {
  double time = 0;
  std::vector<TriplePoint> points;
};

struct TripleTrackStats {
  long seeds = 0;            // triple points found at the first time
  TripleSolveStats seedSolve, eventSolve;
  TripleMarchStats march;
  double seedSeconds = 0, eventSeconds = 0, marchSeconds = 0;
};

struct TripleTrackResult {
  std::vector<TripleFrame> frames;      // one per requested time
  std::vector<TripleTrackEvent> events; // in the order they happened
  std::vector<TripleEvent> pairEvents;  // every pair event found in the run's interval (sorted by time)
  TripleTrackStats stats;
};

// progress(done, total, time) after each frame; return false to cancel (Cancelled thrown).
using TripleProgress = std::function<bool(int, int, double)>;

class TripleTracker {
 public:
  // Throws InvalidInput for a null surface.
  TripleTracker(std::shared_ptr<const DeformingSurface> a, std::shared_ptr<const DeformingSurface> b,
                std::shared_ptr<const DeformingSurface> c, TripleTrackOptions options = {});

  const TripleSurfaces& surfaces() const { return surfaces_; }
  const TripleTrackOptions& options() const { return options_; }

  // Frames at `times` (monotone: all increasing or all decreasing; repeats allowed). Throws
  // InvalidInput for empty, non-finite or non-monotone times.
  TripleTrackResult run(const std::vector<double>& times, const TripleProgress& progress = {}) const;

 private:
  TripleSurfaces surfaces_;
  TripleTrackOptions options_;
};

// One-off use: TripleTracker(a, b, c, options).run(times).
TripleTrackResult trackTriplePoints(std::shared_ptr<const DeformingSurface> a,
                                    std::shared_ptr<const DeformingSurface> b,
                                    std::shared_ptr<const DeformingSurface> c,
                                    const std::vector<double>& times,
                                    const TripleTrackOptions& options = {});

}  // namespace tracer
