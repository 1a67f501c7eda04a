// Conversions shared by the binding's files: Eigen vectors to and from Python tuples.
#pragma once

#include <tuple>

#include "tracer/core/types.h"

namespace tracer::python {

using Tuple3 = std::tuple<double, double, double>;
using Tuple2 = std::tuple<double, double>;

inline Vec3 toVec3(const Tuple3& v) { return {std::get<0>(v), std::get<1>(v), std::get<2>(v)}; }
inline Vec2 toVec2(const Tuple2& v) { return {std::get<0>(v), std::get<1>(v)}; }
inline Tuple3 toTuple(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
inline Tuple2 toTuple(const Vec2& v) { return {v.x(), v.y()}; }

}  // namespace tracer::python
