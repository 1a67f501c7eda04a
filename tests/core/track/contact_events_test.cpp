// contactEvents (contact_events.h) on hand-made track results: each case gives every face pair's
// true curve count over [0, 1] (piecewise constant) and the events the tracker reported, whose
// kinds may miscount the way a curve passing a face's corner makes them miscount. The frames are
// made from the true counts (a frame at an event's time shows the curves just after it in the
// run's direction; at a creation or annihilation there it holds the contact point, as the
// tracker's frames do), the events' points are (pair, time, 1). Every case runs forward or
// backward; a backward case is the forward one's mirror: the kinds turned round (a creation is
// an annihilation), each pair's events in the run's order.
#include "tracer/track/contact_events.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

namespace tracer {
namespace {

struct PairTruth {
  int initial = 0;                            // the count at t = 0 (just after it)
  std::vector<std::pair<double, int>> steps;  // from this time on (forward), this count
  int at(double t) const {
    int n = initial;
    for (const auto& s : steps)
      if (s.first <= t) n = s.second;
    return n;
  }
};

struct EventSpec {
  int pair;
  std::string kind;  // forward
  double time;
};

struct Expected {
  std::string kind;  // contact_begin, contact_end
  double time;
  bool exact;
  int event;  // index in the case's events (-1: seen at a frame)
};

struct Case {
  std::string name;
  bool backward = false;
  std::vector<PairTruth> pairs;
  std::vector<EventSpec> events;                     // forward, in time order
  std::vector<Expected> contact;                     // in the run's order
  std::vector<std::pair<double, double>> intervals;  // (begin, end) in the run's order
  int mismatches = 0;  // frames whose counts differ from the carried ones
  int frames = 11;     // frames every 0.1 from the run's start
  // Frames (pair, time) the tracker did not vouch for, shown without curves (a surgery that
  // failed a hair's breadth after a creation, its fresh seeding too coarse to find the loop).
  std::vector<std::pair<int, double>> unvouched;
};

void PrintTo(const Case& c, std::ostream* os) {
  *os << c.name << (c.backward ? "_backward" : "_forward");
}

std::string turned(const std::string& kind) {
  static const std::map<std::string, std::string> m = {{"create", "annihilate"},
                                                       {"split", "merge"},
                                                       {"boundary_create", "boundary_annihilate"},
                                                       {"boundary_split", "boundary_merge"},
                                                       {"vertex_create", "vertex_annihilate"},
                                                       {"loop_opens", "segment_closes"}};
  for (const auto& [a, b] : m) {
    if (kind == a) return b;
    if (kind == b) return a;
  }
  return kind;  // vertex_jump, switch: the same both ways
}

Vec3 eventPoint(int pair, double time) { return Vec3(pair, time, 1); }

struct Built {
  std::vector<TrackResult> results;
  std::vector<double> times;
  double t0 = 0, t1 = 1;
  std::vector<std::pair<int, int>> where;  // per case event: (pair, index in that pair's events)
};

Built build(const Case& c) {
  Built b;
  const double dir = c.backward ? -1 : 1;
  b.t0 = c.backward ? 1 : 0;
  b.t1 = c.backward ? 0 : 1;
  for (int i = 0; i < c.frames; ++i) b.times.push_back(c.backward ? (10 - i) / 10.0 : i / 10.0);
  b.results.resize(c.pairs.size());
  b.where.assign(c.events.size(), {-1, -1});
  std::vector<int> order;
  for (int k = 0; k < static_cast<int>(c.events.size()); ++k) order.push_back(k);
  if (c.backward) std::reverse(order.begin(), order.end());
  for (int k : order) {
    const EventSpec& s = c.events[k];
    Event e;
    e.kind = c.backward ? turned(s.kind) : s.kind;
    e.time = s.time;
    e.point = eventPoint(s.pair, s.time);
    b.where[k] = {s.pair, static_cast<int>(b.results[s.pair].events.size())};
    b.results[s.pair].events.push_back(e);
  }
  for (int p = 0; p < static_cast<int>(c.pairs.size()); ++p)
    for (double t : b.times) {
      Frame f;
      f.time = f.sampleTime = t;
      const int n = c.pairs[p].at(t + dir * 1e-6);  // just after t in the run's direction
      for (int l = 0; l < n; ++l) {
        Loop loop;
        Sample q;
        q.p = Vec3(p, t, 2 + l);
        loop.samples = {q, q};
        f.loops.push_back(loop);
      }
      for (const Event& e : b.results[p].events)
        if (e.time == t && (e.kind == "create" || e.kind == "annihilate"))
          f.points.push_back(e.point);
      if (std::find(c.unvouched.begin(), c.unvouched.end(), std::make_pair(p, t)) != c.unvouched.end()) {
        f.loops.clear();
        f.verified = false;
      }
      b.results[p].frames.push_back(f);
    }
  return b;
}

class ContactEvents : public ::testing::TestWithParam<Case> {};

TEST_P(ContactEvents, BeginsAndEndsAtTheEventsTheFramesConfirm) {
  const Case& c = GetParam();
  const Built b = build(c);
  std::vector<const TrackResult*> pairs;
  for (const TrackResult& r : b.results) pairs.push_back(&r);
  const ContactSummary s = contactEvents(pairs, b.times, b.t0, b.t1);

  ASSERT_EQ(s.events.size(), c.contact.size());
  for (size_t i = 0; i < c.contact.size(); ++i) {
    SCOPED_TRACE("contact event " + std::to_string(i));
    const ContactEvent& got = s.events[i];
    const Expected& want = c.contact[i];
    EXPECT_EQ(got.kind, want.kind);
    EXPECT_DOUBLE_EQ(got.time, want.time);
    EXPECT_EQ(got.exact, want.exact);
    if (want.event >= 0) {
      EXPECT_EQ(got.pair, b.where[want.event].first);
      EXPECT_EQ(got.event, b.where[want.event].second);
      EXPECT_EQ(got.point, eventPoint(c.events[want.event].pair, c.events[want.event].time));
    } else {
      EXPECT_EQ(got.pair, -1);
      EXPECT_EQ(got.event, -1);
    }
  }
  ASSERT_EQ(s.intervals.size(), c.intervals.size());
  for (size_t i = 0; i < c.intervals.size(); ++i) {
    SCOPED_TRACE("interval " + std::to_string(i));
    EXPECT_DOUBLE_EQ(s.intervals[i].begin, c.intervals[i].first);
    EXPECT_DOUBLE_EQ(s.intervals[i].end, c.intervals[i].second);
    EXPECT_EQ(s.intervals[i].fromStart, c.intervals[i].first == b.t0);
    EXPECT_EQ(s.intervals[i].toEnd, c.intervals[i].second == b.t1);
  }
  EXPECT_EQ(s.contact, !c.intervals.empty());
  if (!c.intervals.empty()) {
    EXPECT_DOUBLE_EQ(s.firstContact, c.intervals.front().first);
    // A begin at an event is at the event's point.
    for (const Expected& e : c.contact) {
      if (e.kind == "contact_begin" && e.event >= 0 && e.time == c.intervals.front().first) {
        EXPECT_EQ(s.firstPoint, eventPoint(c.events[e.event].pair, c.events[e.event].time));
      }
    }
  }
  EXPECT_EQ(s.mismatches, c.mismatches);
}

const char* kBegin = "contact_begin";
const char* kEnd = "contact_end";

// What one run must give.
struct Run {
  std::vector<Expected> contact;
  std::vector<std::pair<double, double>> intervals;
  int mismatches = 0;
};

Case scenario(const std::string& name, const std::vector<PairTruth>& pairs,
              const std::vector<EventSpec>& events) {
  Case c;
  c.name = name;
  c.pairs = pairs;
  c.events = events;
  return c;
}

void add(std::vector<Case>& v, Case c, bool backward, const Run& r) {
  c.backward = backward;
  c.contact = r.contact;
  c.intervals = r.intervals;
  c.mismatches = r.mismatches;
  v.push_back(c);
}

// Both ways.
void add(std::vector<Case>& v, const Case& c, const Run& forward, const Run& backward) {
  add(v, c, false, forward);
  add(v, c, true, backward);
}

// (a), (b): the curve handed from pair 0 to pair 1 at a corner at 0.40 (counted right), then
// pair 1's last curve ends at a corner at 0.53 with kinds that miscount.
const std::vector<PairTruth> kHanded = {{1, {{0.40, 0}}}, {0, {{0.40, 1}, {0.53, 0}}}};

std::vector<Case> cases() {
  std::vector<Case> v;
  // Pair 1's death at the corner reported with a boundary split beside it (+1 -1: no change).
  // Backward the begin nets out (+1 -1 in one pair): only the frame at 0.5 shows it.
  add(v,
      scenario("corner_end_kinds_miscount", kHanded,
               {{0, "boundary_annihilate", 0.40},
                {1, "boundary_create", 0.40},
                {1, "boundary_split", 0.53},
                {1, "vertex_annihilate", 0.53}}),
      {{{kEnd, 0.53, true, 3}}, {{0, 0.53}}, 1}, {{{kBegin, 0.53, true, 3}}, {{0.53, 0}}, 1});
  // The tracker carried the dying curve on to pair 0 (a boundary_create there), where the frame
  // at 0.6 has nothing. Backward the events alone begin it (pair 0's annihilation finds nothing).
  add(v,
      scenario("corner_end_carried_to_another_pair", kHanded,
               {{0, "boundary_annihilate", 0.40},
                {1, "boundary_create", 0.40},
                {1, "vertex_annihilate", 0.53},
                {0, "boundary_create", 0.53}}),
      {{{kEnd, 0.53, true, 2}}, {{0, 0.53}}, 1}, {{{kBegin, 0.53, true, 2}}, {{0.53, 0}}, 0});
  // The same at a frame's very time (0.6): the events there come before the frame, which shows
  // the contact ended (begun, backward) and holds no point (boundary kinds): the change is the
  // event's, exact, not the frame's.
  add(v,
      scenario("corner_end_at_a_frame_time", {{1, {{0.40, 0}}}, {0, {{0.40, 1}, {0.6, 0}}}},
               {{0, "boundary_annihilate", 0.40},
                {1, "boundary_create", 0.40},
                {1, "boundary_split", 0.6},
                {1, "vertex_annihilate", 0.6}}),
      {{{kEnd, 0.6, true, 3}}, {{0, 0.6}}, 1}, {{{kBegin, 0.6, true, 3}}, {{0.6, 0}}, 1});
  // Pair 1's curve parted in two segments at 0.45; both die where they merge at the corner,
  // reported as one boundary_merge (-1).
  add(v,
      scenario("corner_merge_ends_two_segments",
               {{1, {{0.40, 0}}}, {0, {{0.40, 1}, {0.45, 2}, {0.53, 0}}}},
               {{0, "boundary_annihilate", 0.40},
                {1, "boundary_create", 0.40},
                {1, "boundary_split", 0.45},
                {1, "boundary_merge", 0.53}}),
      {{{kEnd, 0.53, true, 3}}, {{0, 0.53}}, 1}, {{{kBegin, 0.53, true, 3}}, {{0.53, 0}}, 1});
  // (c) A begin only the frames show: the new segment's kinds net out (+1 -1) at 0.27.
  add(v,
      scenario("begin_kinds_miscount", {{0, {{0.27, 1}, {0.75, 0}}}},
               {{0, "vertex_create", 0.27},
                {0, "boundary_merge", 0.27},
                {0, "boundary_annihilate", 0.75}}),
      {{{kBegin, 0.27, true, 0}, {kEnd, 0.75, true, 2}}, {{0.27, 0.75}}, 1},
      {{{kBegin, 0.75, true, 2}, {kEnd, 0.27, true, 0}}, {{0.75, 0.27}}, 1});
  // Events at a frame's very time: the frame at 0.3 holds the creation's point (its count is
  // the events', which net out), the next frame shows the curve. Backward the end is at the
  // frame at 0.3 (the annihilation's point), seen at 0.2.
  add(v,
      scenario("begin_at_a_frame_time_shown_as_a_point", {{0, {{0.3, 1}, {0.75, 0}}}},
               {{0, "create", 0.3}, {0, "merge", 0.3}, {0, "annihilate", 0.75}}),
      {{{kBegin, 0.3, true, 0}, {kEnd, 0.75, true, 2}}, {{0.3, 0.75}}, 1},
      {{{kBegin, 0.75, true, 2}, {kEnd, 0.3, true, 0}}, {{0.75, 0.3}}, 1});
  // (d) No event explains the change: the frame's time, not exact; nor does an event that
  // changes no count (an end passing a corner), nor a removal before the previous frame (which
  // confirmed the count).
  const Run frameEnd{{{kEnd, 0.6, false, -1}}, {{0, 0.6}}, 1},
      frameBegin{{{kBegin, 0.5, false, -1}}, {{0.5, 0}}, 1};
  add(v, scenario("no_event_explains_it", {{1, {{0.55, 0}}}}, {}), frameEnd, frameBegin);
  add(v,
      scenario("only_a_vertex_jump_between_the_frames", {{1, {{0.55, 0}}}},
               {{0, "vertex_jump", 0.55}}),
      frameEnd, frameBegin);
  add(v,
      scenario("removal_before_the_previous_frame", {{2, {{0.25, 1}, {0.55, 0}}}},
               {{0, "boundary_annihilate", 0.25}}),
      frameEnd, frameBegin);
  // (e) What was right stays so.
  add(v,
      scenario("create_then_annihilate", {{0, {{0.25, 1}, {0.65, 0}}}},
               {{0, "create", 0.25}, {0, "annihilate", 0.65}}),
      {{{kBegin, 0.25, true, 0}, {kEnd, 0.65, true, 1}}, {{0.25, 0.65}}},
      {{{kBegin, 0.65, true, 1}, {kEnd, 0.25, true, 0}}, {{0.65, 0.25}}});
  add(v,
      scenario("two_touches", {{0, {{0.12, 1}, {0.33, 0}, {0.61, 1}, {0.86, 0}}}},
               {{0, "create", 0.12},
                {0, "annihilate", 0.33},
                {0, "create", 0.61},
                {0, "annihilate", 0.86}}),
      {{{kBegin, 0.12, true, 0},
        {kEnd, 0.33, true, 1},
        {kBegin, 0.61, true, 2},
        {kEnd, 0.86, true, 3}},
       {{0.12, 0.33}, {0.61, 0.86}}},
      {{{kBegin, 0.86, true, 3},
        {kEnd, 0.61, true, 2},
        {kBegin, 0.33, true, 1},
        {kEnd, 0.12, true, 0}},
       {{0.86, 0.61}, {0.33, 0.12}}});
  // A curve handed from pair 0 to pair 1 at an edge, counted right: one interval.
  add(v,
      scenario("handed_between_pairs", {{0, {{0.15, 1}, {0.40, 0}}}, {0, {{0.40, 1}, {0.72, 0}}}},
               {{0, "boundary_create", 0.15},
                {0, "boundary_annihilate", 0.40},
                {1, "boundary_create", 0.40},
                {1, "boundary_annihilate", 0.72}}),
      {{{kBegin, 0.15, true, 0}, {kEnd, 0.72, true, 3}}, {{0.15, 0.72}}},
      {{{kBegin, 0.72, true, 3}, {kEnd, 0.15, true, 0}}, {{0.72, 0.15}}});
  // A break the events made that the next frame contradicts (a switch miscounted as a merge) is
  // dropped; backward it is a split: the count off by one, the contact unchanged.
  add(v, scenario("break_the_frame_contradicts", {{1, {}}}, {{0, "merge", 0.52}}),
      {{}, {{0, 1}}, 1}, {{}, {{1, 0}}, 1});
  // As a touch; backward an annihilation of nothing: the count stays 0.
  add(v, scenario("touch_the_frame_contradicts", {{0, {}}}, {{0, "create", 0.52}}), {{}, {}, 1},
      {{}, {}, 0});
  // A touch: curves born and gone at one instant (a rounded box's corner balls and its flat
  // face reaching a plane together, obj_fillet_box_rounded_box:19 of the objects harness: its
  // first contact came 4.8e-3 late, at the next event), or a degenerate contact with no curve
  // on either side: a zero-length interval at that time.
  add(v,
      scenario("touch_of_births_and_deaths_at_one_time", {{0, {}}},
               {{0, "create", 0.35}, {0, "vertex_annihilate", 0.35}}),
      {{{kBegin, 0.35, true, 0}, {kEnd, 0.35, true, 0}}, {{0.35, 0.35}}},
      {{{kBegin, 0.35, true, 1}, {kEnd, 0.35, true, 1}}, {{0.35, 0.35}}});
  add(v, scenario("touch_of_a_degenerate_contact", {{0, {}}}, {{0, "degenerate", 0.45}}),
      {{{kBegin, 0.45, true, 0}, {kEnd, 0.45, true, 0}}, {{0.45, 0.45}}},
      {{{kBegin, 0.45, true, 0}, {kEnd, 0.45, true, 0}}, {{0.45, 0.45}}});
  // A frame the tracker does not vouch for sets no count: it does not overrule the events (a
  // frame 8.6e-13 after a creation, unverified and empty, moved the first contact to the next
  // event: obj_fused_block_torus:43).
  Case unvouched = scenario("unvouched_frame_does_not_overrule_the_events", {{0, {{0.3, 1}, {0.75, 0}}}},
                            {{0, "create", 0.3}, {0, "annihilate", 0.75}});
  unvouched.unvouched = {{0, 0.4}, {0, 0.7}};
  add(v, unvouched, {{{kBegin, 0.3, true, 0}, {kEnd, 0.75, true, 1}}, {{0.3, 0.75}}},
      {{{kBegin, 0.75, true, 1}, {kEnd, 0.3, true, 0}}, {{0.75, 0.3}}});
  // Events after the last frame (at 0.8) are grouped as the others: the simultaneous hand-over
  // at 0.85 is no break.
  Case after =
      scenario("hand_over_after_the_last_frame", {{1, {{0.85, 0}}}, {0, {{0.85, 1}, {0.95, 0}}}},
               {{1, "boundary_create", 0.85},
                {0, "boundary_annihilate", 0.85},
                {1, "boundary_annihilate", 0.95}});
  after.frames = 9;
  add(v, after, false, {{{kEnd, 0.95, true, 2}}, {{0, 0.95}}});
  return v;
}

INSTANTIATE_TEST_SUITE_P(Track, ContactEvents, ::testing::ValuesIn(cases()),
                         [](const ::testing::TestParamInfo<Case>& i) {
                           return i.param.name + (i.param.backward ? "_backward" : "_forward");
                         });

TEST(ContactEvents, CurveCountChangeOfTheKinds) {
  auto change = [](const std::string& kind) {
    Event e;
    e.kind = kind;
    return curveCountChange(e);
  };
  for (const char* k : {"create", "split", "boundary_create", "boundary_split", "vertex_create"})
    EXPECT_EQ(change(k), 1) << k;
  for (const char* k :
       {"annihilate", "merge", "boundary_annihilate", "boundary_merge", "vertex_annihilate"})
    EXPECT_EQ(change(k), -1) << k;
  for (const char* k : {"switch", "loop_opens", "segment_closes", "vertex_jump", "apex_pass"})
    EXPECT_EQ(change(k), 0) << k;
  Event d;
  d.kind = "degenerate";
  d.curvesBefore = 1;
  d.curvesAfter = 3;
  EXPECT_EQ(curveCountChange(d), 2);
  d.curvesAfter = -1;
  EXPECT_EQ(curveCountChange(d), 0);
}

}  // namespace
}  // namespace tracer
