// Tracker, evolution: one time step of every sample (predictor along the evolution field,
// Gauss-Newton onto the exact intersection), the checks that reject a step, and the adaptive
// stepping between events. Scheduling is in tracker.cpp, event surgery in tracker_surgery.cpp.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <atomic>
#include <cmath>
#include <sstream>

#include "tracer/core/error.h"
#include "tracer/core/timer.h"
#include "tracer/track/boundary_end.h"
#include "tracer/track/tracker.h"

namespace tracer {
namespace {

// Parameter slack of the inside test at a boundary end point (as for the seeds' end points).
constexpr double kEndSlack = 1e-9;
// A correction this small (relative to the pair's size) never means a jump to another branch:
// branches come this close only within an event's surgery disk (eventRadius, 2% of the size),
// which the evolution does not enter.
constexpr double kBranchFloor = 1e-6;

}  // namespace

namespace {

// Lines the loop's motion entries up with its samples again after the resampling or trimming
// inserted or removed samples (both keep the order of the samples they leave): a sample keeps
// the entry that holds at it, searched a few entries ahead of the last one matched; any other
// gets an empty one (no history: an Euler step, its velocity evaluated).
void alignMotion(Loop& l, double t) {
  constexpr size_t kAhead = 4;
  const size_t n = l.samples.size();
  if (l.motion.size() == n) {
    bool aligned = true;
    for (size_t i = 0; i < n && aligned; ++i) aligned = l.motion[i].at(l.samples[i], t) || std::isnan(l.motion[i].t);
    if (aligned) return;
  }
  std::vector<SampleMotion> aligned(n);
  size_t j = 0;
  for (size_t i = 0; i < n; ++i)
    for (size_t k = j; k < std::min(j + kAhead, l.motion.size()); ++k)
      if (l.motion[k].at(l.samples[i], t)) {
        aligned[i] = l.motion[k];
        j = k + 1;
        break;
      }
  l.motion.swap(aligned);
}

// The loop's entry for sample i if it holds there at t, else null.
const SampleMotion* motionAt(const Loop& l, size_t i, double t) {
  return i < l.motion.size() && l.motion[i].at(l.samples[i], t) ? &l.motion[i] : nullptr;
}

}  // namespace

bool Tracker::stepAll(std::vector<Loop>& loops, double t, double dt, long& iterations, long& evaluated) const {
  std::vector<Sample*> all;
  std::vector<SampleMotion*> motionOf;  // the sample's entry in its loop's motion
  std::vector<CurveEnd> endOf;  // the boundary a sample is the end point on (side -1: none)
  for (Loop& l : loops) {
    alignMotion(l, t);
    for (size_t i = 0; i < l.samples.size(); ++i) {
      all.push_back(&l.samples[i]);
      motionOf.push_back(&l.motion[i]);
      endOf.push_back(l.endAt(i));
    }
  }
  std::atomic<bool> failed{false};
  std::atomic<long> iters{0}, fresh{0};
  const double tol = 0.1 * options_.tolerance;  // margin: the midpoint is within |d|/2 of both
  // |X_0 x X_1| / max(|X_0|, |X_1|)^2: near 0 at a pole of a parametrisation, where one
  // tangent shrinks to nothing.
  auto regularity = [](const DeformedD1& d) {
    const double m = std::max(d.X0.norm(), d.X1.norm());
    return d.normal().norm() / (m * m + 1e-300);
  };
  constexpr double kNearPole = 0.05;
  const double branchFloor = kBranchFloor * pair_->size();
  // An end point moves along I's boundary curve (boundary_end.h): Euler predictor, then Newton
  // on the 3x3 end system at the new time keeps it exactly on the boundary curve.
  auto updateEnd = [&](Sample& q, const CurveEnd& e, SampleMotion& m) {
    m = SampleMotion();  // an end point keeps no history: it moves along its boundary curve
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
    iters += 1;
  };
  // The velocity of an interior sample from both surfaces' jets there. Near a pole of one
  // surface it is taken from the field built on the other one's basis (and the singular side
  // is moved by projecting the predicted point onto it).
  auto velocityFrom = [&](const DeformedD1& jetA, const DeformedD1& jetB, SampleMotion& k) {
    k.singularA = regularity(jetA) < kNearPole;
    k.singularB = regularity(jetB) < kNearPole;
    k.field = options_.field;
    if (k.singularA && !k.singularB) k.field = EvolutionField::Eta;
    if (k.singularB && !k.singularA) k.field = EvolutionField::Zeta;
    if (pair_->velocity(jetA, jetB, k.field, k.v)) return true;
    // Where the chosen field's systems are singular, the others may not be.
    for (EvolutionField other : {EvolutionField::Chi, EvolutionField::Eta}) {
      k.field = other;
      if (pair_->velocity(jetA, jetB, other, k.v)) return true;
    }
    return false;
  };
  auto update = [&](size_t i) {
    Sample& q = *all[i];
    SampleMotion& m = *motionOf[i];
    if (endOf[i].onBoundary()) {
      updateEnd(q, endOf[i], m);
      return;
    }
    // The velocity where the last step left the sample, or from both surfaces evaluated there
    // (a sample new to the loop, or moved by other code: no history either).
    if (!m.at(q, t)) {
      m = SampleMotion();
      m.s = q.s;
      m.sh = q.sh;
      m.t = t;
    }
    if (!m.hasVelocity) {
      ++fresh;
      m.hasVelocity = velocityFrom(pair_->a().d1(q.s, t), pair_->b().d1(q.sh, t), m);
      if (!m.hasVelocity) {
        failed = true;
        return;
      }
    }
    const bool singularA = m.singularA, singularB = m.singularB;
    const Velocity v = m.v;
    // Two-step Adams-Bashforth predictor where the sample has a previous velocity (its error
    // is O(dt^3), so refinement mostly only confirms), Euler otherwise.
    Vec2 ds = v.ds, dsh = v.dsh;
    if (m.lastStep != 0 && !singularA && !singularB) {
      const double k = dt / (2 * m.lastStep);
      ds = (1 + k) * v.ds - k * m.lastDs;
      dsh = (1 + k) * v.dsh - k * m.lastDsh;
    }
    m.lastDs = v.ds;
    m.lastDsh = v.dsh;
    m.lastStep = (singularA || singularB) ? 0 : dt;
    const Vec3 predicted = q.p + dt * v.dp;
    const Vec2 fromS = q.s, fromSh = q.sh;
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
    const Vec2 predictedS = q.s, predictedSh = q.sh;
    std::pair<DeformedD1, DeformedD1> jets;
    RefineResult r = pair_->refine(q, t + dt, tol, options_.maxRefineIterations, &jets);
    // A correction that is not small against the step itself means the prediction left the
    // curve (near a transition point it may even reach the other branch): take a smaller step.
    // Across a crease of a face (a C0 knot line) the velocity jumps, and the prediction from one
    // side is off by a part of the step however short it is (a sample at the kink rides the
    // crease): where the prediction or the correction crosses one, a correction within twice
    // the step's own length is accepted (a jump to another branch is not).
    const Surface &A = pair_->a().base(), &B = pair_->b().base();
    auto acrossCrease = [&] {
      return A.crossesCrease(fromS, predictedS) || A.crossesCrease(predictedS, q.s) ||
             B.crossesCrease(fromSh, predictedSh) || B.crossesCrease(predictedSh, q.sh);
    };
    bool crease = acrossCrease();
    if (crease && !r.converged) {
      // Gauss-Newton steps to and fro across the crease (the derivatives jump there): more of them.
      const double first = r.initialResidual;
      const int spent = r.iterations;
      r = pair_->refine(q, t + dt, tol, 4 * options_.maxRefineIterations, &jets);
      r.initialResidual = first;
      r.iterations += spent;
      crease = acrossCrease();
    }
    // The velocity from before a crossing says nothing of the next step: Euler there.
    if (crease) m.lastStep = 0;
    // (Plus a floor far below any separation of two branches outside an event's surgery disk,
    // for a sample that barely moves, whose prediction error is large against its motion.)
    const double allowed = (crease ? 2.0 : 0.25) * std::abs(dt) * v.dp.norm() + 10 * tol + branchFloor;
    if (!r.converged || r.initialResidual > allowed) failed = true;
    iters += r.iterations;
    // The entry now holds at the new point, with the velocity there (for the next step and the
    // dense frames) from the jets the refinement ended with.
    m.s = q.s;
    m.sh = q.sh;
    m.t = t + dt;
    m.hasVelocity = r.converged && velocityFrom(jets.first, jets.second, m);
  };
  if (static_cast<int>(all.size()) >= options_.parallelThreshold) {
    tbb::parallel_for(tbb::blocked_range<size_t>(0, all.size(), 32), [&](const tbb::blocked_range<size_t>& r) {
      for (size_t i = r.begin(); i != r.end() && !failed; ++i) update(i);
    });
  } else {
    for (size_t i = 0; i < all.size() && !failed; ++i) update(i);
  }
  iterations = iters;
  evaluated = fresh;
  return !failed;
}

namespace {

// The number of gaps between neighbouring samples of a loop.
size_t gapCount(size_t samples, bool closed) { return closed ? samples : (samples == 0 ? 0 : samples - 1); }

// The first gap of a loop whose chord turned against the tangent between its samples `a` and
// the same samples `b` later (a fold), or gapCount if none. Gaps with a sample outside the
// faces (in[i] false; all inside if in is null) are skipped. The two samples of a kink lie
// within kKinkGap of each other (loop.h), at one point up to their refinement: there the sign
// of a chord is rounding, and only a sample crossing a crease counts.
size_t firstFold(const IntersectionPair& pair, const std::vector<Sample>& a, const std::vector<Sample>& b,
                 bool closed, const std::vector<bool>* in) {
  const double kink = kKinkGap * pair.size();
  const size_t n = a.size(), gaps = gapCount(n, closed);
  for (size_t i = 0; i < gaps; ++i) {
    const size_t j = (i + 1) % n;
    if (in && (!(*in)[i] || !(*in)[j])) continue;
    if ((a[j].p - a[i].p).norm() <= kink || (b[j].p - b[i].p).norm() <= kink) {
      if (acrossCrease(pair, a[i], b[i]) || acrossCrease(pair, a[j], b[j])) return i;
      continue;
    }
    if ((a[j].p - a[i].p).dot(a[i].tangent) * (b[j].p - b[i].p).dot(b[i].tangent) <= 0) return i;
  }
  return gaps;
}

// True if no sample overtook a neighbour: every chord keeps its direction along the tangent.
// Near a transition point samples move fast against their spacing, and a step that is too
// long can fold the sample polygon even though every sample lies on the curve.
//
// One fold is mended instead: where the curve crosses a crease of a face (a C0 knot line) it
// has a kink, which moves along the crease with the curve, and a sample that crosses the
// crease in the step passes onto the branch on the other side of the kink, where it can land
// beyond its neighbour, or swap places with its partner at the kink. Such a sample is redundant
// (the kink's other samples stay): it is dropped from the loop before and after the step (never
// an end point of a segment, nor below three samples of a loop), and the order checked again.
bool keepOrder(const IntersectionPair& pair, std::vector<Loop>& before, std::vector<Loop>& after) {
  for (size_t k = 0; k < before.size(); ++k) {
    auto& a = before[k].samples;
    auto& b = after[k].samples;
    const bool closed = before[k].closed;
    for (size_t guard = 0; guard <= a.size(); ++guard) {
      const size_t n = a.size();
      const size_t gaps = gapCount(n, closed);
      // Samples that left the faces beyond a moving end are dropped after the step (each tested
      // once: on a trimmed face the inside test is not free).
      std::vector<bool> in(n, true);
      if (!closed)
        for (size_t i = 0; i < n; ++i) in[i] = insideDomains(pair, b[i]);
      const size_t fold = firstFold(pair, a, b, closed, &in);
      if (fold == gaps) break;
      if (n <= 3) return false;
      // A gap across the crease, before or after the step, holds the kink: either of its samples
      // may go (the two of a kink can also be in the wrong order from the start: the march
      // leaves them at one point, each evaluated on the side rounding gives).
      const size_t i = fold, j = (fold + 1) % n;
      const bool straddles = acrossCrease(pair, a[i], a[j]) || acrossCrease(pair, b[i], b[j]);
      size_t drop = n;
      for (size_t c : {j, i})
        if ((closed || (c > 0 && c + 1 < n)) && (straddles || acrossCrease(pair, a[c], b[c]))) drop = c;
      if (drop == n) return false;
      a.erase(a.begin() + static_cast<long>(drop));
      b.erase(b.begin() + static_cast<long>(drop));
      for (Loop* l : {&before[k], &after[k]})
        if (drop < l->motion.size()) l->motion.erase(l->motion.begin() + static_cast<long>(drop));
    }
  }
  return true;
}

}  // namespace

void Tracker::trimToDomains(std::vector<Loop>& loops, double t) const {
  for (Loop& l : loops) {
    auto& q = l.samples;
    std::vector<bool> in(q.size());
    for (size_t i = 0; i < q.size(); ++i) in[i] = insideDomains(*pair_, q[i]);
    // A boundary end is solved onto its curve, which may run along the box's bound (a
    // trimming edge fitted within 1e-11 of it): it is inside up to the slack the seeds get.
    if (!l.closed)
      for (int e = 0; e < 2; ++e) {
        const size_t i = e == 0 ? 0 : q.size() - 1;
        if (l.ends[e].onBoundary() && !in[i]) in[i] = insideDomains(*pair_, q[i], kEndSlack);
      }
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

std::vector<std::vector<Velocity>> Tracker::velocitiesAt(const std::vector<Loop>& loops, double t) const {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<std::vector<Velocity>> out(loops.size());
  for (size_t k = 0; k < loops.size(); ++k) {
    const Loop& l = loops[k];
    out[k].resize(l.samples.size());
    for (size_t i = 0; i < l.samples.size(); ++i) {
      const Sample& q = l.samples[i];
      Velocity& v = out[k][i];
      const bool end = !l.closed && (i == 0 || (i + 1 == l.samples.size() && l.ends[1].onBoundary()));
      // The step's own velocity where it found it with the options' field (else evaluated).
      const SampleMotion* m = motionAt(l, i, t);
      if (end || !m || m->lastStep == 0)
        v.ds = v.dsh = Vec2(nan, nan);
      else if (m->hasVelocity && m->field == options_.field)
        v = m->v;
      else if (!pair_->velocity(q, t, options_.field, v))
        v.ds = v.dsh = Vec2(nan, nan);
    }
  }
  return out;
}

bool Tracker::interpolateLoops(const std::vector<Loop>& before, const std::vector<Loop>& after,
                               const std::vector<std::vector<Velocity>>& atEnd, double t, double dt, double tf,
                               std::vector<Loop>& out) const {
  const double tol = 0.1 * options_.tolerance;  // as the steps' refinement
  const double theta = (tf - t) / dt;
  const Surface &A = pair_->a().base(), &B = pair_->b().base();
  out.clear();
  out.reserve(after.size());
  for (const Loop& l : after) out.push_back(l.withoutMotion());
  std::vector<std::pair<size_t, size_t>> all;  // (loop, sample)
  for (size_t k = 0; k < out.size(); ++k)
    for (size_t i = 0; i < out[k].samples.size(); ++i) all.emplace_back(k, i);
  std::atomic<bool> failed{false};
  // A sample's parameters at tf: the cubic Hermite interpolant of both ends and their
  // velocities (at t the step's own, its motion's lastDs; at t + dt those of velocitiesAt), whose
  // error is O(dt^4), so refinement mostly only confirms; else the quadratic with
  // the velocity at t alone, or the chord where the step had none (a pole's side, a crease, an
  // end point on a boundary curve).
  auto update = [&](size_t n) {
    const auto [k, i] = all[n];
    const Sample &q0 = before[k].samples[i], &q1 = after[k].samples[i];
    // The step's history at its end: the velocity it started with, and its length.
    const SampleMotion* m1 = motionAt(after[k], i, t + dt);
    const double lastStep = m1 ? m1->lastStep : 0;
    const Vec2 lastDs = m1 ? m1->lastDs : Vec2::Zero(), lastDsh = m1 ? m1->lastDsh : Vec2::Zero();
    Sample& q = out[k].samples[i];
    const CurveEnd end = after[k].endAt(i);
    const Vec2 ds = A.delta(q0.s, q1.s), dsh = B.delta(q0.sh, q1.sh);
    const bool quadratic = lastStep != 0 && !end.onBoundary();
    const Velocity& v1 = atEnd[k][i];
    if (quadratic && std::isfinite(v1.ds.x())) {
      const double h01 = theta * theta * (3 - 2 * theta), h10 = theta * (1 - theta) * (1 - theta),
                   h11 = theta * theta * (theta - 1);
      q.s = A.wrap(q0.s + h01 * ds + dt * (h10 * lastDs + h11 * v1.ds));
      q.sh = B.wrap(q0.sh + h01 * dsh + dt * (h10 * lastDsh + h11 * v1.dsh));
    } else {
      const double bend = quadratic ? theta * (1 - theta) : 0;
      q.s = A.wrap(q0.s + theta * ds + bend * Vec2(dt * lastDs - ds));
      q.sh = B.wrap(q0.sh + theta * dsh + bend * Vec2(dt * lastDsh - dsh));
    }
    // As for a step: a correction that is not small against the sample's motion in the step
    // means the guess left the curve.
    const double allowed = 0.25 * (q1.p - q0.p).norm() + 10 * tol + kBranchFloor * pair_->size();
    if (end.onBoundary()) {
      const Vec3 guess = pair_->a().point(q.s, tf);
      if (!solveEnd(*pair_, tf, end, q, tol, options_.maxRefineIterations) || (q.p - guess).norm() > allowed)
        failed = true;
      return;
    }
    const RefineResult r = pair_->refine(q, tf, tol, options_.maxRefineIterations);
    if (!r.converged || r.initialResidual > allowed) failed = true;
  };
  if (static_cast<int>(all.size()) >= options_.parallelThreshold) {
    tbb::parallel_for(tbb::blocked_range<size_t>(0, all.size(), 32), [&](const tbb::blocked_range<size_t>& r) {
      for (size_t n = r.begin(); n != r.end() && !failed; ++n) update(n);
    });
  } else {
    for (size_t n = 0; n < all.size() && !failed; ++n) update(n);
  }
  if (failed) return false;
  // No fold: every chord keeps its direction against the step's start, as keepOrder asks of a
  // step (here a fold is not mended: the step is taken again to the frame's time).
  for (size_t k = 0; k < out.size(); ++k)
    if (firstFold(*pair_, before[k].samples, out[k].samples, out[k].closed, nullptr) <
        gapCount(out[k].samples.size(), out[k].closed))
      return false;
  // The samples that left the faces beyond a moving end go, as after a step; one elsewhere
  // (thrown) fails the frame.
  try {
    trimToDomains(out, tf);
  } catch (const std::exception&) {
    return false;
  }
  // The frame keeps the sampling bounds as a stepped one does.
  for (Loop& l : out)
    if (!resampleLoop(*pair_, tf, options_.spacing, tol, l)) return false;
  return true;
}

void Tracker::evolve(std::vector<Loop>& loops, double& t, double target, double& h, TrackStats& st,
                     double crossing, double crossingLast, PassedFrames* passed) const {
  const ScopedSeconds timer(st.evolveSeconds);
  if (std::isnan(crossingLast)) crossingLast = crossing;
  const double crossLo = std::min(crossing, crossingLast),
               crossHi = std::max(crossing, crossingLast);
  const double dir = t1_ > t0_ ? 1 : -1;
  const double tol = 0.1 * options_.tolerance;
  // A budget of rejected steps per call: an evolution that keeps failing (samples on a crease
  // of a face, a transition the search missed) would otherwise crawl on at tiny steps; past
  // it the caller seeds afresh at the target instead.
  long rejected = 0;
  // Passed frames: the next one to make, and whether it is stepped to (its refinement from
  // inside a step failed).
  const size_t wanted = passed ? passed->times.size() : 0;
  auto pending = [&] { return passed ? passed->loops.size() : wanted; };
  auto landed = [&] {
    while (pending() < wanted && dir * (passed->times[pending()] - t) <= 0) passed->loops.push_back(loops);
  };
  bool stepToFrame = false;
  landed();
  while (dir * (target - t) > 0) {
    if (loops.empty()) {
      while (pending() < wanted) passed->loops.emplace_back();
      t = target;
      return;
    }
    const double remaining = dir * (target - t);
    double hNow = h;
    for (double te : transitionTimes_)
      if (!(te >= crossLo && te <= crossHi)) hNow = std::min(hNow, 0.5 * std::abs(te - t));
    // Land exactly on target; avoid a sliver step just before it.
    double dt = dir * (remaining <= 1.1 * hNow ? remaining : hNow);
    if (stepToFrame && pending() < wanted && dir * (passed->times[pending()] - t) <= std::abs(dt))
      dt = passed->times[pending()] - t;
    // Steps halve towards a transition time this evolution is not to cross: one that lies
    // before the target (an event not applied there) would stall it for ever (an octant of a
    // fillet's corner sphere, whose collapsed row is a boundary of no length, gave such a time).
    if (!(std::abs(dt) >= options_.minStep)) {
      std::ostringstream msg;
      msg << "Tracker: the evolution from t=" << t << " to " << target << " stalls (time step " << dt << ")";
      throw NotConverged(msg.str());
    }
    std::vector<Loop> trial = loops;
    long iterations = 0, evaluated = 0;
    bool ok = stepAll(trial, t, dt, iterations, evaluated) && keepOrder(*pair_, loops, trial);
    // Frames strictly inside the step are made from its two ends: the samples as stepped, before
    // trimming and resampling change them.
    const bool passes = ok && pending() < wanted && dir * (passed->times[pending()] - (t + dt)) < 0;
    std::vector<Loop> stepped;
    if (passes) stepped = trial;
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
      if (++rejected > options_.maxRejectedSteps) {
        std::ostringstream msg;
        msg << "Tracker: the evolution from t=" << t << " to " << target << " rejected more than "
            << options_.maxRejectedSteps << " steps";
        throw NotConverged(msg.str());
      }
      if (h < options_.minStep) {
        std::ostringstream msg;
        msg << "Tracker: the evolution did not converge at t=" << t
            << " even with the smallest time step (a transition point near this time?)";
        throw NotConverged(msg.str());
      }
      continue;
    }
    if (passes) {
      const std::vector<std::vector<Velocity>> atEnd = velocitiesAt(stepped, t + dt);
      while (pending() < wanted && dir * (passed->times[pending()] - (t + dt)) < 0) {
        std::vector<Loop> made;
        if (!interpolateLoops(loops, stepped, atEnd, t, dt, passed->times[pending()], made)) {
          stepToFrame = true;  // the step again, to that frame's time
          break;
        }
        passed->loops.push_back(std::move(made));
        ++st.denseFrames;
      }
      if (stepToFrame && pending() < wanted && dir * (passed->times[pending()] - (t + dt)) < 0) continue;
    }
    long samples = 0;
    for (const Loop& l : loops) samples += static_cast<long>(l.samples.size());
    loops.swap(trial);
    t += dt;
    const size_t made = pending();
    landed();
    if (pending() > made) stepToFrame = false;
    ++st.steps;
    st.samplesEvolved += samples;
    st.refineIterations += iterations;
    st.velocitiesEvaluated += evaluated;
    st.inserted += rs.inserted;
    st.deleted += rs.deleted;
    // Grow the step while refinement is cheap, shrink it when it works hard.
    const double mean = samples ? double(iterations) / samples : 0;
    if (mean <= 1.5)
      h = std::min(1.5 * h, maxStep_);
    else if (mean > 3)
      h *= 0.7;
  }
}

}  // namespace tracer
