// Tracking the intersection curves of two deforming surfaces through time (paper §2):
// loops are seeded at t0 (seed.h), then every sample evolves along the evolution vector field
// and is refined onto the exact intersection at each new time; loops are resampled after each
// step, and the time step adapts to the refinement effort and to failures.
//
// `Tracker` is the stateful object for repeated runs on one pair; `track()` is the one-off.
//
// Topological events: the transition points in [t0, t1] are found first (transition.h); the
// run evolves to just before each, applies it (events.h: a loop is created or removed, or two
// arcs are cut out and the exact curves re-marched across the saddle), and goes on from just
// after it. The offset dt_p from the event shrinks so that no frame falls inside.
//
// Open faces (paper §5.1): segments end on the faces' boundary curves (boundary.h); their end
// points evolve along I's boundary (boundary_end.h), and the boundary events (tangency points
// and corners, boundary_transition.h) are applied like the interior ones: evolve to just
// before, cut the curves around the point, evolve across, and re-join the cut ends by marching
// the exact curves, into another cut end or out to an exact end point on the boundary; a
// segment born at the boundary is marched from its new end points.
//
// Degenerate transition points (parabolic and worse, contacts along a curve or over an area:
// degenerate.h) are applied by seeding the curves afresh just after them, and reported as
// 'degenerate' events.
//
// Reliability: a valid input never raises. Where a surgery fails (its marching does not
// converge, more arcs than it can join pass near the point) it is tried again closer to
// the event; where that fails too, or where the curves after it are not as many as the
// event's kind says, the curves are seeded afresh just after the event (`Event::reseeded`,
// counted in TrackStats::fallbacks). An evolution that fails between events (a transition the
// search missed) is recovered by seeding afresh at its target time; a transition search that
// fails leaves the run to seed every frame afresh. A frame whose curves the tracker cannot
// vouch for (a reseed whose count disagrees with the events or with the curves before it, an
// incomplete seeding) has `Frame::verified` false; until two seedings agree again, every
// frame is seeded afresh. Two static faces are tracked too: the same curves at every time.
#pragma once

#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "tracer/track/boundary_transition.h"
#include "tracer/track/loop.h"
#include "tracer/track/seed.h"
#include "tracer/track/transition.h"

namespace tracer {

struct TrackOptions {
  double tolerance = 1e-7;             // every reported sample has |X^ - X| below this
  EvolutionField field = EvolutionField::Zeta;  // evolution vector field (paper §2)
  SpacingOptions spacing{-1, -1, 0.2, 8};        // maxSpacing/minSpacing <= 0: size / 20, / 200
  double maxStep = 0;                  // largest time step; 0: |t1 - t0| / 100, at most 5 frames
  double minStep = 0;                  // smallest before giving up; 0: |t1 - t0| * 1e-12
  int maxRefineIterations = 6;         // a step whose refinement needs more is retried smaller
  long maxRejectedSteps = 400;         // per evolution between events: past it, seed afresh
  int parallelThreshold = 256;         // evolve samples in parallel (TBB) from this many on
  SeedOptions seed;                    // options of the seeding at t0
  bool events = true;                  // find and apply transition events
  TransitionOptions transitions;       // options of the transition-point solver
  double eventRadius = 0.02;           // surgery radius around an event, relative to the size
  bool boundaries = true;              // find and apply boundary events (open faces)
  bool fallback = true;                // reseed where a surgery fails (false: throw, for tests)
  // Dense output: a frame that falls inside an evolution step (between events) is made from the
  // step's two ends (each sample's parameters interpolated by its velocity, then refined onto
  // the exact intersection at the frame's time) instead of being stepped to. Frames closer
  // together than the step then cost a refinement each, not a step. False: every frame is
  // stepped to (the evolution's steps depend on the frames).
  bool denseFrames = true;
};

// A topological event, in the direction the run goes. Kinds:
//   interior transitions: 'create', 'annihilate', 'split', 'merge' (of closed loops; 'switch'
//     where two arcs exchange partners without changing the count);
//   boundary tangencies: 'boundary_create' (a short segment appears at a boundary curve),
//     'boundary_annihilate' (one vanishes there), 'boundary_split' (an arc touching the
//     boundary parts into two segment ends), 'boundary_merge' (two ends meet and join),
//     'loop_opens' (the split of a closed loop: it becomes a segment), 'segment_closes' (the
//     merge of a segment's own two ends: it becomes a loop);
//   corners: 'vertex_create', 'vertex_annihilate' (a segment born or dying at an extreme
//     corner), 'vertex_jump' (an end passes from one boundary curve to the next); the same
//     kinds where a boundary curve of A crosses one of B on the intersection (side 2);
//   apexes (boundary_transition.h: the other face through a cone's apex, side the cone's,
//     boundary "apex", detail "apex"): 'create', 'annihilate' (a loop round the apex),
//     'apex_pass' (arcs jump across it, the count unchanged); applied by surgery (applyApex)
//     where it is alone, else (with the events within its offset, a saddle beside it, or
//     where the surgery fails) by seeding afresh just after it, the frames vouched for where
//     the fresh count is what the kinds say;
//   degenerate transitions: 'degenerate' (a parabolic point, a monkey saddle, a contact along a
//     curve or over an area: the curves are seeded afresh just after it, `detail` says what is
//     known of it).
struct Event {
  std::string kind;
  double time = 0;
  Vec3 point = Vec3::Zero();
  Vec2 uvA = Vec2::Zero(), uvB = Vec2::Zero();
  double offset = 0;  // dt_p: the loops were cut or built at time +-offset from the event
  int side =
      -1;  // boundary events: whose boundary (0: A, 1: B, 2: where A's meets B's); -1 interior
  std::string boundary;  // boundary events: the curve ("u0", ...) or corner ("u0v1") name
  // 'degenerate' events (degenerate.h): what happened, as far as it is known: 'create',
  // 'annihilate' (an extremum of higher order), 'split', 'merge', 'switch' (a degenerate
  // saddle), 'no_change' (one arc through the point: a cusp of the height), 'monkey_saddle'
  // (three arcs through one point), 'saddle_<k>' (k arcs),
  // 'contact_curve', 'contact_area' (a root set of dimension 1 or 2), or 'unknown'.
  std::string detail;
  int branches = -1;   // arcs x 2 through an isolated point at the event time; -1 unknown or a set
  int dimension = 0;   // 0: an isolated point; 1, 2: a contact along a curve, over an area
  Vec3 extentLo = Vec3::Zero(), extentHi = Vec3::Zero();  // a set's bounding box (its points found)
  int curvesBefore = -1, curvesAfter = -1;  // the pair's curves just before and just after
  // The surgery failed or left a count the kind does not explain: the curves just after the
  // event were seeded afresh (the kind then comes from the point's classification alone).
  bool reseeded = false;
};

struct Frame {
  double time = 0;        // the time asked for
  std::vector<Loop> loops;
  // The time the loops are exact at: `time`. (Only where the picture at an event's very time
  // is not made, see curvesAtEvents, a frame there shows the curves just after the event, at
  // time + offset in the run's direction.)
  double sampleTime = 0;
  // False where the tracker cannot vouch for the loops: a reseed after an event found a
  // count the events do not explain, or a seeding could not march one of its curves.
  bool verified = true;
  // Isolated points of the intersection: at a creation or annihilation at the frame's very
  // time, the contact point itself (the curve there is that point, no loop).
  std::vector<Vec3> points;
};

struct TrackStats {
  long steps = 0;              // accepted evolution steps
  long rejectedSteps = 0;      // steps retried with a smaller dt
  long samplesEvolved = 0;     // sample updates in accepted steps
  // Of those, the interior samples whose velocity was evaluated at the step's start: the others
  // reuse the one their previous step's refinement ended with (Loop::motion).
  long velocitiesEvaluated = 0;
  long refineIterations = 0;   // Gauss-Newton iterations in accepted steps
  long inserted = 0, deleted = 0;  // resampling
  long denseFrames = 0;        // frames refined from inside a step (TrackOptions::denseFrames)
  // Pole points (pole_transition.h): curves passing over a pole (no event), and tangent pole
  // points the interior search had found too (kept once).
  long polePasses = 0, poleDuplicates = 0;
  // Edges found lying on the other face at one instant (boundary_transition.h, EdgeContact),
  // applied as degenerate contacts (the curves seeded afresh after them).
  int edgeContacts = 0;
  // Frames within an event's offset on its loop's side (just after a creation, just before an
  // annihilation), whose loop is the quadric's contour (Tracker::curvesNearExtremum).
  int nearEventFrames = 0;
  // Frames at an event's very time made from the curves just after it, refined back to that
  // time (Tracker::curvesRefinedBack: a degenerate contact, a re-join that failed).
  int refinedBackFrames = 0;
  SeedReport seed;
  // Fallbacks (each the exception, not the rule): events applied by seeding afresh after
  // their surgery failed; surgeries that succeeded on a later, closer try; evolutions
  // between events recovered by seeding afresh at their target; frames seeded afresh because
  // no transition search could be made; frames not vouched for.
  int fallbacks = 0;
  int retries = 0;
  int evolutionReseeds = 0;
  int seededFrames = 0;        // (also those seeded while the tracker could not vouch)
  int unverifiedFrames = 0;
  // Curves of no extent (every sample at one point) dropped from frames, which are then not
  // vouched for (none is expected: each was a curve the surgery had lost).
  int degeneratePieces = 0;
  // Seedings that intersected a snapshot fitted above its tolerance (SeedReport::looseSnapshots).
  int snapshotFallbacks = 0;
  std::vector<std::string> fallbackReasons;  // one line per fallback: what failed, where
  // CPU seconds (the process's, every thread) of the run's phases (profiling figures): the
  // transition search, the boundary point search, every seeding (at t0, reseeds, after
  // degenerate events), every evolution (between frames and across events), and the whole
  // run; the rest of `run` is event surgery (cutting, marching the re-joins) and the frames.
  double searchSeconds = 0, boundarySeconds = 0, seedSeconds = 0, evolveSeconds = 0, runSeconds = 0;
  double meanRefineIterations() const {
    return samplesEvolved ? double(refineIterations) / samplesEvolved : 0;
  }
};

struct TrackResult {
  std::vector<Frame> frames;
  std::vector<Event> events;
  std::vector<TransitionPoint> transitions;  // every transition point in [t0, t1]
  std::vector<BoundaryPoint>
      boundaryPoints;  // every boundary tangency and corner point in [t0, t1]
  TrackStats stats;
};

// Progress: called after each frame with (frames done, frames total, time); return false to
// cancel (the run then throws Cancelled).
using ProgressCallback = std::function<bool(int, int, double)>;

class Tracker {
 public:
  // Throws InvalidInput for t1 == t0 or non-finite times. Two static faces are valid: every
  // frame then holds the same curves.
  Tracker(std::shared_ptr<const DeformingSurface> a, std::shared_ptr<const DeformingSurface> b,
          double t0, double t1, TrackOptions options = {});

  // Frames at `times`, which must lie in [t0, t1] and run from t0 towards t1 (non-strictly).
  TrackResult run(const std::vector<double>& times, const ProgressCallback& progress = {}) const;

  // `frames` evenly spaced times from t0 to t1 inclusive (frames >= 1; one frame is t0).
  std::vector<double> evenTimes(int frames) const;

  const IntersectionPair& pair() const { return *pair_; }
  std::shared_ptr<const IntersectionPair> pairPtr() const { return pair_; }
  const TrackOptions& options() const { return options_; }
  double t0() const { return t0_; }
  double t1() const { return t1_; }

 private:
  // Frames passed on the way by evolve(): their times (strictly between the start and the
  // target, in the run's direction) and, appended in order, the loops made at each of them
  // (dense output). A frame whose refinement fails is stepped to instead. On an exception, the
  // frames made so far are in `loops` (a prefix of `times`).
  struct PassedFrames {
    std::vector<double> times;
    std::vector<std::vector<Loop>> loops;
  };
  // Advances `loops` from t to target; updates the adaptive step h. Steps never exceed half the
  // time to the nearest transition point, where sample velocities grow without bound, except
  // `crossing` (to `crossingLast` for a group): the events being applied, whose singular parts
  // have been cut out of the loops. With `passed`, makes its frames on the way.
  void evolve(std::vector<Loop>& loops, double& t, double target, double& h, TrackStats& st,
              double crossing = std::numeric_limits<double>::quiet_NaN(),
              double crossingLast = std::numeric_limits<double>::quiet_NaN(),
              PassedFrames* passed = nullptr) const;
  // The parameter velocities (ds, ds^) of the samples of `loops` at t: the one the step found
  // there (Loop::motion) where it used the options' field, else both surfaces evaluated; NaN
  // where a sample has none (a singular point, an end on a boundary curve, a sample the step
  // did not predict).
  std::vector<std::vector<Velocity>> velocitiesAt(const std::vector<Loop>& loops, double t) const;
  // The loops at tf, inside the step from `before` at t to `after` at t + dt (the same samples:
  // `after` before trimming and resampling, with its velocities `atEnd` at t + dt): each
  // sample's parameters interpolated (cubic Hermite with the velocities at both ends, where it
  // has them), then refined onto the intersection at tf. False if a sample does not refine,
  // leaves the faces, or the order of the samples folds.
  bool interpolateLoops(const std::vector<Loop>& before, const std::vector<Loop>& after,
                        const std::vector<std::vector<Velocity>>& atEnd, double t, double dt, double tf,
                        std::vector<Loop>& out) const;
  // One step of every sample from t to t + dt; false if any sample fails.
  // `evaluated` counts the samples whose velocity had to be evaluated (none kept for them).
  bool stepAll(std::vector<Loop>& loops, double t, double dt, long& iterations, long& evaluated) const;
  // The curves at the very time te of a group of events, from the loops just before it (at t,
  // the group's offset before it): the curves away from the events' points evolved to te, the
  // parts cut out round the points re-joined by marching at te (the arcs through a saddle, an
  // end's contact with an edge); a point-like event (a creation or annihilation of a loop or a
  // segment) adds its point to out.points. False where that cannot be made (a re-join that
  // does not converge).
  bool curvesAtEvents(const std::vector<const TransitionPoint*>& interior,
                      const std::vector<const BoundaryPoint*>& boundary, double offset,
                      std::vector<Loop> loops, double t, double te, TrackStats& st, Frame& out) const;
  // The curves at an event's very time te, where curvesAtEvents cannot make them (a degenerate
  // contact, whose local picture is not known; a re-join that fails): the curves just after
  // the event (`loops`) refined back onto the intersection at te, sample by sample, the ends
  // of segments on their boundary curves. With `contact` (the group holds a degenerate
  // contact), a curve drawn back onto a tangential contact gives its samples to out.points:
  // the contact set at te, whose curves after it are born there. False where a sample does
  // not refine or moves by more than the largest spacing, where two curves come to lie on
  // each other, or where a curve turns tangential without `contact`.
  bool curvesRefinedBack(std::vector<Loop> loops, double te, bool contact, Frame& out) const;
  // The curves at a frame time tf within the surgery offset of the extremum p, on the side
  // where its loop exists (just after a creation, just before an annihilation), from the loops
  // at t (the offset before p): the others evolved to tf, p's own loop (taken out where it is
  // there) made anew as the quadric's contour at tf (quadricLoop). So small a loop has the
  // surfaces nearly tangent all along it, where neither a march nor the evolution follows it.
  // False where that cannot be made.
  bool curvesNearExtremum(const TransitionPoint& p, double offset, std::vector<Loop> loops, double t, double tf,
                          TrackStats& st, Frame& out) const;
  // Applies the event at p: loops at t = p.t - dir offset on entry, at p.t + dir offset on exit.
  Event applyEvent(const TransitionPoint& p, double offset, std::vector<Loop>& loops, double& t,
                   double& h, TrackStats& st) const;
  // Applies boundary events at (nearly) one time together; loops at group.front()->t - dir
  // offset on entry, at group.back()->t + dir offset on exit. One event per point.
  std::vector<Event> applyBoundaryEvents(const std::vector<const BoundaryPoint*>& group,
                                         double offset, std::vector<Loop>& loops, double& t,
                                         double& h, TrackStats& st) const;
  // Applies an apex point by surgery (its kind: apexKind): a loop born round the apex is
  // marched from a point near it just after, a loop dying there is removed, arcs passing over
  // it are cut out of a disk round it and re-joined on its other side; the other curves evolve
  // across. Loops at p.t - dir offset on entry, at p.t + dir offset on exit. Throws
  // NotConverged where it cannot (the tracker then seeds afresh after it).
  void applyApex(const BoundaryPoint& p, double offset, std::vector<Loop>& loops, double& t, double& h,
                 TrackStats& st) const;
  // Drops the samples of open curves that left the faces after a step (beyond a moving end);
  // throws where a curve left them elsewhere (a missed event).
  void trimToDomains(std::vector<Loop>& loops, double t) const;
  // The events of a group applied without surgery (the curves were seeded afresh after it):
  // kinds from the points' classification alone, `reseeded` set.
  std::vector<Event> eventsWithoutSurgery(const std::vector<const TransitionPoint*>& interior,
                                          const std::vector<const BoundaryPoint*>& boundary,
                                          double offset, int before, int after) const;

  std::shared_ptr<const IntersectionPair> pair_;
  double t0_, t1_;
  TrackOptions options_;
  mutable std::vector<double> transitionTimes_;  // of the current run, for step control
  // The current run's largest time step: options_.maxStep, or where that was left to the
  // tracker (0), also no longer than kFramesPerStep frame spacings (see run()).
  mutable double maxStep_ = 0;
  bool autoMaxStep_ = false;
};

TrackResult track(std::shared_ptr<const DeformingSurface> a, std::shared_ptr<const DeformingSurface> b,
                  double t0, double t1, int frames, const TrackOptions& options = {});

}  // namespace tracer
