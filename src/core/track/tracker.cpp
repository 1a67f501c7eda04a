// Tracker, scheduling: the transition and boundary points of the run, their offsets, seeding,
// and the order in which evolution (tracker_evolution.cpp) and event surgery
// (tracker_surgery.cpp) are applied between the frames.
#include "tracer/track/tracker.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "tracer/core/error.h"
#include "tracer/track/degenerate.h"
#include "tracer/track/events.h"

namespace tracer {

Tracker::Tracker(std::shared_ptr<const DeformingSurface> a, std::shared_ptr<const DeformingSurface> b,
                 double t0, double t1, TrackOptions options)
    : pair_(std::make_shared<IntersectionPair>(std::move(a), std::move(b))),
      t0_(t0),
      t1_(t1),
      options_(options) {
  if (!std::isfinite(t0) || !std::isfinite(t1)) throw InvalidInput("Tracker: t0 and t1 must be finite");
  if (t0 == t1) throw InvalidInput("Tracker: t1 == t0; the time range is empty");
  if (!(options_.tolerance > 0) || !std::isfinite(options_.tolerance))
    throw InvalidInput("Tracker: the tolerance must be positive");
  if (pair_->a().isStatic() && pair_->b().isStatic())
    throw InvalidInput("Tracker: both fields are static, so nothing deforms; give one a motion");
  SpacingOptions& sp = options_.spacing;
  if (!(sp.maxSpacing > 0)) sp.maxSpacing = pair_->size() / 20;
  if (!(sp.minSpacing > 0)) sp.minSpacing = sp.maxSpacing / 10;
  if (!(sp.maxTurning > 0) || sp.minSpacing >= sp.maxSpacing)
    throw InvalidInput("Tracker: spacing bounds need 0 < minSpacing < maxSpacing and maxTurning > 0");
  const double range = std::abs(t1 - t0);
  if (!(options_.maxStep > 0)) options_.maxStep = range / 100;
  if (!(options_.minStep > 0)) options_.minStep = range * 1e-12;
}

std::vector<double> Tracker::evenTimes(int frames) const {
  if (frames < 1) throw InvalidInput("Tracker: frames must be at least 1");
  std::vector<double> times(frames);
  for (int i = 0; i < frames; ++i) times[i] = frames == 1 ? t0_ : t0_ + (t1_ - t0_) * i / (frames - 1);
  if (frames > 1) times.back() = t1_;
  return times;
}

TrackResult Tracker::run(const std::vector<double>& times, const ProgressCallback& progress) const {
  if (times.empty()) throw InvalidInput("Tracker.run: no times given");
  const double dir = t1_ > t0_ ? 1 : -1;
  const double lo = std::min(t0_, t1_), hi = std::max(t0_, t1_);
  double prev = t0_;
  for (double t : times) {
    if (!std::isfinite(t)) throw InvalidInput("Tracker.run: a time is NaN or infinite");
    if (t < lo || t > hi) {
      std::ostringstream msg;
      msg << "Tracker.run: time " << t << " lies outside [t0, t1] = [" << t0_ << ", " << t1_ << "]";
      throw InvalidInput(msg.str());
    }
    if (dir * (t - prev) < 0) throw InvalidInput("Tracker.run: times must run from t0 towards t1");
    prev = t;
  }

  TrackResult result;
  MarchOptions march;
  march.spacing = options_.spacing;
  march.tolerance = 0.1 * options_.tolerance;  // like evolution: margin below the tolerance
  const double range = std::abs(t1_ - t0_);
  const double atEvent = 1e-12 * range;  // frames this close to an event show the state after it

  // Events strictly inside the run, in its direction: interior transitions and boundary points.
  struct Scheduled {
    double t = 0;
    bool boundary = false;
    size_t index = 0;  // into result.transitions or result.boundaryPoints
  };
  std::vector<Scheduled> events;
  transitionTimes_.clear();
  if (options_.events) {
    result.transitions = findTransitionPoints(*pair_, t0_, t1_, options_.transitions);
    // Steps slow down near the events that are applied (degenerate ones too: degenerate.h).
    for (size_t k = 0; k < result.transitions.size(); ++k) {
      const TransitionPoint& p = result.transitions[k];
      transitionTimes_.push_back(p.t);
      events.push_back({p.t, false, k});
    }
    if (options_.boundaries) {
      // Where the faces touch along a curve or over an area, their boundaries may run inside
      // each other there, where boundary points cannot be classified: the curves are seeded
      // afresh after such a contact anyway, and a curve that later crosses a boundary without
      // an event stops the run (trimToDomains), so nothing goes wrong silently.
      const bool contact = std::any_of(result.transitions.begin(), result.transitions.end(),
                                       [](const TransitionPoint& p) { return p.dimension > 0; });
      try {
        result.boundaryPoints = findBoundaryPoints(*pair_, t0_, t1_, options_.transitions.solver);
      } catch (const DegenerateGeometry&) {
        if (!contact) throw;
        result.boundaryPoints.clear();
      }
      for (size_t k = 0; k < result.boundaryPoints.size(); ++k) {
        transitionTimes_.push_back(result.boundaryPoints[k].t);
        events.push_back({result.boundaryPoints[k].t, true, k});
      }
    }
    std::stable_sort(events.begin(), events.end(),
                     [](const Scheduled& x, const Scheduled& y) { return x.t < y.t; });
    if (dir < 0) std::reverse(events.begin(), events.end());
  }
  // The offset dt_p of each event: from the surgery radius, then small enough that no frame,
  // no other event and no end of the run falls within it.
  const double radius = options_.eventRadius * pair_->size();
  // Events within this fraction of the range of each other are simultaneous.
  constexpr double kSimultaneous = 1e-8;
  // (Events first..last form the group being applied: they do not limit each other.)
  auto offsetFor = [&](size_t k, size_t first, size_t last) {
    const Scheduled& e = events[k];
    double d = 0;
    if (e.boundary)
      d = boundaryOffsetForRadius(result.boundaryPoints[e.index], radius);
    else if (result.transitions[e.index].type == TransitionType::Degenerate)
      d = degenerateOffset(*pair_, result.transitions[e.index], radius, 1e-3 * range);
    else
      d = timeOffsetForRadius(*pair_, result.transitions[e.index], radius);
    auto limit = [&](double other, double fraction) {
      const double gap = std::abs(other - e.t);
      if (gap > atEvent) d = std::min(d, fraction * gap);
    };
    for (double f : times) limit(f, 0.5);
    for (size_t q = 0; q < events.size(); ++q)
      if (q < first || q > last) limit(events[q].t, 0.4);
    limit(t0_, 0.5);
    limit(t1_, 0.5);
    return d;
  };

  // Seeding at an event's time is ill-posed (the curves are degenerate there): seed just
  // before it instead, and apply the event as the run's first step.
  double t = t0_;
  if (!events.empty() && std::abs(events.front().t - t0_) <= atEvent)
    t = t0_ - dir * offsetFor(0, 0, 0);
  std::vector<Loop> loops = seedLoops(*pair_, t, march, options_.seed, &result.stats.seed);
  double h = options_.maxStep;
  const int total = static_cast<int>(times.size());
  size_t next = 0;
  for (int i = 0; i < total; ++i) {
    while (next < events.size() && dir * (events[next].t - times[i]) <= atEvent) {
      // Boundary events at (nearly) the same time, as symmetric faces give, are applied as one
      // group: one cut around all points, one evolution across, one re-join.
      size_t last = next;
      while (events[next].boundary && last + 1 < events.size() && events[last + 1].boundary &&
             std::abs(events[last + 1].t - events[next].t) <= kSimultaneous * range)
        ++last;
      // A degenerate transition seeds the curves afresh after it: the events at (nearly) its
      // time (a cylinder lowered onto a plane touches it along a line whose ends are boundary
      // tangencies) are part of it, and are not applied on their own.
      size_t degenerate = events.size();
      {
        size_t end = next;
        while (end + 1 < events.size() && std::abs(events[end + 1].t - events[next].t) <= kSimultaneous * range)
          ++end;
        for (size_t k = next; k <= end && degenerate == events.size(); ++k)
          if (!events[k].boundary && result.transitions[events[k].index].type == TransitionType::Degenerate)
            degenerate = k;
        if (degenerate < events.size()) {
          last = end;
          const double offset = offsetFor(degenerate, next, last);
          const TransitionPoint& p = result.transitions[events[degenerate].index];
          evolve(loops, t, p.t - dir * offset, h, result.stats);
          result.events.push_back(applyEvent(p, offset, loops, t, h, result.stats));
          next = last + 1;
          continue;
        }
      }
      double offset = 1e300;
      for (size_t k = next; k <= last; ++k) offset = std::min(offset, offsetFor(k, next, last));
      evolve(loops, t, events[next].t - dir * offset, h, result.stats);
      if (!events[next].boundary) {
        result.events.push_back(
            applyEvent(result.transitions[events[next].index], offset, loops, t, h, result.stats));
      } else {
        std::vector<const BoundaryPoint*> group;
        for (size_t k = next; k <= last; ++k)
          group.push_back(&result.boundaryPoints[events[k].index]);
        for (Event& e : applyBoundaryEvents(group, offset, loops, t, h, result.stats))
          result.events.push_back(e);
      }
      next = last + 1;
    }
    if (dir * (times[i] - t) > 0) evolve(loops, t, times[i], h, result.stats);
    result.frames.push_back({times[i], loops, t});
    if (progress && !progress(i + 1, total, times[i])) throw Cancelled("Tracker.run: cancelled");
  }
  return result;
}

TrackResult track(std::shared_ptr<const DeformingSurface> a, std::shared_ptr<const DeformingSurface> b,
                  double t0, double t1, int frames, const TrackOptions& options) {
  const Tracker tracker(std::move(a), std::move(b), t0, t1, options);
  return tracker.run(tracker.evenTimes(frames));
}

}  // namespace tracer
