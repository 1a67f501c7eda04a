#include "tracer/track/tracker.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <atomic>
#include <cmath>
#include <sstream>

#include "tracer/core/error.h"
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
  for (Loop& l : loops)
    for (Sample& q : l.samples) all.push_back(&q);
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
  auto update = [&](size_t i) {
    Sample& q = *all[i];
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
bool orderKept(const std::vector<Loop>& before, const std::vector<Loop>& after) {
  for (size_t k = 0; k < before.size(); ++k) {
    const auto& a = before[k].samples;
    const auto& b = after[k].samples;
    const size_t n = a.size();
    const size_t gaps = before[k].closed ? n : n - 1;
    for (size_t i = 0; i < gaps; ++i) {
      const size_t j = (i + 1) % n;
      const double da = (a[j].p - a[i].p).dot(a[i].tangent), db = (b[j].p - b[i].p).dot(b[i].tangent);
      if (da * db <= 0) return false;
    }
  }
  return true;
}

}  // namespace

void Tracker::evolve(std::vector<Loop>& loops, double& t, double target, double& h, TrackStats& st,
                     double crossing) const {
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
      if (te != crossing) hNow = std::min(hNow, 0.5 * std::abs(te - t));
    // Land exactly on target; avoid a sliver step just before it.
    const double dt = dir * (remaining <= 1.1 * hNow ? remaining : hNow);
    std::vector<Loop> trial = loops;
    long iterations = 0;
    bool ok = stepAll(trial, t, dt, iterations) && orderKept(loops, trial);
    ResampleStats rs;
    if (ok) {
      for (Loop& l : trial) {
        if (!resampleLoop(*pair_, t + dt, options_.spacing, tol, l, &rs)) {
          ok = false;
          break;
        }
      }
    }
    if (ok) {
      for (const Loop& l : trial) {
        for (const Sample& q : l.samples) {
          if (!pair_->a().base().contains(q.s, 1e-12) || !pair_->b().base().contains(q.sh, 1e-12)) {
            std::ostringstream msg;
            msg << "Tracker: a loop reached a face boundary at t=" << t + dt
                << "; open segments on boundaries are not handled in this version";
            throw Unsupported(msg.str());
          }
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

  // Events strictly inside the run, in its direction.
  std::vector<TransitionPoint> events;
  transitionTimes_.clear();
  if (options_.events) {
    result.transitions = findTransitionPoints(*pair_, t0_, t1_, options_.transitions);
    // Steps slow down near the events that are applied; a degenerate point (parabolic) has no
    // event and is passed without slowing (limit: samples very near it may need small steps).
    for (const TransitionPoint& p : result.transitions)
      if (p.type != TransitionType::Degenerate) transitionTimes_.push_back(p.t);
    for (const TransitionPoint& p : result.transitions) {
      if (p.type != TransitionType::Degenerate) events.push_back(p);
    }
    if (dir < 0) std::reverse(events.begin(), events.end());
  }
  // The offset dt_p of each event: from the surgery radius, then small enough that no frame,
  // no other event and no end of the run falls within it.
  auto offsetFor = [&](size_t k) {
    const TransitionPoint& p = events[k];
    double d = timeOffsetForRadius(*pair_, p, options_.eventRadius * pair_->size());
    auto limit = [&](double other, double fraction) {
      const double gap = std::abs(other - p.t);
      if (gap > atEvent) d = std::min(d, fraction * gap);
    };
    for (double f : times) limit(f, 0.5);
    for (const TransitionPoint& q : events) limit(q.t, 0.4);
    limit(t0_, 0.5);
    limit(t1_, 0.5);
    return d;
  };

  // Seeding at an event's time is ill-posed (the curves are degenerate there): seed just
  // before it instead, and apply the event as the run's first step.
  double t = t0_;
  if (!events.empty() && std::abs(events.front().t - t0_) <= atEvent) t = t0_ - dir * offsetFor(0);
  std::vector<Loop> loops = seedLoops(*pair_, t, march, options_.seed, &result.stats.seed);
  double h = options_.maxStep;
  const int total = static_cast<int>(times.size());
  size_t next = 0;
  for (int i = 0; i < total; ++i) {
    while (next < events.size() && dir * (events[next].t - times[i]) <= atEvent) {
      const double offset = offsetFor(next);
      evolve(loops, t, events[next].t - dir * offset, h, result.stats);
      result.events.push_back(applyEvent(events[next], offset, loops, t, h, result.stats));
      ++next;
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
  const LocalScale scale = localScale(*pair_, p, offset);
  Event e;
  e.time = p.t;
  e.point = p.point;
  e.uvA = p.s;
  e.uvB = p.sh;
  e.offset = offset;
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

TrackResult track(std::shared_ptr<const DeformingSurface> a, std::shared_ptr<const DeformingSurface> b,
                  double t0, double t1, int frames, const TrackOptions& options) {
  const Tracker tracker(std::move(a), std::move(b), t0, t1, options);
  return tracker.run(tracker.evenTimes(frames));
}

}  // namespace tracer
