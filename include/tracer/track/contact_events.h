// When two shapes touch (shape_tracker.h): from the events of every face pair, in time order,
// the moments the shapes' intersection as a whole becomes non-empty ('contact_begin') and empty
// again ('contact_end'), the intervals of contact between them, and the first contact.
//
// Each pair's curve count is carried through its events (+1 for a creation, -1 for an
// annihilation, the fresh seeds' count for a degenerate event) and set again from its frames at
// every frame; the total over all pairs is the shapes' curve count. Events at (nearly) one time,
// in every pair, are taken together: a curve handed from one pair to another (an annihilation
// in one, a creation in the other) is no break. Where a frame's count differs from the carried
// one (a change no event explained: an evolution that was seeded afresh, an event group whose
// kinds miscount, as where a curve passes a face's corner from one pair to another), a break of
// contact (or a touch) the events made since the previous frame that the frame contradicts is
// dropped, and a change of contact the frame shows that no event made is put at an event since
// the previous frame that could have made it: for an end the last one that removes a curve, for
// a begin the first one that adds one, at its time and point, `exact` true (a pair's events
// before a frame holding its creation's or annihilation's point count too: that frame set no
// count). Only where there is none is it reported at the frame's time with `exact` false. The
// frames confirm that the contact changed between them, not which event changed it: the event
// taken is the likeliest (the last curve to die, the first to be born), and one whose kind
// changes no count (a 'vertex_jump' that was in fact the death at a corner) is never taken.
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
  bool exact = true;     // false: no event could have made it; `time` is the frame's where it was seen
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
