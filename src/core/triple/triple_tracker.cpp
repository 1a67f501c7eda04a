#include "tracer/triple/triple_tracker.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "tracer/core/error.h"

namespace tracer {
namespace {

double seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

struct Tracked {
  TripleVector y;
  int id = -1;
};

// What happens to a pair event's pair at one moment of the run.
enum class Action {
  Create,       // creation time: record the event; the pair is given by eventPair() for a while
  Instantiate,  // end of the creation window: the pair becomes two tracked points
  Hold,         // start of the annihilation window: the pair leaves the tracked points
  Annihilate,   // annihilation time: record the event; the pair is gone
  Degenerate,   // a degenerate event: march to just before it, seed afresh just after it
};

struct Moment {
  double time;
  int event;
  Action action;
};

}  // namespace

TripleTracker::TripleTracker(std::shared_ptr<const DeformingSurface> a,
                             std::shared_ptr<const DeformingSurface> b,
                             std::shared_ptr<const DeformingSurface> c, TripleTrackOptions options)
    : surfaces_(std::move(a), std::move(b), std::move(c)), options_(std::move(options)) {}

TripleTrackResult TripleTracker::run(const std::vector<double>& times, const TripleProgress& progress) const {
  if (times.empty()) throw InvalidInput("triple points: no times");
  for (double t : times)
    if (!std::isfinite(t)) throw InvalidInput("triple points: a time is not finite");
  const double t0 = times.front(), tEnd = times.back();
  const double dir = tEnd >= t0 ? 1 : -1;
  for (size_t i = 1; i < times.size(); ++i)
    if (dir * (times[i] - times[i - 1]) < 0) throw InvalidInput("triple points: times must be monotone");
  const TripleSurfaces& S = surfaces_;
  const double tol = options_.tolerance * S.size();
  TripleMarchOptions marchOptions = options_.march;
  marchOptions.tolerance = options_.tolerance;
  TripleTrackResult res;

  // Pair events over the whole run, in the run's direction, each with its window half-width.
  auto clock = std::chrono::steady_clock::now();
  if (options_.events && tEnd != t0) {
    TripleEventOptions eo;
    eo.solver = options_.solver;
    eo.tolerance = options_.tolerance;
    res.pairEvents = findTripleEvents(S, t0, tEnd, eo, &res.stats.eventSolve);
  }
  res.stats.eventSeconds = seconds(clock);
  std::vector<TripleEvent> events, degenerate;
  for (const TripleEvent& e : res.pairEvents) (e.degenerate ? degenerate : events).push_back(e);
  if (dir < 0) {
    std::reverse(events.begin(), events.end());
    std::reverse(degenerate.begin(), degenerate.end());
  }
  const double span = std::abs(tEnd - t0);
  const double radius = options_.eventRadius * S.size();
  std::vector<double> window(events.size());
  std::vector<bool> creates(events.size());
  for (size_t i = 0; i < events.size(); ++i) {
    double w = std::min(eventTimeScale(S, events[i], radius), 0.25 * span);
    for (size_t j = 0; j < events.size(); ++j)
      if (j != i) w = std::min(w, 0.25 * std::abs(events[j].point.t - events[i].point.t));
    window[i] = w;
    creates[i] = (dir > 0) == events[i].createsForward();
  }

  // Seeds at t0; points of pairs whose event window holds t0 are given by the event instead.
  clock = std::chrono::steady_clock::now();
  std::vector<TriplePoint> seeds;
  {
    TripleSeedOptions so;
    so.solver = options_.solver;
    so.tolerance = options_.tolerance;
    seeds = findTriplePoints(S, t0, so, &res.stats.seedSolve);
  }
  res.stats.seedSeconds = seconds(clock);
  res.stats.seeds = static_cast<long>(seeds.size());
  std::sort(seeds.begin(), seeds.end(), [](const TriplePoint& a, const TriplePoint& b) {
    return std::lexicographical_compare(a.point.data(), a.point.data() + 3, b.point.data(), b.point.data() + 3);
  });
  int nextId = 0;
  std::vector<Tracked> tracked;
  std::vector<std::array<int, 2>> pairIds(events.size(), {-1, -1});
  std::vector<bool> live(events.size(), false);  // the pair is given by eventPair() now
  std::vector<Moment> moments;
  for (size_t i = 0; i < events.size(); ++i) {
    const double te = events[i].point.t, w = window[i];
    const int e = static_cast<int>(i);
    if (creates[i]) {
      moments.push_back({te, e, Action::Create});
      moments.push_back({te + dir * w, e, Action::Instantiate});
    } else {
      moments.push_back({te - dir * w, e, Action::Hold});
      moments.push_back({te, e, Action::Annihilate});
    }
  }
  // A degenerate event gets a window of 1e-6 of the run (less near other events); its moment is
  // sorted at the event time, so that a frame at that very time shows the points just after it.
  std::vector<double> degenerateWindow(degenerate.size());
  for (size_t i = 0; i < degenerate.size(); ++i) {
    double w = 1e-6 * span;
    for (const TripleEvent& o : res.pairEvents)
      if (&o != &degenerate[i] && o.point.t != degenerate[i].point.t)
        w = std::min(w, 0.25 * std::abs(o.point.t - degenerate[i].point.t));
    degenerateWindow[i] = w;
    moments.push_back({degenerate[i].point.t, static_cast<int>(i), Action::Degenerate});
  }
  std::stable_sort(moments.begin(), moments.end(),
                   [dir](const Moment& a, const Moment& b) { return dir * a.time < dir * b.time; });
  std::vector<bool> claimed(seeds.size(), false);
  for (size_t i = 0; i < events.size(); ++i) {
    const double te = events[i].point.t;
    const bool near = creates[i] ? dir * (te - t0) < window[i] : dir * (te - dir * window[i] - t0) <= 0;
    if (!near) continue;
    for (size_t k = 0; k < seeds.size(); ++k)
      if ((seeds[k].point - events[i].point.point).norm() <= 4 * radius) claimed[k] = true;
  }
  for (size_t k = 0; k < seeds.size(); ++k)
    if (!claimed[k]) tracked.push_back({seeds[k].vector(), nextId++});
  size_t nextMoment = 0;
  // Hold moments at or before t0 (the run starts inside an annihilation window).
  while (nextMoment < moments.size() && moments[nextMoment].action == Action::Hold &&
         dir * (moments[nextMoment].time - t0) <= 0) {
    const int e = moments[nextMoment].event;
    pairIds[e] = {nextId, nextId + 1};
    nextId += 2;
    live[e] = true;
    ++nextMoment;
  }

  clock = std::chrono::steady_clock::now();
  double marchClock = 0;
  auto marchAll = [&](double t) {
    const auto c = std::chrono::steady_clock::now();
    for (size_t k = 0; k < tracked.size();) {
      if (dir * (t - tracked[k].y(6)) <= 0) {
        ++k;
        continue;
      }
      if (marchTriplePoint(S, tracked[k].y, t, marchOptions, &res.stats.march) == TripleMarchStatus::LeftDomain) {
        TripleTrackEvent ev;
        ev.kind = "triple_exit";
        ev.point = S.point(tracked[k].y);
        ev.point.id = tracked[k].id;
        ev.time = ev.point.t;
        ev.ids[0] = tracked[k].id;
        res.events.push_back(ev);
        tracked.erase(tracked.begin() + static_cast<long>(k));
        continue;
      }
      ++k;
    }
    marchClock += seconds(c);
  };
  auto record = [&](int e, const char* kind) {
    TripleTrackEvent ev;
    ev.kind = kind;
    ev.time = events[e].point.t;
    ev.point = events[e].point;
    ev.ids[0] = pairIds[e][0];
    ev.ids[1] = pairIds[e][1];
    res.events.push_back(ev);
  };

  for (size_t f = 0; f < times.size(); ++f) {
    const double tf = times[f];
    for (; nextMoment < moments.size() && dir * (moments[nextMoment].time - tf) <= 0; ++nextMoment) {
      const Moment& m = moments[nextMoment];
      const int e = m.event;
      switch (m.action) {
        case Action::Create:
          pairIds[e] = {nextId, nextId + 1};
          nextId += 2;
          live[e] = true;
          record(e, "triple_create");
          break;
        case Action::Instantiate: {
          marchAll(m.time);
          const std::array<TriplePoint, 2> pair = eventPair(S, events[e], m.time, tol);
          for (int k = 0; k < 2; ++k) tracked.push_back({pair[k].vector(), pairIds[e][k]});
          live[e] = false;
          break;
        }
        case Action::Hold: {
          marchAll(m.time);
          // The pair: the two tracked points nearest the event point, within reach.
          std::vector<std::pair<double, size_t>> near;
          for (size_t k = 0; k < tracked.size(); ++k)
            near.push_back({(S.point(tracked[k].y).point - events[e].point.point).norm(), k});
          std::sort(near.begin(), near.end());
          if (near.size() < 2 || near[1].first > 4 * radius)
            throw NotConverged("triple points: the pair annihilated at t = " + std::to_string(events[e].point.t) +
                               " was not found near its point");
          pairIds[e] = {tracked[near[0].second].id, tracked[near[1].second].id};
          const size_t hi = std::max(near[0].second, near[1].second), lo = std::min(near[0].second, near[1].second);
          tracked.erase(tracked.begin() + static_cast<long>(hi));
          tracked.erase(tracked.begin() + static_cast<long>(lo));
          live[e] = true;
          break;
        }
        case Action::Annihilate:
          live[e] = false;
          record(e, "triple_annihilate");
          break;
        case Action::Degenerate: {
          const TripleEvent& d = degenerate[e];
          const double before = d.point.t - dir * degenerateWindow[e], after = d.point.t + dir * degenerateWindow[e];
          marchAll(before);
          TripleSeedOptions so;
          so.solver = options_.solver;
          so.tolerance = options_.tolerance;
          std::vector<TriplePoint> fresh = findTriplePoints(S, after, so, &res.stats.seedSolve);
          std::vector<bool> taken(fresh.size(), false);
          std::vector<Tracked> kept;
          int dropped = 0;
          for (Tracked q : tracked) {
            // A point marched across the event keeps its id if it lands on a fresh seed.
            bool ok = false;
            try {
              ok = marchTriplePoint(S, q.y, after, marchOptions, &res.stats.march) == TripleMarchStatus::Reached;
            } catch (const NotConverged&) {
            }
            size_t best = fresh.size();
            for (size_t k = 0; ok && k < fresh.size(); ++k)
              if (!taken[k] && (fresh[k].point - S.point(q.y).point).norm() <= 1e-6 * S.size() &&
                  (best == fresh.size() || (fresh[k].point - S.point(q.y).point).norm() <
                                               (fresh[best].point - S.point(q.y).point).norm()))
                best = k;
            if (best < fresh.size()) {
              taken[best] = true;
              kept.push_back(q);
            } else {
              ++dropped;
            }
          }
          int added = 0;
          for (size_t k = 0; k < fresh.size(); ++k)
            if (!taken[k]) {
              kept.push_back({fresh[k].vector(), nextId++});
              ++added;
            }
          tracked.swap(kept);
          TripleTrackEvent ev;
          ev.kind = "degenerate";
          ev.time = d.point.t;
          ev.point = d.point;
          ev.ids[0] = dropped;
          ev.ids[1] = added;
          res.events.push_back(ev);
          break;
        }
      }
    }
    marchAll(tf);
    TripleFrame frame;
    frame.time = tf;
    // A reported point is polished onto all three surfaces to a tenth of the tolerance (the
    // march keeps it within the tolerance relative to the size, which is coarser).
    auto polished = [&](TripleVector y, int id) {
      TripleVector z = y;
      if (refineTriplePoint(S, z, 0.1 * options_.tolerance, 8).converged) y = z;
      TriplePoint p = S.point(y);
      p.id = id;
      return p;
    };
    for (const Tracked& q : tracked) frame.points.push_back(polished(q.y, q.id));
    for (size_t e = 0; e < events.size(); ++e) {
      if (!live[e]) continue;
      const std::array<TriplePoint, 2> pair = eventPair(S, events[e], tf, tol);
      for (int k = 0; k < 2; ++k) frame.points.push_back(polished(pair[k].vector(), pairIds[e][k]));
    }
    res.frames.push_back(std::move(frame));
    if (progress && !progress(static_cast<int>(f + 1), static_cast<int>(times.size()), tf))
      throw Cancelled("triple points: cancelled");
  }
  res.stats.marchSeconds = marchClock;
  return res;
}

TripleTrackResult trackTriplePoints(std::shared_ptr<const DeformingSurface> a,
                                    std::shared_ptr<const DeformingSurface> b,
                                    std::shared_ptr<const DeformingSurface> c,
                                    const std::vector<double>& times, const TripleTrackOptions& options) {
  return TripleTracker(std::move(a), std::move(b), std::move(c), options).run(times);
}

}  // namespace tracer
