// A whole-object run's result as the binding keeps it (bind_shape.cpp binds it as
// _core.ShapeTrackResult; bind_clash.cpp hands out one per tracked pair of parts).
#pragma once

#include <pybind11/pybind11.h>

#include "tracer/track/shape_tracker.h"

namespace tracer::python {

// A run's result (its pairs' geometry keeps the faces' surfaces) and its tolerance.
struct PyShapeResult {
  ShapeTrackResult result;
  double tolerance = 1e-7;
  double coreSeconds = 0, coreCpuSeconds = 0;

  const ShapeFrame& frame(size_t i) const {
    if (i >= result.frames.size()) throw pybind11::index_error("frame index out of range");
    return result.frames[i];
  }
  const TrackResult& pair(size_t p) const {
    if (p >= result.pairResults.size()) throw pybind11::index_error("pair index out of range");
    return result.pairResults[p];
  }
};

}  // namespace tracer::python
