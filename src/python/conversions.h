// Conversions shared by the binding's files: Eigen vectors to and from Python tuples, and
// Python progress callables to the core's progress callbacks.
#pragma once

#include <pybind11/pybind11.h>

#include <functional>
#include <tuple>

#include "tracer/core/types.h"

namespace tracer::python {

using Tuple3 = std::tuple<double, double, double>;
using Tuple2 = std::tuple<double, double>;

inline Vec3 toVec3(const Tuple3& v) { return {std::get<0>(v), std::get<1>(v), std::get<2>(v)}; }
inline Vec2 toVec2(const Tuple2& v) { return {std::get<0>(v), std::get<1>(v)}; }
inline Tuple3 toTuple(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
inline Tuple2 toTuple(const Vec2& v) { return {v.x(), v.y()}; }

// progress(done, total, time) -> a callback for a run that releases the GIL (it takes the GIL
// for the call; None or a true result goes on, False cancels); empty for None.
inline std::function<bool(int, int, double)> progressCallback(pybind11::object progress) {
  if (progress.is_none()) return {};
  return [progress](int done, int total, double time) {
    pybind11::gil_scoped_acquire acquire;
    pybind11::object r = progress(done, total, time);
    return r.is_none() || r.cast<bool>();
  };
}

}  // namespace tracer::python
