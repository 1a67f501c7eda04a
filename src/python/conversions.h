// Conversions shared by the binding's files: Eigen vectors to and from Python tuples, sample
// rows to NumPy arrays, C++ statistics structs to dicts (one table line per field), and Python
// progress callables to the core's progress callbacks.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <chrono>
#include <cstddef>
#include <ctime>
#include <functional>
#include <tuple>
#include <vector>

#include "tracer/core/types.h"

namespace tracer::python {

using Tuple3 = std::tuple<double, double, double>;
using Tuple2 = std::tuple<double, double>;

inline Vec3 toVec3(const Tuple3& v) { return {std::get<0>(v), std::get<1>(v), std::get<2>(v)}; }
inline Vec2 toVec2(const Tuple2& v) { return {std::get<0>(v), std::get<1>(v)}; }
inline Tuple3 toTuple(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
inline Tuple2 toTuple(const Vec2& v) { return {v.x(), v.y()}; }

// An n x K float64 NumPy array whose row i is filled by fill(i, double* row) (one copy out of
// the C++ data), made read-only: the Python result caches it and makes its lists from it.
template <int K, class Fill>
pybind11::array_t<double> rowArray(std::size_t n, Fill&& fill) {
  pybind11::array_t<double> a({static_cast<pybind11::ssize_t>(n), static_cast<pybind11::ssize_t>(K)});
  double* data = a.mutable_data();
  for (std::size_t i = 0; i < n; ++i) fill(i, data + K * i);
  pybind11::detail::array_proxy(a.ptr())->flags &= ~pybind11::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

// One field of a C++ struct as a dict entry: its Python name and how to read it. A table of
// these per struct turns it into a dict, so a new field is one line in the table.
template <class T>
struct Field {
  const char* name;
  pybind11::object (*get)(const T&);
};

template <class T>
pybind11::object pyValue(const T& v) {
  return pybind11::cast(v);
}

template <class T, std::size_t N>
pybind11::dict toDict(const T& value, const Field<T> (&fields)[N]) {
  pybind11::dict d;
  for (const Field<T>& f : fields) d[f.name] = f.get(value);
  return d;
}

// The same fields over a list of structs: name -> list of values (per-frame scalars).
template <class T, std::size_t N>
pybind11::dict toLists(const std::vector<T>& items, const Field<T> (&fields)[N]) {
  pybind11::dict d;
  for (const Field<T>& f : fields) {
    pybind11::list values(items.size());
    for (std::size_t i = 0; i < items.size(); ++i) values[i] = f.get(items[i]);
    d[f.name] = values;
  }
  return d;
}

// Wall and process CPU seconds of a piece of work (CPU of every thread of the process).
struct Stopwatch {
  std::chrono::steady_clock::time_point wall0 = std::chrono::steady_clock::now();
  std::clock_t cpu0 = std::clock();
  double wall() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count(); }
  double cpu() const { return double(std::clock() - cpu0) / CLOCKS_PER_SEC; }
};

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
