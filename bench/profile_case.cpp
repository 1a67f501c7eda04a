// Where the time of one tracked run goes: two faces from BREP files (bench/cases.py writes
// them with TRACER_BENCH_EXPORT), one of them translating, tracked over [0, 1]; prints the
// phases of the run (TrackStats' seconds), then the transition search and the boundary point
// search alone with their counts, at one thread and at the machine's threads. Meant to be run
// under `perf record` for the function-level profile.
//
// Usage: profile_case A.brep B.brep vx vy vz moving(0: B moves, 1: A moves) [frames] [repeats]

#include <BRepTools.hxx>
#include <BRep_Builder.hxx>
#include <Standard_Failure.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Shape.hxx>
#include <tbb/global_control.h>
#include <tbb/info.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <algorithm>
#include <iostream>
#include <memory>
#include <string>

#include "bench_support.h"
#include "tracer/core/error.h"
#include "tracer/track/boundary_transition.h"
#include "tracer/track/tracker.h"
#include "tracer/track/transition.h"

namespace {

using tracer::Vec3;

TopoDS_Face readFace(const char* path) {
  TopoDS_Shape shape;
  BRep_Builder builder;
  if (!BRepTools::Read(shape, path, builder)) throw tracer::InvalidInput(std::string("cannot read ") + path);
  TopExp_Explorer ex(shape, TopAbs_FACE);
  if (!ex.More()) throw tracer::InvalidInput(std::string("no face in ") + path);
  return TopoDS::Face(ex.Current());
}

double wall() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

int run(int argc, char** argv) {
  if (argc < 7) {
    std::cerr << "usage: profile_case A.brep B.brep vx vy vz moving [frames] [repeats]\n";
    return 2;
  }
  const Vec3 v(std::atof(argv[3]), std::atof(argv[4]), std::atof(argv[5]));
  const bool movingA = std::atoi(argv[6]) != 0;
  const int frames = argc > 7 ? std::atoi(argv[7]) : 21;
  const int repeats = argc > 8 ? std::atoi(argv[8]) : 1;
  const tracer::Surface sa = tracer::Surface::fromFace(readFace(argv[1]));
  const tracer::Surface sb = tracer::Surface::fromFace(readFace(argv[2]));
  auto field = [&](bool moving) { return moving ? tracer::makeTranslationField(v) : tracer::makeStaticField(); };
  const auto a = std::make_shared<tracer::DeformingSurface>(sa, field(movingA));
  const auto b = std::make_shared<tracer::DeformingSurface>(sb, field(!movingA));
  for (const tracer::Surface* s : {&sa, &sb}) {
    const tracer::BezierPatch& p = s->patches().patch(0, 0);
    std::printf("%s: %d x %d Bezier patches of degree (%d, %d)%s\n", s == &sa ? "A" : "B", s->patches().countU(),
                s->patches().countV(), p.degreeU, p.degreeV, s->patches().rational() ? ", rational" : "");
  }
  const int threads = static_cast<int>(tbb::info::default_concurrency());
  for (int th : {1, threads}) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, th);
    tracer::TrackOptions options;
    // To compare: TRACER_DENSE=0 steps to every frame (TrackOptions::denseFrames off),
    // TRACER_MAXSTEP sets TrackOptions::maxStep.
    if (const char* dense = std::getenv("TRACER_DENSE")) options.denseFrames = std::atoi(dense) != 0;
    if (const char* h = std::getenv("TRACER_MAXSTEP")) options.maxStep = std::atof(h);
    const tracer::Tracker tr(a, b, 0, 1, options);
    for (int r = 0; r < repeats; ++r) {
      const double c0 = tracer::bench::cpuSeconds(), w0 = wall();
      const tracer::TrackResult res = tr.run(tr.evenTimes(frames));
      const double c = tracer::bench::cpuSeconds() - c0, w = wall() - w0;
      const tracer::TrackStats& s = res.stats;
      std::printf("threads %d, %d frames: run %.3f s wall (%.3f s CPU); CPU: search %.3f, boundary %.3f, seed %.3f, "
                  "evolve %.3f, rest %.3f; %zu events, %zu transitions, %zu boundary points; steps %ld, samples evolved %ld, "
                  "fallbacks %d, reseeds %d\n",
                  th, frames, w, c, s.searchSeconds, s.boundarySeconds, s.seedSeconds, s.evolveSeconds,
                  s.runSeconds - s.searchSeconds - s.boundarySeconds - s.seedSeconds - s.evolveSeconds,
                  res.events.size(), res.transitions.size(), res.boundaryPoints.size(), s.steps, s.samplesEvolved,
                  s.fallbacks, s.evolutionReseeds);
      if (r == 0 && th == 1) {
        for (const std::string& why : s.fallbackReasons) std::printf("    fallback: %s\n", why.c_str());
        for (const tracer::Event& e : res.events)
          std::printf("    event %s t = %.17g %s\n", e.kind.c_str(), e.time, e.boundary.c_str());
      }
    }
    {
      tracer::TransitionStats ts;
      const double w0 = wall(), c0 = tracer::bench::cpuSeconds();
      const auto pts = tracer::findTransitionPoints(tr.pair(), 0, 1, {}, &ts);
      if (th == 1)
        for (const auto& p : pts)
          std::printf("    transition t = %.17g %s s = (%.12g, %.12g) sh = (%.12g, %.12g)\n", p.t,
                      tracer::toString(p.type).c_str(), p.s.x(), p.s.y(), p.sh.x(), p.sh.y());
      std::printf("  transition search alone: %.3f s wall, %.3f s CPU; %zu points; %ld cell pairs, %ld culled by cones, %ld solved (%ld systems), "
                  "%ld solver boxes, %ld roots\n",
                  wall() - w0, tracer::bench::cpuSeconds() - c0, pts.size(), ts.cellPairs, ts.pairsConeCulled, ts.pairsSolved, ts.systems, ts.solver.boxes, ts.rootsFound);
    }
    {
      tracer::BoundaryStats bs;
      const double w0 = wall(), c0 = tracer::bench::cpuSeconds();
      const auto pts = tracer::findBoundaryPoints(tr.pair(), 0, 1, {}, &bs);
      if (th == 1)
        for (const auto& p : pts) std::printf("    boundary point t = %.17g %s\n", p.t, p.name.c_str());
      std::printf("  boundary search alone: %.3f s wall, %.3f s CPU; %zu points; %ld systems, %ld roots\n", wall() - w0,
                  tracer::bench::cpuSeconds() - c0, pts.size(),
                  bs.systems, bs.roots);
    }
  }
  // The search alone, minimum wall time of the repeats at one thread and at every thread (the
  // figure the parallel search is judged by; a loaded machine moves single runs).
  double best[2] = {1e300, 1e300};
  const tracer::IntersectionPair pair(a, b);
  for (int r = 0; r < std::max(repeats, 3); ++r)
    for (int k = 0; k < 2; ++k) {
      tbb::global_control limit(tbb::global_control::max_allowed_parallelism, k == 0 ? 1 : threads);
      const double w0 = wall();
      tracer::findTransitionPoints(pair, 0, 1);
      best[k] = std::min(best[k], wall() - w0);
    }
  std::printf("transition search, minimum wall of %d: %.4f s at 1 thread, %.4f s at %d threads: speed-up %.2f\n",
              std::max(repeats, 3), best[0], best[1], threads, best[0] / best[1]);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "profile_case: " << e.what() << "\n";
  } catch (const Standard_Failure& e) {
    std::cerr << "profile_case: OCCT: " << e.GetMessageString() << "\n";
  }
  return 1;
}
