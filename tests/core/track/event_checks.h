// Shared checks of event lists in the tracking tests.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "tracer/track/tracker.h"

namespace tracer {

// `times` with a frame just before and just after every event time (1e-5 away), sorted.
inline std::vector<double> withFramesAround(std::vector<double> times, const std::vector<double>& events) {
  for (double e : events)
    for (double d : {-1e-5, 1e-5}) times.push_back(e + d);
  std::sort(times.begin(), times.end());
  return times;
}

// The run's events are exactly these, in order: times within `tolerance`, and their kinds.
inline void expectEvents(const TrackResult& res, const std::vector<double>& times,
                         const std::vector<std::string>& kinds, double tolerance = 1e-9) {
  ASSERT_EQ(res.events.size(), times.size());
  for (size_t k = 0; k < times.size(); ++k) {
    EXPECT_NEAR(res.events[k].time, times[k], tolerance) << k;
    EXPECT_EQ(res.events[k].kind, kinds[k]) << k;
  }
}

}  // namespace tracer
