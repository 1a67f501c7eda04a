#include "tracer/trace/traced_curve.h"

namespace tracer {

const char* stopName(StopReason reason) {
  switch (reason) {
    case StopReason::Boundary:
      return "boundary";
    case StopReason::Closed:
      return "closed";
    case StopReason::Length:
      return "length";
    case StopReason::Event:
      return "event";
    case StopReason::MaxSteps:
      return "max_steps";
    case StopReason::Singular:
      return "singular";
    case StopReason::Stationary:
      return "stationary";
    case StopReason::NoHelix:
      return "no_helix";
    case StopReason::Converged:
      return "converged";
  }
  return "?";
}

}  // namespace tracer
