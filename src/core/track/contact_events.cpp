#include "tracer/track/contact_events.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tracer {

int curveCountChange(const Event& e) {
  if (e.kind == "degenerate")
    return e.curvesBefore >= 0 && e.curvesAfter >= 0 ? e.curvesAfter - e.curvesBefore : 0;
  static const char* up[] = {"create", "split", "boundary_create", "boundary_split", "vertex_create"};
  static const char* down[] = {"annihilate", "merge", "boundary_annihilate", "boundary_merge", "vertex_annihilate"};
  for (const char* k : up)
    if (e.kind == k) return 1;
  for (const char* k : down)
    if (e.kind == k) return -1;
  return 0;
}

ContactSummary contactEvents(const std::vector<const TrackResult*>& pairs, const std::vector<double>& times,
                             double t0, double t1) {
  ContactSummary out;
  if (times.empty()) return out;
  const double dir = t1 >= t0 ? 1 : -1;
  const double range = std::abs(t1 - t0);
  const double atEvent = 1e-12 * range;  // as the tracker: events this close to a frame come before it
  const double simultaneous = 1e-9 * range;

  struct Timed {
    double t;
    int pair, index, change;
  };
  std::vector<Timed> events;
  for (int p = 0; p < static_cast<int>(pairs.size()); ++p)
    for (int k = 0; k < static_cast<int>(pairs[p]->events.size()); ++k) {
      const Event& e = pairs[p]->events[k];
      events.push_back({e.time, p, k, curveCountChange(e)});
    }
  std::stable_sort(events.begin(), events.end(),
                   [dir](const Timed& a, const Timed& b) { return dir * a.t < dir * b.t; });

  // Counts at t0: each pair's first frame less the changes of the events before it.
  std::vector<int> count(pairs.size(), 0);
  for (int p = 0; p < static_cast<int>(pairs.size()); ++p) {
    int c = pairs[p]->frames.empty() ? 0 : static_cast<int>(pairs[p]->frames.front().loops.size());
    for (const Timed& e : events)
      if (e.pair == p && dir * (e.t - times.front()) <= atEvent) c -= e.change;
    count[p] = std::max(c, 0);
  }
  auto total = [&] {
    int n = 0;
    for (int c : count) n += c;
    return n;
  };
  bool inContact = total() > 0;
  ContactInterval open;
  if (inContact) {
    out.contact = true;
    out.firstContact = t0;
    open.begin = t0;
    open.fromStart = true;
    for (const TrackResult* r : pairs)
      if (!r->frames.empty() && !r->frames.front().loops.empty() && !r->frames.front().loops.front().samples.empty()) {
        out.firstPoint = r->frames.front().loops.front().samples.front().p;
        break;
      }
  }
  auto begin = [&](double t, const Vec3& p, int pair, int index, bool exact) {
    out.events.push_back({"contact_begin", t, p, pair, index, exact});
    if (!out.contact) {
      out.contact = true;
      out.firstContact = t;
      out.firstPoint = p;
    }
    open = ContactInterval();
    open.begin = t;
    inContact = true;
  };
  auto end = [&](double t, const Vec3& p, int pair, int index, bool exact) {
    out.events.push_back({"contact_end", t, p, pair, index, exact});
    open.end = t;
    out.intervals.push_back(open);
    inContact = false;
  };

  // Which events may date a change of contact that a frame shows: the events of pair p from
  // since[p] on came after the last frame that set p's count (a frame holding a creation's or
  // annihilation's point sets none), and those from changed on after the last change of contact.
  std::vector<size_t> since(pairs.size(), 0);
  size_t changed = 0;

  // Applies the events up to `limit` (those within atEvent of it included: the tracker puts
  // them before a frame there), a group of simultaneous ones (in every pair) at a time: a group
  // changes the contact once, at its first creation (begin) or last annihilation (end).
  size_t next = 0;
  size_t touchEnd = 0;  // 1 + the index in out.events of the end of the last touch (0: none)
  auto apply = [&](double limit) {
    while (next < events.size() && dir * (events[next].t - limit) <= atEvent) {
      size_t last = next;
      while (last + 1 < events.size() && std::abs(events[last + 1].t - events[next].t) <= simultaneous &&
             dir * (events[last + 1].t - limit) <= atEvent)
        ++last;
      const bool before = total() > 0;
      int firstUp = -1, lastDown = -1;
      for (size_t k = next; k <= last; ++k) {
        count[events[k].pair] = std::max(0, count[events[k].pair] + events[k].change);
        if (events[k].change > 0 && firstUp < 0) firstUp = static_cast<int>(k);
        if (events[k].change < 0) lastDown = static_cast<int>(k);
      }
      const bool after = total() > 0;
      if (!before && after) {
        const Timed& e = events[firstUp >= 0 ? firstUp : next];
        begin(e.t, pairs[e.pair]->events[e.index].point, e.pair, e.index, true);
      } else if (before && !after) {
        const Timed& e = events[lastDown >= 0 ? lastDown : last];
        end(e.t, pairs[e.pair]->events[e.index].point, e.pair, e.index, true);
      } else if (!before && !after) {
        // A touch: curves born and gone at one instant (a rounded box's corner balls and its
        // flat face reaching a plane together: creations and vertex annihilations at one
        // time), or a contact along a curve or over an area with no curve on either side
        // (a degenerate event): the shapes meet at that instant.
        int touch = firstUp;
        for (size_t k = next; k <= last && touch < 0; ++k)
          if (pairs[events[k].pair]->events[events[k].index].kind == "degenerate") touch = static_cast<int>(k);
        if (touch >= 0) {
          const Timed& e = events[touch];
          begin(e.t, pairs[e.pair]->events[e.index].point, e.pair, e.index, true);
          end(e.t, pairs[e.pair]->events[e.index].point, e.pair, e.index, true);
          touchEnd = out.events.size();  // a frame showing the contact on drops this end
        }
      }
      next = last + 1;
      if (before != after) changed = next;
    }
  };

  for (size_t i = 0; i < times.size(); ++i) {
    apply(times[i]);
    // The frame's own counts: where they differ, the frame is right (it is what is reported).
    bool differs = false;
    for (int p = 0; p < static_cast<int>(pairs.size()); ++p) {
      // A frame at the very time of a creation or annihilation shows the contact point, not a
      // curve: its count is the events' (the carried one).
      if (!pairs[p]->frames[i].points.empty()) continue;
      // A frame the tracker does not vouch for (its curves seeded afresh after a surgery that
      // failed, which can miss a curve born a hair's breadth before it) sets no count either:
      // it does not overrule the events.
      if (!pairs[p]->frames[i].verified) continue;
      const int c = static_cast<int>(pairs[p]->frames[i].loops.size());
      if (c != count[p]) differs = true;
      count[p] = c;
    }
    if (differs) ++out.mismatches;
    const bool now = total() > 0;
    // Where the frame's counts differ from the carried ones, the change of contact the events
    // made since the previous frame is not to be trusted: if the frame is back in the state the
    // previous frame had, that change is dropped (the frames, which are what is reported, show
    // no break).
    const double previous = i > 0 ? times[i - 1] : t0;
    if (differs && now != inContact && !out.events.empty() && out.events.back().exact &&
        (dir * (out.events.back().time - previous) > 0 || touchEnd == out.events.size())) {
      const ContactEvent last = out.events.back();
      if (last.kind == "contact_end" && now && !out.intervals.empty()) {
        out.events.pop_back();
        open = out.intervals.back();
        out.intervals.pop_back();
        inContact = true;
        changed = next;
      } else if (last.kind == "contact_begin" && !now) {
        out.events.pop_back();
        inContact = false;
        changed = next;
        const bool earlier = std::any_of(out.events.begin(), out.events.end(),
                                         [](const ContactEvent& e) { return e.kind == "contact_begin"; });
        if (!earlier && out.intervals.empty()) out.contact = false;
      }
    }
    if (now != inContact) {
      // A change no event made (the kinds miscount, as where a curve passes a face's corner
      // from one pair to another, and the carried counts drift). If an event since the
      // previous frame adds a curve (a begin: the first such) or removes one (an end: the
      // last), the change is taken to be that event's, at its time and point: the frame
      // confirms that the curves it made or removed are the contact's. Only where none
      // exists is the frame's time kept, not exact. (The frames cannot tell which event it
      // was: one that changes no count, such as a 'vertex_jump', is never taken.)
      int at = -1;
      for (size_t k = changed; k < next; ++k) {
        const Timed& e = events[k];
        if (k < since[e.pair] || (now ? e.change <= 0 : e.change >= 0)) continue;
        at = static_cast<int>(k);
        if (now) break;
      }
      if (at >= 0) {
        const Timed& e = events[at];
        if (now)
          begin(e.t, pairs[e.pair]->events[e.index].point, e.pair, e.index, true);
        else
          end(e.t, pairs[e.pair]->events[e.index].point, e.pair, e.index, true);
      } else {
        Vec3 point = Vec3::Zero();
        for (const TrackResult* r : pairs)
          if (!r->frames[i].loops.empty() && !r->frames[i].loops.front().samples.empty()) {
            point = r->frames[i].loops.front().samples.front().p;
            break;
          }
        if (now)
          begin(times[i], point, -1, -1, false);
        else
          end(times[i], point, -1, -1, false);
      }
      changed = next;
    }
    for (int p = 0; p < static_cast<int>(pairs.size()); ++p)
      if (pairs[p]->frames[i].points.empty() && pairs[p]->frames[i].verified) since[p] = next;
  }
  // Events after the last frame (up to t1).
  apply(dir * std::numeric_limits<double>::infinity());
  if (inContact) {
    open.end = t1;
    open.toEnd = true;
    out.intervals.push_back(open);
  }
  return out;
}

}  // namespace tracer
