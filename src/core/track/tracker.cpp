// Tracker, scheduling: the transition and boundary points of the run, their offsets, seeding,
// and the order in which evolution (tracker_evolution.cpp) and event surgery
// (tracker_surgery.cpp) are applied between the frames.
#include "tracer/track/tracker.h"
#include "tracer/track/pole_transition.h"

#include <algorithm>
#include <map>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>

#include <Standard_Failure.hxx>

#include "tracer/core/error.h"
#include "tracer/core/timer.h"
#include "tracer/track/degenerate.h"
#include "tracer/track/events.h"

namespace tracer {
namespace {

// How an event changes the number of curves, where its kind says (0 where it does not, as
// for a degenerate transition, whose change is whatever the fresh seeds show).
int kindChange(const std::string& kind) {
  static const char* up[] = {"create", "split", "boundary_create", "boundary_split", "vertex_create"};
  static const char* down[] = {"annihilate", "merge", "boundary_annihilate", "boundary_merge",
                               "vertex_annihilate"};
  for (const char* k : up)
    if (kind == k) return 1;
  for (const char* k : down)
    if (kind == k) return -1;
  return 0;
}

int countChange(const std::vector<Event>& made) {
  int change = 0;
  for (const Event& e : made) change += kindChange(e.kind);
  return change;
}

// True if the curves after the events are as many as their kinds say (always after a
// degenerate one).
bool countExplained(const std::vector<Event>& made, int before, int after) {
  for (const Event& e : made)
    if (e.kind == "degenerate") return true;
  return after == before + countChange(made);
}

// Runs f; returns what failed, or nothing if it succeeded. A cancellation, and any failure
// where fallbacks are off, propagates.
template <class F>
std::optional<std::string> failureOf(F&& f, bool fallback) {
  try {
    f();
    return std::nullopt;
  } catch (const Cancelled&) {
    throw;
  } catch (const std::exception& ex) {
    if (!fallback) throw;
    return std::string(ex.what());
  } catch (const Standard_Failure& ex) {
    if (!fallback) throw;
    return std::string("OCCT ") + ex.GetMessageString();
  }
}

}  // namespace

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
  SpacingOptions& sp = options_.spacing;
  if (!(sp.maxSpacing > 0)) sp.maxSpacing = pair_->size() / 20;
  if (!(sp.minSpacing > 0)) sp.minSpacing = sp.maxSpacing / 10;
  if (!(sp.maxTurning > 0) || sp.minSpacing >= sp.maxSpacing)
    throw InvalidInput("Tracker: spacing bounds need 0 < minSpacing < maxSpacing and maxTurning > 0");
  const double range = std::abs(t1 - t0);
  autoMaxStep_ = !(options_.maxStep > 0);
  if (autoMaxStep_) options_.maxStep = range / 100;
  maxStep_ = options_.maxStep;
  if (!(options_.minStep > 0)) options_.minStep = range * 1e-12;
}

std::vector<double> Tracker::evenTimes(int frames) const {
  if (frames < 1) throw InvalidInput("Tracker: frames must be at least 1");
  std::vector<double> times(frames);
  for (int i = 0; i < frames; ++i) times[i] = frames == 1 ? t0_ : t0_ + (t1_ - t0_) * i / (frames - 1);
  if (frames > 1) times.back() = t1_;
  return times;
}

TrackResult Tracker::run(const std::vector<double>& requested, const ProgressCallback& progress) const {
  if (requested.empty()) throw InvalidInput("Tracker.run: no times given");
  const double dir = t1_ > t0_ ? 1 : -1;
  const double lo = std::min(t0_, t1_), hi = std::max(t0_, t1_);
  // Times computed as t0 + (t1 - t0) k / n can round a few ulps past an end: those are the end.
  const double slack = 8 * std::numeric_limits<double>::epsilon() * std::max({std::abs(lo), std::abs(hi), hi - lo});
  std::vector<double> times = requested;
  double prev = t0_;
  for (double& t : times) {
    if (!std::isfinite(t)) throw InvalidInput("Tracker.run: a time is NaN or infinite");
    if (t < lo - slack || t > hi + slack) {
      std::ostringstream msg;
      msg << "Tracker.run: time " << t << " lies outside [t0, t1] = [" << t0_ << ", " << t1_ << "]";
      throw InvalidInput(msg.str());
    }
    t = std::clamp(t, lo, hi);
    if (dir * (t - prev) < 0) throw InvalidInput("Tracker.run: times must run from t0 towards t1");
    prev = t;
  }

  // Dense frames are refined from the cubic Hermite interpolant of a step's ends, whose error
  // grows as dt^4: a step across many frames makes each of them work (a Gauss-Newton step
  // more), a shorter one costs less than it saves. So where the step bound is the tracker's
  // own, a step spans at most kFramesPerStep of the run's mean frame spacing.
  constexpr double kFramesPerStep = 5;
  maxStep_ = options_.maxStep;
  if (autoMaxStep_ && times.size() > 1)
    maxStep_ = std::min(maxStep_, kFramesPerStep * std::abs(times.back() - times.front()) /
                                      static_cast<double>(times.size() - 1));
  TrackResult result;
  TrackStats& st = result.stats;
  const double started = processCpuSeconds();
  auto finished = [&] { st.runSeconds = processCpuSeconds() - started; };
  MarchOptions march;
  march.spacing = options_.spacing;
  march.tolerance = 0.1 * options_.tolerance;  // like evolution: margin below the tolerance
  const double range = std::abs(t1_ - t0_);
  const double atEvent = 1e-12 * range;  // frames this close to an event show the state after it
  const int total = static_cast<int>(times.size());

  // The curves seeded afresh at `at` (static intersection: OCCT's seeds and the grid's, each
  // curve marched whole); false if the seeding cannot vouch for them.
  auto reseed = [&](double at, std::vector<Loop>& out, SeedReport* report = nullptr) {
    SeedReport rep;
    const ScopedSeconds timer(st.seedSeconds);
    out = seedLoops(*pair_, at, march, options_.seed, &rep);
    st.snapshotFallbacks += rep.looseSnapshots;
    if (report) *report = rep;
    return rep.complete();
  };
  auto note = [&](const std::string& what) { st.fallbackReasons.push_back(what); };
  // (Takes the loops by value: a frame made for it alone is moved in, not copied.)
  auto frame = [&](int i, std::vector<Loop> loops, double sampleTime, bool verified) {
    // A curve of no extent (its samples at one point: a segment cut down to its end) is no
    // curve; one the tracker made means it lost the curve there, so the frame is not vouched for.
    const auto degenerate = [&](const Loop& l) {
      return std::all_of(l.samples.begin(), l.samples.end(), [&](const Sample& q) {
        return (q.p - l.samples.front().p).norm() <= 1e-9 * pair_->size();
      });
    };
    const size_t before = loops.size();
    loops.erase(std::remove_if(loops.begin(), loops.end(), degenerate), loops.end());
    if (loops.size() != before) {
      st.degeneratePieces += static_cast<int>(before - loops.size());
      verified = false;
    }
    for (Loop& l : loops) std::vector<SampleMotion>().swap(l.motion);  // the evolution's own
    result.frames.push_back({times[i], std::move(loops), sampleTime, verified, {}});
    if (!verified) ++st.unverifiedFrames;
    if (progress && !progress(i + 1, total, times[i])) throw Cancelled("Tracker.run: cancelled");
  };

  // Two static faces: the same curves at every time, and no events.
  if (pair_->a().isStatic() && pair_->b().isStatic()) {
    std::vector<Loop> loops;
    const bool ok = reseed(t0_, loops, &st.seed);
    for (int i = 0; i < total; ++i) frame(i, loops, times[i], ok);
    finished();
    return result;
  }

  // Events strictly inside the run, in its direction: interior transitions and boundary points.
  struct Scheduled {
    double t = 0;
    bool boundary = false;
    size_t index = 0;  // into result.transitions or result.boundaryPoints
  };
  std::vector<Scheduled> events;
  transitionTimes_.clear();
  bool searched = true;  // false: the transition search failed, every frame is seeded afresh
  if (options_.events) {
    if (const auto failure = failureOf(
            [&] {
              const ScopedSeconds timer(st.searchSeconds);
              result.transitions = findTransitionPoints(*pair_, t0_, t1_, options_.transitions);
              // Transitions at a pole of a parametrisation, where the system above is singular;
              // one the interior search also found (next to the pole) is kept once.
              PoleStats ps;
              for (TransitionPoint& p : findPoleTransitions(*pair_, t0_, t1_, options_.transitions, &ps)) {
                const bool found = std::any_of(result.transitions.begin(), result.transitions.end(),
                                               [&](const TransitionPoint& q) {
                                                 return std::abs(q.t - p.t) <= 1e-7 * range &&
                                                        (q.point - p.point).norm() <= 1e-4 * pair_->size();
                                               });
                if (!found) result.transitions.push_back(std::move(p));
                else ++st.poleDuplicates;
              }
              st.polePasses += ps.passes;
              std::stable_sort(result.transitions.begin(), result.transitions.end(),
                               [](const TransitionPoint& x, const TransitionPoint& y) { return x.t < y.t; });
            },
            options_.fallback)) {
      searched = false;
      note("transition search: " + *failure);
    }
    // Steps slow down near the events that are applied (degenerate ones too: degenerate.h).
    for (size_t k = 0; k < result.transitions.size(); ++k) {
      const TransitionPoint& p = result.transitions[k];
      transitionTimes_.push_back(p.t);
      events.push_back({p.t, false, k});
    }
    if (options_.boundaries && searched) {
      // Where the faces touch along a curve or over an area, their boundaries may run inside
      // each other there, where boundary points cannot be classified: the curves are seeded
      // afresh after such a contact anyway, and a curve that later crosses a boundary without
      // an event is seeded afresh where it went (the evolution's fallback).
      const bool contact = std::any_of(result.transitions.begin(), result.transitions.end(),
                                       [](const TransitionPoint& p) { return p.dimension > 0; });
      BoundaryStats bst;
      try {
        const ScopedSeconds timer(st.boundarySeconds);
        result.boundaryPoints = findBoundaryPoints(*pair_, t0_, t1_, options_.transitions.solver, &bst);
      } catch (const Cancelled&) {
        throw;
      } catch (const std::exception& ex) {
        if (!contact && !options_.fallback) throw;
        result.boundaryPoints.clear();
        if (!contact) {
          searched = false;
          note(std::string("boundary point search: ") + ex.what());
        }
      }
      for (size_t k = 0; k < result.boundaryPoints.size(); ++k) {
        transitionTimes_.push_back(result.boundaryPoints[k].t);
        events.push_back({result.boundaryPoints[k].t, true, k});
      }
      // An edge lying on the other face at one instant: a degenerate contact along a curve,
      // after which the curves are seeded afresh (once for a time, whatever edges share it).
      for (const EdgeContact& c : bst.edgeContacts) {
        if (std::any_of(result.transitions.begin(), result.transitions.end(), [&](const TransitionPoint& q) {
              return q.type == TransitionType::Degenerate && std::abs(q.t - c.t) <= 1e-9 * range;
            }))
          continue;
        TransitionPoint p;
        p.type = TransitionType::Degenerate;
        p.dimension = 1;
        p.t = c.t;
        p.s = c.s;
        p.sh = c.sh;
        p.point = c.point;
        p.extentLo = c.extentLo;
        p.extentHi = c.extentHi;
        ++st.edgeContacts;
        result.transitions.push_back(p);
        transitionTimes_.push_back(p.t);
        events.push_back({p.t, false, result.transitions.size() - 1});
      }
    }
    std::stable_sort(events.begin(), events.end(),
                     [](const Scheduled& x, const Scheduled& y) { return x.t < y.t; });
    if (dir < 0) std::reverse(events.begin(), events.end());
  }
  if (!searched) {
    // What always works, at the cost of a static intersection per frame: no events are known.
    result.transitions.clear();
    result.boundaryPoints.clear();
    for (int i = 0; i < total; ++i) {
      std::vector<Loop> loops;
      const bool ok = reseed(times[i], loops, i == 0 ? &st.seed : nullptr);
      ++st.seededFrames;
      frame(i, loops, times[i], ok);
    }
    finished();
    return result;
  }
  // The offset dt_p of each event: from the surgery radius, then small enough that no frame,
  // no other event and no end of the run falls within it (but the frames on an extremum's loop
  // side, which curvesNearExtremum makes at their own times: a loop that small, the surfaces
  // nearly tangent all along it, would stall the evolution to them).
  const double radius = options_.eventRadius * pair_->size();
  // Events within this fraction of the range of each other are simultaneous.
  constexpr double kSimultaneous = 1e-8;
  // An interior extremum's loop exists on one side of it in time: +1 after it (a creation in
  // the run's direction), -1 before it (an annihilation); 0 for the other events.
  auto loopSide = [&](const Scheduled& e) {
    if (e.boundary) return 0.0;
    const TransitionType type = result.transitions[e.index].type;
    if (type != TransitionType::Minimum && type != TransitionType::Maximum) return 0.0;
    return (type == TransitionType::Minimum) == (dir > 0) ? 1.0 : -1.0;
  };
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
    // Frames on an extremum's loop side within its offset do not limit it: curvesNearExtremum
    // makes them.
    const double side = loopSide(e);
    const double unlimited = d;
    for (double f : times)
      if (!(side * dir * (f - e.t) > 0 && std::abs(f - e.t) <= unlimited)) limit(f, 0.5);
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
  std::vector<Loop> loops;
  // The loops are those of a complete seeding carried through events whose counts agree.
  bool vouched = reseed(t, loops, &st.seed);
  double h = maxStep_;

  // Evolves to `target`; where the evolution fails (a transition the search missed, a curve
  // that left a face where no boundary point was found), seeds the curves afresh there. The
  // fresh curves are vouched for if they are as many as the evolved ones were (no event lies
  // between); while they are not, every step seeds afresh, until two seedings agree.
  auto advance = [&](double target) {
    if (!(dir * (target - t) > 0)) return;
    const size_t before = loops.size();
    if (!vouched) {
      ++st.seededFrames;
      vouched = reseed(target, loops) && loops.size() == before;
      t = target;
      h = maxStep_;
      return;
    }
    const auto failure = failureOf([&] { evolve(loops, t, target, h, st); }, options_.fallback);
    if (!failure) return;
    ++st.evolutionReseeds;
    note("evolution to t=" + std::to_string(target) + ": " + *failure);
    vouched = reseed(target, loops) && loops.size() == before;
    t = target;
    h = maxStep_;
  };

  // Frames from..to, each evolved to in its own evolution.
  auto stepEach = [&](int from, int to) {
    for (int k = from; k <= to; ++k) {
      advance(times[k]);
      frame(k, loops, t, vouched);
    }
  };
  // Frames at an event's very time, made when the event is applied (curvesAtEvents) and emitted
  // in their turn.
  std::map<int, Frame> atEvents;
  // Frames i..j, with no event due before frame j, in one evolution: the frames before j are
  // made on the way (dense output: TrackOptions::denseFrames). Where the evolution fails, the
  // curves are seeded afresh at the first frame not made, and the rest go frame by frame.
  auto advanceFrames = [&](int i, int j) {
    // A frame at or before the current time (an event at its very time was just applied) shows
    // the curves as they are, at their own time.
    for (; i <= j && !(dir * (times[i] - t) > 0); ++i) {
      const auto made = atEvents.find(i);
      if (made == atEvents.end()) {
        frame(i, loops, t, vouched);  // the curves just after an event (sampleTime says so)
        continue;
      }
      frame(i, std::move(made->second.loops), made->second.sampleTime, made->second.verified && vouched);
      result.frames.back().points = std::move(made->second.points);
      atEvents.erase(made);
    }
    if (i > j) return;
    if (j == i || !vouched || !options_.denseFrames) {
      stepEach(i, j);
      return;
    }
    PassedFrames passed;
    passed.times.assign(times.begin() + i, times.begin() + j);
    const size_t before = loops.size();
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const auto failure = failureOf([&] { evolve(loops, t, times[j], h, st, nan, nan, &passed); }, options_.fallback);
    for (size_t k = 0; k < passed.loops.size(); ++k)
      frame(i + static_cast<int>(k), std::move(passed.loops[k]), times[i + static_cast<int>(k)], vouched);
    if (!failure) {
      frame(j, loops, t, vouched);
      return;
    }
    ++st.evolutionReseeds;
    const int first = i + static_cast<int>(passed.loops.size());
    note("evolution to t=" + std::to_string(times[first]) + ": " + *failure);
    vouched = reseed(times[first], loops) && loops.size() == before;
    t = times[first];
    h = maxStep_;
    frame(first, loops, t, vouched);
    stepEach(first + 1, j);
  };
  // Frames made by one evolution at most: progress is reported (and cancelling honoured) at
  // least this often.
  constexpr int kFramesPerEvolution = 50;

  // Applies events[first..last]: by surgery, then closer to the event (1/8 and 1/64 of the
  // offset: a surgery disk 2.8 and 8 times smaller, which other arcs near the point leave) where
  // that fails or leaves a count its kinds do not explain, else by seeding afresh after it.
  auto applyGroupSurgery = [&](size_t first, size_t last, size_t degenerate, std::vector<int>& pending) {
    std::vector<const TransitionPoint*> interior;
    std::vector<const BoundaryPoint*> boundary;
    for (size_t k = first; k <= last; ++k) {
      if (events[k].boundary)
        boundary.push_back(&result.boundaryPoints[events[k].index]);
      else
        interior.push_back(&result.transitions[events[k].index]);
    }
    const bool apex = std::any_of(boundary.begin(), boundary.end(),
                                  [](const BoundaryPoint* p) { return p->kind == BoundaryPointKind::Apex; });
    double offset = 1e300;
    if (degenerate <= last)
      offset = offsetFor(degenerate, first, last);
    else
      for (size_t k = first; k <= last; ++k)
        // An apex group is seeded afresh after it: the surgery radii of its other events do not
        // matter, the apexes' own offsets keep the fresh curves away from the apex (a march
        // that passes an apex very closely can jump across it).
        if (!apex || (events[k].boundary && result.boundaryPoints[events[k].index].kind == BoundaryPointKind::Apex))
          offset = std::min(offset, offsetFor(k, first, last));
    advance(events[first].t - dir * offset);
    // A frame at the group's very time: its curves at that time, from those just before it.
    for (int fi = 0; fi < total; ++fi) {
      if (std::abs(times[fi] - events[first].t) > atEvent && std::abs(times[fi] - events[last].t) > atEvent) continue;
      Frame f;
      const auto failure = failureOf([&] {
        if (!curvesAtEvents(interior, boundary, offset, loops, t, times[fi], st, f)) f.verified = false;
      }, true);
      if (failure) {
        note("frame at an event's time t=" + std::to_string(times[fi]) + ": " + *failure);
        f.verified = false;
      }
      if (f.verified)
        atEvents[fi] = std::move(f);
      else
        pending.push_back(fi);  // made from the curves after the group, when it is applied
    }
    // Frames within the offset of a lone extremum, on its loop's side: the loop there is made
    // from the quadric's contour at their own times.
    if (first == last && degenerate > last && loopSide(events[first]) != 0) {
      const double side = loopSide(events[first]);
      const TransitionPoint& p = result.transitions[events[first].index];
      for (int fi = 0; fi < total; ++fi) {
        const double gap = dir * (times[fi] - p.t);
        if (!(side * gap > atEvent && std::abs(gap) <= offset)) continue;
        Frame f;
        const auto failure = failureOf([&] {
          f.verified = curvesNearExtremum(p, offset, loops, t, times[fi], st, f);
        }, true);
        if (failure) note("frame near an event at t=" + std::to_string(times[fi]) + ": " + *failure);
        if (!failure && f.verified) {
          ++st.nearEventFrames;
          atEvents[fi] = std::move(f);
        }
      }
    }
    const int before = static_cast<int>(loops.size());
    if (apex && first == last) {
      // An apex alone: a loop born or dying round it is marched from the apex's picture, or
      // removed; arcs passing over it are cut out and re-joined on its other side.
      const std::vector<Loop> saved = loops;
      const double tSaved = t, hSaved = h;
      const BoundaryPoint& p = *boundary.front();
      const auto thrown = failureOf([&] { applyApex(p, offset, loops, t, h, st); }, true);
      std::vector<Event> made = eventsWithoutSurgery({}, boundary, offset, before, static_cast<int>(loops.size()));
      if (!thrown && countExplained(made, before, static_cast<int>(loops.size()))) {
        made.front().reseeded = false;
        result.events.insert(result.events.end(), made.begin(), made.end());
        return;
      }
      ++st.fallbacks;
      note("apex surgery at t=" + std::to_string(p.t) + ": " +
           (thrown ? *thrown : std::to_string(loops.size()) + " curves where its kind explains " +
                                   std::to_string(before + countChange(made))));
      loops = saved;
      t = tSaved;
      h = hSaved;
    }
    if (apex) {
      // A tool through an apex beside other events, or where the surgery above failed: the
      // surface has no tangent plane there, so the curves are seeded afresh
      // just after it, as many as the events' kinds say (else the frames are not vouched for
      // until two seedings agree).
      const double after = events[last].t + dir * offset;
      const bool complete = reseed(after, loops);
      t = after;
      h = maxStep_;
      std::vector<Event> made = eventsWithoutSurgery(interior, boundary, offset, before,
                                                     static_cast<int>(loops.size()));
      for (Event& e : made) e.reseeded = e.detail != "apex";
      std::stable_sort(made.begin(), made.end(),
                       [&](const Event& x, const Event& y) { return dir * (x.time - y.time) < 0; });
      vouched = complete && countExplained(made, before, static_cast<int>(loops.size()));
      if (!vouched) note("apex event at t=" + std::to_string(events[first].t) + ": " + std::to_string(loops.size()) +
                         " curves after it where its events explain " + std::to_string(before + countChange(made)));
      result.events.insert(result.events.end(), made.begin(), made.end());
      return;
    }
    const std::vector<Loop> saved = loops;
    const double tSaved = t, hSaved = h;
    std::string failure;
    constexpr double kCloser[] = {1, 1.0 / 8, 1.0 / 64};
    for (int attempt = 0; attempt < 3; ++attempt) {
      const double off = offset * kCloser[attempt];
      bool applied = false;
      const auto thrown = failureOf([&] {
        if (attempt > 0) {
          loops = saved;
          t = tSaved;
          h = hSaved;
          evolve(loops, t, events[first].t - dir * off, h, st);
        }
        std::vector<Event> made;
        if (degenerate <= last)
          made.push_back(applyEvent(result.transitions[events[degenerate].index], off, loops, t, h, st));
        else if (!events[first].boundary)
          made.push_back(applyEvent(*interior.front(), off, loops, t, h, st));
        else
          made = applyBoundaryEvents(boundary, off, loops, t, h, st);
        if (countExplained(made, before, static_cast<int>(loops.size()))) {
          if (attempt > 0) ++st.retries;
          result.events.insert(result.events.end(), made.begin(), made.end());
          applied = true;
          return;
        }
        std::ostringstream msg;
        msg << "the surgery left " << loops.size() << " curves where its events explain "
            << before + countChange(made);
        failure = msg.str();
      }, options_.fallback);
      if (applied) return;
      if (thrown) failure = *thrown;
      if (!options_.fallback) throw NotConverged("Tracker: " + failure);
    }
    ++st.fallbacks;
    note("event at t=" + std::to_string(events[first].t) + ": " + failure);
    const double after = events[last].t + dir * offset;
    const bool complete = reseed(after, loops);
    t = after;
    h = maxStep_;
    const std::vector<Event> made = eventsWithoutSurgery(interior, boundary, offset, before,
                                                         static_cast<int>(loops.size()));
    vouched = complete && countExplained(made, before, static_cast<int>(loops.size()));
    result.events.insert(result.events.end(), made.begin(), made.end());
  };

  // Event k is applied before frame i: it falls before it, or it is an annihilation whose
  // loop's last moments hold the frame (made by curvesNearExtremum when it is applied).
  std::vector<double> window(events.size(), -1);  // an annihilation's offset, once computed
  auto due = [&](size_t k, int i) {
    const double gap = dir * (events[k].t - times[i]);
    if (gap <= atEvent) return true;
    if (loopSide(events[k]) >= 0) return false;
    if (window[k] < 0) window[k] = offsetFor(k, k, k);
    return gap <= window[k];
  };
  // A group, then its frames at its very time that curvesAtEvents could not make: the curves
  // after it refined back to that time, else those curves as they are, not vouched for.
  auto applyGroup = [&](size_t first, size_t last, size_t degenerate) {
    std::vector<int> pending;
    applyGroupSurgery(first, last, degenerate, pending);
    for (int fi : pending) {
      Frame f;
      const auto failure = failureOf([&] {
        f.verified = curvesRefinedBack(loops, times[fi], degenerate <= last, f);
      }, true);
      if (failure || !f.verified) {
        f = Frame();
        f.loops = loops;
        f.sampleTime = t;
        f.verified = false;
      } else {
        ++st.refinedBackFrames;
      }
      atEvents[fi] = std::move(f);
    }
  };
  size_t next = 0;
  for (int i = 0; i < total; ++i) {
    while (next < events.size() && due(next, i)) {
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
      size_t end = next;
      while (end + 1 < events.size() && std::abs(events[end + 1].t - events[next].t) <= kSimultaneous * range)
        ++end;
      for (size_t k = next; k <= end && degenerate == events.size(); ++k)
        if (!events[k].boundary && result.transitions[events[k].index].type == TransitionType::Degenerate)
          degenerate = k;
      if (degenerate < events.size()) last = end;
      // An apex event seeds the curves afresh after it (applyGroup): the events within its
      // own offset of it (a saddle next to the apex) join its group, so that the seeding falls
      // after them all, not in the narrow gap between (never past the frame, though).
      if (degenerate == events.size()) {
        auto within = [&](size_t apex, size_t k) {
          if (!events[apex].boundary) return false;
          const BoundaryPoint& p = result.boundaryPoints[events[apex].index];
          return p.kind == BoundaryPointKind::Apex &&
                 std::abs(events[k].t - events[apex].t) <= boundaryOffsetForRadius(p, radius);
        };
        bool grew = true;
        while (grew && last + 1 < events.size() && dir * (events[last + 1].t - times[i]) <= atEvent) {
          grew = false;
          const size_t k = last + 1;
          for (size_t a = next; a <= last && !grew; ++a) grew = within(a, k) || within(k, a);
          if (grew) last = k;
        }
      }
      applyGroup(next, last, degenerate);
      next = last + 1;
    }
    int j = i;
    while (j + 1 < total && j - i + 1 < kFramesPerEvolution &&
           !(next < events.size() && due(next, j + 1)))
      ++j;
    advanceFrames(i, j);
    i = j;
  }
  finished();
  return result;
}

TrackResult track(std::shared_ptr<const DeformingSurface> a, std::shared_ptr<const DeformingSurface> b,
                  double t0, double t1, int frames, const TrackOptions& options) {
  const Tracker tracker(std::move(a), std::move(b), t0, t1, options);
  return tracker.run(tracker.evenTimes(frames));
}

}  // namespace tracer
