// Phase timing for the run statistics (profiling figures, not results).
#pragma once

#include <ctime>

namespace tracer {

// CPU seconds of the whole process (every thread), so that a phase run in parallel counts its
// work, not its wall time; a machine's load does not inflate it.
inline double processCpuSeconds() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

// Adds the process CPU seconds of its lifetime to `sum`.
class ScopedSeconds {
 public:
  explicit ScopedSeconds(double& sum) : sum_(sum), start_(processCpuSeconds()) {}
  ~ScopedSeconds() { sum_ += processCpuSeconds() - start_; }
  ScopedSeconds(const ScopedSeconds&) = delete;
  ScopedSeconds& operator=(const ScopedSeconds&) = delete;

 private:
  double& sum_;
  double start_;
};

}  // namespace tracer
