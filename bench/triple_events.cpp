// The 7x7 triple-point event search (three spheres, C translating, t in [0, 1]; exact events at
// t = 0.134596, 0.532071, 0.801263) with the solver keeping each equation's own degrees, and
// with the former path that raises every equation to the event equation's degrees first
// (SolverOptions::elevateToCommonDegree). Prints single-thread CPU time, solver boxes, the
// event times found and the ratio former / current.
//
// Usage: triple_events [--current-only]

#include <Standard_Failure.hxx>
#include <tbb/global_control.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <vector>

#include "bench_support.h"
#include "tracer/triple/triple_events.h"
#include "triple_scenarios.h"

namespace {

struct Run {
  double seconds = 0;
  tracer::TripleSolveStats stats;
  std::vector<tracer::TripleEvent> events;
};

Run runEvents(const tracer::TripleSurfaces& s, bool elevate) {
  tracer::TripleEventOptions o;
  o.solver.elevateToCommonDegree = elevate;
  Run r;
  const double c = tracer::bench::cpuSeconds();
  r.events = tracer::findTripleEvents(s, 0.0, 1.0, o, &r.stats);
  r.seconds = tracer::bench::cpuSeconds() - c;
  return r;
}

void print(const char* label, const Run& r, const std::vector<double>& exact) {
  std::printf("  %-34s %10.3f s   %8ld boxes (%ld discarded, %ld reductions, %ld certified, depth %d)\n",
              label, r.seconds, r.stats.solver.boxes, r.stats.solver.discarded, r.stats.solver.reductions,
              r.stats.solver.certified, r.stats.solver.maxDepth);
  for (size_t k = 0; k < r.events.size(); ++k)
    std::printf("    t = %.15f  error %+.3e\n", r.events[k].point.t,
                k < exact.size() ? r.events[k].point.t - exact[k] : NAN);
  if (r.events.size() != exact.size())
    std::printf("    WRONG: %zu events (exact: %zu)\n", r.events.size(), exact.size());
}

int run(bool currentOnly) {
  tbb::global_control oneThread(tbb::global_control::max_allowed_parallelism, 1);
  const tracer::triple_test::ThreeSpheres sc;
  const tracer::TripleSurfaces s(sc.a(), sc.b(), sc.c());
  const std::vector<double> exact = tracer::triple_test::ThreeSpheres::eventTimes();
  std::printf("Triple-point events, three spheres, t in [0,1] (single-thread CPU time)\n");
  const Run current = runEvents(s, false);
  std::printf("  cell triples %ld, bounding boxes meet %ld, 7x7 solved %ld\n", current.stats.cellTriples,
              current.stats.triplesSolved, current.stats.triplesEvent);
  print("own degrees per equation", current, exact);
  if (currentOnly) return 0;
  const Run former = runEvents(s, true);
  print("elevated to a common degree", former, exact);
  std::printf("  ratio elevated / own degrees: %.1f\n", former.seconds / current.seconds);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const bool currentOnly = argc > 1 && std::strcmp(argv[1], "--current-only") == 0;
  try {
    return run(currentOnly);
  } catch (const std::exception& e) {
    std::cerr << "triple_events: " << e.what() << "\n";
  } catch (const Standard_Failure& e) {
    std::cerr << "triple_events: OCCT: " << e.GetMessageString() << "\n";
  }
  return 1;
}
