// Exceptions of the Tracer core. Every failure the core reports is one of these; the Python
// binding maps each to a Python exception class of the same meaning, once, at the boundary.
#pragma once

#include <stdexcept>
#include <string>

namespace tracer {

// Base of all Tracer errors.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The caller passed something unusable: NaN, an empty selection, t1 == t0, a non-face, ...
class InvalidInput : public Error {
 public:
  using Error::Error;
};

// The geometry is degenerate where the algorithm needs it regular: a face of zero extent, a
// field that is tangent to its surface everywhere, coincident tangent planes at a seed, ...
class DegenerateGeometry : public Error {
 public:
  using Error::Error;
};

// An iteration (refinement, marching, evolution with the smallest allowed step) did not
// converge. The message says where and when.
class NotConverged : public Error {
 public:
  using Error::Error;
};

// The user cancelled a long run from its progress callback.
class Cancelled : public Error {
 public:
  using Error::Error;
};

}  // namespace tracer

namespace tracer {

// The input is valid but needs a capability this version does not have yet; the message says
// which one.
class Unsupported : public Error {
 public:
  using Error::Error;
};

}  // namespace tracer
