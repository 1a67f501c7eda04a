#include "tracer/track/tracker.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <atomic>
#include <cmath>
#include <sstream>

#include "tracer/core/error.h"
#include "tracer/core/segment_distance.h"
#include "tracer/core/tangent_coordinates.h"
#include "tracer/track/boundary_end.h"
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

bool Tracker::stepAll(std::vector<Loop>& loops, double t, double dt, long& iterations) const {
  std::vector<Sample*> all;
  std::vector<CurveEnd> endOf;  // the boundary a sample is the end point on (side -1: none)
  for (Loop& l : loops) {
    for (size_t i = 0; i < l.samples.size(); ++i) {
      all.push_back(&l.samples[i]);
      CurveEnd e;
      if (!l.closed && i == 0) e = l.ends[0];
      if (!l.closed && i + 1 == l.samples.size() && l.ends[1].onBoundary()) e = l.ends[1];
      endOf.push_back(e);
    }
  }
  std::atomic<bool> failed{false};
  std::atomic<long> iters{0};
  const double tol = 0.1 * options_.tolerance;  // margin: the midpoint is within |d|/2 of both
  // |X_0 x X_1| / max(|X_0|, |X_1|)^2: near 0 at a pole of a parametrisation, where one
  // tangent shrinks to nothing.
  auto regularity = [](const DeformedD1& d) {
    const double m = std::max(d.X0.norm(), d.X1.norm());
    return d.normal().norm() / (m * m + 1e-300);
  };
  constexpr double kNearPole = 0.05;
  // An end point moves along I's boundary curve (boundary_end.h): Euler predictor, then Newton
  // on the 3x3 end system at the new time keeps it exactly on the boundary curve.
  auto updateEnd = [&](Sample& q, const CurveEnd& e) {
    double dw;
    Vec2 dso;
    if (!endVelocity(*pair_, t, e, q, dw, dso)) {
      failed = true;
      return;
    }
    const BoundaryCurve c = endCurve(*pair_, e);
    const Surface& own = sideSurface(*pair_, e.side).base();
    const Surface& other = sideSurface(*pair_, 1 - e.side).base();
    const Vec3 before = q.p;
    Vec2& so = sideParameters(q, e.side);
    so = own.wrap(c.point(c.parameterOf(so) + dt * dw));
    sideParameters(q, 1 - e.side) = other.wrap(sideParameters(q, 1 - e.side) + dt * dso);
    const Vec3 predicted = sideSurface(*pair_, e.side).point(so, t + dt);
    if (!solveEnd(*pair_, t + dt, e, q, tol, options_.maxRefineIterations)) {
      failed = true;
      return;
    }
    // Past the curve's ends (a corner not applied as an event) the step is too long.
    if (!c.covers(c.parameterOf(so))) failed = true;
    // As for interior samples: a correction large against the step means the prediction left
    // the curve.
    if ((q.p - predicted).norm() > 0.25 * (predicted - before).norm() + 10 * tol) failed = true;
    q.lastStep = 0;
    iters += 1;
  };
  auto update = [&](size_t i) {
    Sample& q = *all[i];
    if (endOf[i].onBoundary()) {
      updateEnd(q, endOf[i]);
      return;
    }
    if (q.jetTime != t) {  // samples made by marching or bisection carry no jet yet
      q.jetA = pair_->a().d1(q.s, t);
      q.jetB = pair_->b().d1(q.sh, t);
      q.jetTime = t;
    }
    const bool singularA = regularity(q.jetA) < kNearPole, singularB = regularity(q.jetB) < kNearPole;
    // Near a pole of one surface, take the velocity from the field built on the other one's
    // basis, and move the singular side by projecting the predicted point onto it.
    EvolutionField field = options_.field;
    if (singularA && !singularB) field = EvolutionField::Eta;
    if (singularB && !singularA) field = EvolutionField::Zeta;
    Velocity v;
    if (!pair_->velocity(q, t, field, v)) {
      // Where the chosen field's systems are singular, the others may not be.
      if (!pair_->velocity(q, t, EvolutionField::Chi, v) && !pair_->velocity(q, t, EvolutionField::Eta, v)) {
        failed = true;
        return;
      }
    }
    // Two-step Adams-Bashforth predictor where the sample has a previous velocity (its error
    // is O(dt^3), so refinement mostly only confirms), Euler otherwise.
    Vec2 ds = v.ds, dsh = v.dsh;
    if (q.lastStep != 0 && !singularA && !singularB) {
      const double k = dt / (2 * q.lastStep);
      ds = (1 + k) * v.ds - k * q.lastDs;
      dsh = (1 + k) * v.dsh - k * q.lastDsh;
    }
    q.lastDs = v.ds;
    q.lastDsh = v.dsh;
    q.lastStep = (singularA || singularB) ? 0 : dt;
    const Vec3 predicted = q.p + dt * v.dp;
    if (singularA) {
      if (!pair_->projectOnto(0, predicted, t + dt, q.s)) failed = true;
    } else {
      q.s = pair_->a().base().wrap(q.s + dt * ds);
    }
    if (singularB) {
      if (!pair_->projectOnto(1, predicted, t + dt, q.sh)) failed = true;
    } else {
      q.sh = pair_->b().base().wrap(q.sh + dt * dsh);
    }
    const RefineResult r = pair_->refine(q, t + dt, tol, options_.maxRefineIterations);
    // A correction that is not small against the step itself means the prediction left the
    // curve (near a transition point it may even reach the other branch): take a smaller step.
    if (!r.converged || r.initialResidual > 0.25 * std::abs(dt) * v.dp.norm() + 10 * tol) failed = true;
    iters += r.iterations;
  };
  if (static_cast<int>(all.size()) >= options_.parallelThreshold) {
    tbb::parallel_for(tbb::blocked_range<size_t>(0, all.size(), 32), [&](const tbb::blocked_range<size_t>& r) {
      for (size_t i = r.begin(); i != r.end() && !failed; ++i) update(i);
    });
  } else {
    for (size_t i = 0; i < all.size() && !failed; ++i) update(i);
  }
  iterations = iters;
  return !failed;
}

namespace {

// True if no sample overtook a neighbour: every chord keeps its direction along the tangent.
// Near a transition point samples move fast against their spacing, and a step that is too
// long can fold the sample polygon even though every sample lies on the curve.
bool orderKept(const IntersectionPair& pair, const std::vector<Loop>& before,
               const std::vector<Loop>& after) {
  for (size_t k = 0; k < before.size(); ++k) {
    const auto& a = before[k].samples;
    const auto& b = after[k].samples;
    const size_t n = a.size();
    const size_t gaps = before[k].closed ? n : n - 1;
    // Samples that left the faces beyond a moving end are dropped after the step (each tested
    // once: on a trimmed face the inside test is not free).
    std::vector<bool> in(n, true);
    if (!before[k].closed)
      for (size_t i = 0; i < n; ++i) in[i] = insideDomains(pair, b[i]);
    for (size_t i = 0; i < gaps; ++i) {
      const size_t j = (i + 1) % n;
      if (!in[i] || !in[j]) continue;
      const double da = (a[j].p - a[i].p).dot(a[i].tangent), db = (b[j].p - b[i].p).dot(b[i].tangent);
      if (da * db <= 0) return false;
    }
  }
  return true;
}

// An event record without its kind.
Event eventAt(double t, const Vec3& point, const Vec2& s, const Vec2& sh, double offset) {
  Event e;
  e.time = t;
  e.point = point;
  e.uvA = s;
  e.uvB = sh;
  e.offset = offset;
  return e;
}

}  // namespace

void Tracker::trimToDomains(std::vector<Loop>& loops, double t) const {
  for (Loop& l : loops) {
    auto& q = l.samples;
    std::vector<bool> in(q.size());
    for (size_t i = 0; i < q.size(); ++i) in[i] = insideDomains(*pair_, q[i]);
    // A boundary end itself stays (it is solved on its curve); the samples just inside it that
    // it overtook, now outside, go. At a cut end the outside samples at the end go.
    std::vector<bool> drop(q.size(), false);
    if (!l.closed) {
      for (int e = 0; e < 2; ++e) {
        const bool boundary = l.ends[e].onBoundary();
        if (boundary && !in[e == 0 ? 0 : q.size() - 1]) {
          std::ostringstream msg;
          msg << "Tracker: at t=" << t << " an end point on " << (l.ends[e].side == 0 ? "A" : "B")
              << "'s boundary left the other face where no crossing of the faces' boundaries was "
                 "found";
          throw NotConverged(msg.str());
        }
        for (size_t k = boundary ? 1 : 0; k < q.size(); ++k) {
          const size_t i = e == 0 ? k : q.size() - 1 - k;
          if (in[i]) break;
          drop[i] = true;
        }
      }
    }
    size_t left = 0;
    bool outside = false;
    for (size_t i = 0; i < q.size(); ++i) {
      outside |= !in[i] && !drop[i];
      left += drop[i] ? 0 : 1;
    }
    if (outside || (left < 2 && left < q.size())) {
      std::ostringstream msg;
      msg << "Tracker: a " << (l.closed ? "loop" : "segment")
          << " crossed a face boundary at t=" << t << " where no boundary event was found";
      throw Unsupported(msg.str());
    }
    if (left < q.size()) {
      std::vector<Sample> kept;
      for (size_t i = 0; i < q.size(); ++i)
        if (!drop[i]) kept.push_back(q[i]);
      q.swap(kept);
    }
  }
}

void Tracker::evolve(std::vector<Loop>& loops, double& t, double target, double& h, TrackStats& st,
                     double crossing, double crossingLast) const {
  if (std::isnan(crossingLast)) crossingLast = crossing;
  const double crossLo = std::min(crossing, crossingLast),
               crossHi = std::max(crossing, crossingLast);
  const double dir = t1_ > t0_ ? 1 : -1;
  const double tol = 0.1 * options_.tolerance;
  while (dir * (target - t) > 0) {
    if (loops.empty()) {
      t = target;
      return;
    }
    const double remaining = dir * (target - t);
    double hNow = h;
    for (double te : transitionTimes_)
      if (!(te >= crossLo && te <= crossHi)) hNow = std::min(hNow, 0.5 * std::abs(te - t));
    // Land exactly on target; avoid a sliver step just before it.
    const double dt = dir * (remaining <= 1.1 * hNow ? remaining : hNow);
    std::vector<Loop> trial = loops;
    long iterations = 0;
    bool ok = stepAll(trial, t, dt, iterations) && orderKept(*pair_, loops, trial);
    ResampleStats rs;
    if (ok) trimToDomains(trial, t + dt);
    if (ok) {
      for (Loop& l : trial) {
        if (!resampleLoop(*pair_, t + dt, options_.spacing, tol, l, &rs)) {
          ok = false;
          break;
        }
      }
    }
    if (!ok) {
      ++st.rejectedSteps;
      h = 0.5 * std::min(h, std::abs(dt));
      if (h < options_.minStep) {
        std::ostringstream msg;
        msg << "Tracker: the evolution did not converge at t=" << t
            << " even with the smallest time step (a transition point near this time?)";
        throw NotConverged(msg.str());
      }
      continue;
    }
    long samples = 0;
    for (const Loop& l : loops) samples += static_cast<long>(l.samples.size());
    loops.swap(trial);
    t += dt;
    ++st.steps;
    st.samplesEvolved += samples;
    st.refineIterations += iterations;
    st.inserted += rs.inserted;
    st.deleted += rs.deleted;
    // Grow the step while refinement is cheap, shrink it when it works hard.
    const double mean = samples ? double(iterations) / samples : 0;
    if (mean <= 1.5)
      h = std::min(1.5 * h, options_.maxStep);
    else if (mean > 3)
      h *= 0.7;
  }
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

Event Tracker::applyEvent(const TransitionPoint& p, double offset, std::vector<Loop>& loops, double& t,
                          double& h, TrackStats& st) const {
  const double dir = t1_ > t0_ ? 1 : -1;
  const double after = p.t + dir * offset;
  const double tol = 0.1 * options_.tolerance;
  MarchOptions march;
  march.spacing = options_.spacing;
  march.tolerance = tol;
  Event e = eventAt(p.t, p.point, p.s, p.sh, offset);
  if (p.type == TransitionType::Degenerate) {
    // No local surgery is known to be right here: the curves are seeded afresh just after the
    // point (the topology after it is then the static intersection's, marched whole).
    e.kind = "degenerate";
    e.curvesBefore = static_cast<int>(loops.size());
    loops = seedLoops(*pair_, after, march, options_.seed);
    for (Loop& l : seedNearDegenerate(*pair_, p, after, loops, march)) loops.push_back(std::move(l));
    t = after;
    e.curvesAfter = static_cast<int>(loops.size());
    e.branches = p.branches;
    e.dimension = p.dimension;
    e.extentLo = p.dimension > 0 ? p.extentLo : p.point;
    e.extentHi = p.dimension > 0 ? p.extentHi : p.point;
    e.detail = degenerateDetail(p, e.curvesBefore, e.curvesAfter);
    return e;
  }
  const LocalScale scale = localScale(*pair_, p, offset);
  auto fail = [&](const std::string& what) {
    std::ostringstream msg;
    msg << "Tracker: the " << toString(p.type) << " transition at t=" << p.t << " near (" << p.point.x()
        << ", " << p.point.y() << ", " << p.point.z() << "): " << what;
    throw NotConverged(msg.str());
  };
  const bool extremum = p.type == TransitionType::Minimum || p.type == TransitionType::Maximum;
  // A minimum creates a loop when time runs forward, a maximum when it runs backward.
  const bool creates = (p.type == TransitionType::Minimum) == (dir > 0);
  if (extremum && creates) {
    evolve(loops, t, after, h, st, p.t);
    try {
      Loop born = createLoop(*pair_, p, after, march);
      if (!resampleLoop(*pair_, after, options_.spacing, tol, born)) fail("the new loop cannot be resampled");
      loops.push_back(std::move(born));
    } catch (const NotConverged& ex) {
      fail(ex.what());
    }
    e.kind = "create";
    return e;
  }
  if (extremum) {
    if (!removeLoopAround(loops, p.point, 3 * scale.radius)) fail("no loop shrinks into the point");
    evolve(loops, t, after, h, st, p.t);
    e.kind = "annihilate";
    return e;
  }
  // Saddle: cut both arcs out of a disk around the point, evolve the rest across the event, and
  // join the cut ends through the disk along the exact curves.
  const double cut = 2.5 * scale.radius;
  std::vector<Piece> pieces = cutAround(loops, p.point, cut);
  int origins = 0;
  {
    std::vector<int> seen;
    for (const Piece& q : pieces)
      if (std::find(seen.begin(), seen.end(), q.origin) == seen.end()) seen.push_back(q.origin);
    origins = static_cast<int>(seen.size());
  }
  if (pieces.empty()) fail("no loop passes near the point");
  if (pieces.size() > 2) fail("more than two arcs pass near the point");
  std::vector<Loop> open;
  for (const Piece& q : pieces) open.push_back(q.curve);
  const size_t kept = loops.size();
  loops.insert(loops.end(), open.begin(), open.end());
  evolve(loops, t, after, h, st, p.t);
  for (size_t k = 0; k < pieces.size(); ++k) pieces[k].curve = loops[kept + k];
  loops.resize(kept);
  MarchOptions local = march;
  local.spacing.maxSpacing = std::min(march.spacing.maxSpacing, scale.minRadius / 3);
  local.spacing.minSpacing = std::min(march.spacing.minSpacing, local.spacing.maxSpacing / 10);
  std::vector<Loop> joined;
  try {
    joined = reconnect(*pair_, after, pieces, local);
  } catch (const NotConverged& ex) {
    fail(ex.what());
  }
  for (Loop& l : joined) {
    if (!resampleLoop(*pair_, after, options_.spacing, tol, l)) fail("a reconnected loop cannot be resampled");
    loops.push_back(std::move(l));
  }
  const int now = static_cast<int>(joined.size());
  e.kind = now > origins ? "split" : now < origins ? "merge" : "switch";
  return e;
}

std::vector<Event> Tracker::applyBoundaryEvents(const std::vector<const BoundaryPoint*>& group,
                                                double offset, std::vector<Loop>& loops, double& t,
                                                double& h, TrackStats& st) const {
  const double dir = t1_ > t0_ ? 1 : -1;
  const double after = group.back()->t + dir * offset;
  const double tol = 0.1 * options_.tolerance;
  auto fail = [&](const BoundaryPoint& p, const std::string& what) {
    std::ostringstream msg;
    msg << "Tracker: the boundary "
        << (p.kind == BoundaryPointKind::Corner     ? "corner"
            : p.kind == BoundaryPointKind::Crossing ? "crossing"
                                                    : "tangency")
        << " point on " << (p.side == 0 ? "A" : "B") << "'s " << p.name << " at t=" << p.t
        << " near (" << p.point.x() << ", " << p.point.y() << ", " << p.point.z() << "): " << what;
    throw NotConverged(msg.str());
  };
  // Per point: the curves near it at +-offset lie within `reach`: the new or vanishing ends
  // along the boundary, and (at a tangency) the arc's depth into the domain.
  std::vector<Disk> disks;
  double smallest = 1e300;
  for (const BoundaryPoint* p : group) {
    double reach = boundaryRadius(*p, offset);
    if (p->kind == BoundaryPointKind::Tangency)
      reach = std::max(reach, p->inwardSpeed * offset / std::max(std::abs(p->inwardSlope), 1e-300));
    disks.push_back({p->point, 2.5 * reach});
    smallest = std::min(smallest, reach);
  }
  // Cut every curve around the points, evolve the rest across, re-join the cut ends.
  std::vector<bool> wasClosed;
  std::vector<std::vector<bool>> touches(group.size());  // [point][loop]: the loop enters its disk
  for (const Loop& l : loops) {
    wasClosed.push_back(l.closed);
    for (size_t k = 0; k < group.size(); ++k) {
      bool in = false;
      const size_t n = l.samples.size(), gaps = l.closed ? n : n - 1;
      for (size_t i = 0; i < gaps && !in; ++i)
        in = segmentDistance(l.samples[i].p, l.samples[(i + 1) % n].p, disks[k].centre) <=
             disks[k].radius;
      touches[k].push_back(
          in || (n == 1 && (l.samples[0].p - disks[k].centre).norm() <= disks[k].radius));
    }
  }
  std::vector<Piece> pieces = cutAround(loops, disks);
  // The origins of the pieces cut at each point (for the kind of a split or merge).
  std::vector<std::vector<int>> originsNear(group.size());
  for (size_t k = 0; k < group.size(); ++k) {
    for (const Piece& q : pieces) {
      auto& o = originsNear[k];
      if (std::find(o.begin(), o.end(), q.origin) == o.end() && touches[k][q.origin])
        o.push_back(q.origin);
    }
  }
  const size_t kept = loops.size();
  for (const Piece& q : pieces) loops.push_back(q.curve);
  evolve(loops, t, after, h, st, group.front()->t, group.back()->t);
  for (size_t k = 0; k < pieces.size(); ++k) pieces[k].curve = loops[kept + k];
  loops.resize(kept);
  MarchOptions local;
  local.spacing = options_.spacing;
  local.tolerance = tol;
  local.spacing.maxSpacing = std::min(options_.spacing.maxSpacing, smallest / 3);
  local.spacing.minSpacing = std::min(options_.spacing.minSpacing, local.spacing.maxSpacing / 10);
  std::vector<Loop> joined;
  try {
    joined = reconnect(*pair_, after, pieces, local);
  } catch (const NotConverged& ex) {
    fail(*group.front(), ex.what());
  }
  std::vector<Event> events;
  for (size_t k = 0; k < group.size(); ++k) {
    const BoundaryPoint& p = *group[k];
    Event e = eventAt(p.t, p.point, p.s, p.sh, offset);
    e.side = p.kind == BoundaryPointKind::Crossing ? 2 : p.side;
    e.boundary = p.name;
    const int endsAfter = endsNear(p, after - p.t);
    const bool extreme = p.kind == BoundaryPointKind::Tangency ? p.curvature * p.inwardSlope > 0
                                                               : p.slopes[0] * p.slopes[1] > 0;
    const bool born = extreme && endsAfter == 2;
    if (born) {
      // A segment born at the boundary: march it from one of its new end points.
      const Surface& own = sideSurface(*pair_, p.side).base();
      const Vec2 so = p.side == 0 ? p.s : p.sh;
      Sample q;
      Vec2& sH = sideParameters(q, 1 - p.side);
      sH = p.side == 0 ? p.sh : p.s;
      CurveEnd where{p.side, -1};
      if (p.kind == BoundaryPointKind::Tangency) {
        const BoundaryCurve c = endCurve(*pair_, {p.side, p.curve});
        const double dw = std::sqrt(2 * std::abs(after - p.t) / std::abs(p.curvature));
        const double w = c.parameterOf(so);
        sideParameters(q, p.side) = c.point(w + dw);
        where.curve = p.curve;
        // The other side to first order along I's boundary curve (X_H,a s_H,a' = X_O,w): the
        // end system is singular at p itself, so the start must leave it.
        const DeformedD1 x = sideSurface(*pair_, p.side).d1(so, p.t);
        const DeformedD1 y = sideSurface(*pair_, 1 - p.side).d1(sH, p.t);
        Vec2 a;
        const Vec2 e = c.tangent(w);
        if (tangentCoordinates(y.X0, y.X1, x.X0 * e.x() + x.X1 * e.y(), a))
          sH = sideSurface(*pair_, 1 - p.side).base().wrap(sH + dw * a);
      } else if (p.kind == BoundaryPointKind::Corner) {
        const BoundaryVertex v = boundaryVertices(own)[p.vertex];
        sideParameters(q, p.side) = v.s + ((after - p.t) / p.slopes[0]) * v.along[0];
        where.curve = v.curves[0];
      } else {
        // From the crossing along A's edge of I, by its end velocity.
        where.curve = p.curve;
        q.s = p.s;
        q.sh = p.sh;
        double dw;
        Vec2 dsh;
        if (endVelocity(*pair_, p.t, where, q, dw, dsh)) {
          const BoundaryCurve c = endCurve(*pair_, where);
          q.s = c.point(c.parameterOf(p.s) + (after - p.t) * dw);
          q.sh = pair_->b().base().wrap(p.sh + (after - p.t) * dsh);
        }
      }
      if (!solveEnd(*pair_, after, where, q, tol, 20) || !insideDomains(*pair_, q, 1e-9))
        fail(p, "the new segment's end point cannot be solved on the boundary");
      try {
        Loop seg = marchCurve(*pair_, after, q, local);
        if (seg.closed) fail(p, "the new curve at the boundary is closed");
        joined.push_back(std::move(seg));
      } catch (const NotConverged& ex) {
        fail(p, ex.what());
      }
    }
    const auto& near = originsNear[k];
    const bool fromLoop =
        std::any_of(near.begin(), near.end(), [&](int o) { return wasClosed[o]; });
    if (p.kind != BoundaryPointKind::Tangency) {
      e.kind = !extreme ? "vertex_jump" : born ? "vertex_create" : "vertex_annihilate";
    } else if (extreme) {
      e.kind = born ? "boundary_create" : "boundary_annihilate";
    } else if (endsAfter == 2) {
      e.kind = fromLoop ? "loop_opens" : "boundary_split";
    } else {
      // A merge closes a segment when the two ends were one segment's and the curve through
      // the point is now closed.
      bool closes = near.size() == 1 && !fromLoop;
      if (closes) {
        closes = false;
        for (const Loop& l : joined)
          for (const Sample& q : l.samples)
            if ((q.p - p.point).norm() <= disks[k].radius) closes = l.closed;
      }
      e.kind = closes ? "segment_closes" : "boundary_merge";
    }
    events.push_back(e);
  }
  for (Loop& l : joined) {
    if (!resampleLoop(*pair_, after, options_.spacing, tol, l))
      fail(*group.front(), "a re-joined curve cannot be resampled");
    loops.push_back(std::move(l));
  }
  return events;
}

TrackResult track(std::shared_ptr<const DeformingSurface> a, std::shared_ptr<const DeformingSurface> b,
                  double t0, double t1, int frames, const TrackOptions& options) {
  const Tracker tracker(std::move(a), std::move(b), t0, t1, options);
  return tracker.run(tracker.evenTimes(frames));
}

}  // namespace tracer
