// When two shapes touch (shape_tracker.h): from the events of every face pair, in time order,
// the moments the shapes' intersection as a whole becomes non-empty ('contact_begin') and empty
// again ('contact_end'), the intervals of contact between them, and the first contact.
//
// Each pair's curve count is carried through its events (+1 for a creation, -1 for an
// annihilation, the fresh seeds' count for a degenerate event) and set again from its frames at
// every frame; the total over all pairs is the shapes' curve count. Where a frame's count differs
// from the carried one (a change no event explained: an evolution that was seeded afresh, an
// event group whose kinds miscount), a change of contact seen there is reported at the frame's
// time with `exact` false, and a break of contact (or a touch) the events made since the
// previous frame that the frame contradicts is dropped.
//
// Contact is the surfaces meeting: a shape lying wholly inside the other (a sphere deep in a box)
// has no intersection curves and is not in contact by this measure.
#pragma once

#include <string>
#include <vector>

#include "tracer/track/tracker.h"

namespace tracer {

struct ContactEvent {
  std::string kind;      // 'contact_begin' or 'contact_end'
  double time = 0;
  Vec3 point = Vec3::Zero();  // where the first curve is born (begin) or the last one dies (end)
  int pair = -1;         // the face pair whose event it is (-1: seen at a frame, or at t0)
  int event = -1;        // the index of that event in the pair's events
  bool exact = true;     // false: no event explains it; `time` is the frame's where it was seen
};

struct ContactInterval {
  double begin = 0, end = 0;   // in the run's direction: begin first
  bool fromStart = false;      // in contact already at t0 (begin is t0)
  bool toEnd = false;          // still in contact at t1 (end is t1)
};

struct ContactSummary {
  std::vector<ContactEvent> events;
  std::vector<ContactInterval> intervals;
  bool contact = false;         // the shapes meet at some time of the run
  double firstContact = 0;      // the first time they meet (t0 if they meet at t0)
  Vec3 firstPoint = Vec3::Zero();
  int mismatches = 0;           // frames whose curve count differed from the one carried through events
};

// @param[in] pairs  each tracked pair's result, with one frame per time of `times`
ContactSummary contactEvents(const std::vector<const TrackResult*>& pairs, const std::vector<double>& times,
                             double t0, double t1);

// How an event changes its pair's curve count: +1 for the creations, -1 for the annihilations,
// the fresh seeds' change for a degenerate event, 0 for the others.
int curveCountChange(const Event& e);

}  // namespace tracer
