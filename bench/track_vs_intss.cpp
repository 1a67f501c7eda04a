// Tracking vs recomputing: the torus-through-plane intersection over 301 frames, once tracked
// (tracer::Tracker) and once recomputed from scratch at every frame with OCCT's GeomAPI_IntSS.
// Reports single-thread CPU time per frame, the deviation of each method from the exact
// surfaces, and the frames where a method gets the number of loops wrong.
//
// Usage: track_vs_intss [--json PATH]

#include <GeomAPI_IntSS.hxx>
#include <Geom_BSplineCurve.hxx>
#include <Geom_BSplineSurface.hxx>
#include <Geom_Curve.hxx>
#include <Standard_Failure.hxx>
#include <Standard_Version.hxx>
#include <tbb/global_control.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "bench_support.h"
#include "scenarios.h"
#include "tracer/core/error.h"
#include "tracer/track/curve_fit.h"
#include "tracer/track/tracker.h"

namespace {

using tracer::Vec3;
using tracer::bench::cpuSeconds;
using tracer::bench::toVec;
using tracer::scenarios::TorusThroughPlane;

constexpr double kT0 = 0.10, kT1 = 0.40;
constexpr int kFrames = 301;
constexpr double kTolerance = 1e-7;
constexpr int kRepeats = 3;               // each timing is the minimum of this many runs
constexpr int kFitEvery = 10;             // fit curves on every 10th frame
constexpr int kFitPointsPerSpan = 20;
constexpr int kIntssPointsPerLine = 50;
constexpr double kJoinDistance = 1e-6;    // IntSS line ends closer than this are one point
constexpr int kListedWrongFrames = 10;

// Largest distance of points from the exact torus and from the plane z = 0.
struct Deviation {
  double torus = 0, plane = 0;
  double worstTime = 0;  // frame time of the largest of the two
  long points = 0;
  void add(const tracer::scenarios::Torus& exact, const Vec3& p, double t) {
    const double dt = exact.distance(p), dp = TorusThroughPlane::planeDistance(p);
    if (std::max(dt, dp) > max()) worstTime = t;
    torus = std::max(torus, dt);
    plane = std::max(plane, dp);
    ++points;
  }
  double max() const { return std::max(torus, plane); }
};

// What IntSS returned at one frame, chained into connected components (bench_support.h).
struct IntssFrame {
  double time = 0;
  int lines = 0;
  int components = 0;
  int openComponents = 0;  // components with an end that meets no other end: a missing piece
  double gap = 0;          // largest distance from an unmatched end to the nearest other end
  std::string failure;     // set if IntSS itself failed
  bool wrong() const { return !failure.empty() || components != 1 || openComponents > 0; }
};

std::string cpuModel() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) {
      const size_t colon = line.find(':');
      if (colon != std::string::npos) return line.substr(line.find_first_not_of(' ', colon + 1));
    }
  }
  return "unknown";
}

std::string timesList(const std::vector<double>& times) {
  std::ostringstream s;
  for (size_t i = 0; i < times.size() && i < kListedWrongFrames; ++i) s << (i ? ", " : "") << times[i];
  if (times.size() > kListedWrongFrames) s << ", ...";
  return times.empty() ? "none" : s.str();
}

std::string jsonList(const std::vector<double>& v) {
  std::ostringstream s;
  s.precision(10);
  s << '[';
  for (size_t i = 0; i < v.size(); ++i) s << (i ? ", " : "") << v[i];
  s << ']';
  return s.str();
}

int run(const std::string& jsonPath) {
  // Figures are single-thread CPU time: no TBB worker may run, whatever the library decides.
  tbb::global_control oneThread(tbb::global_control::max_allowed_parallelism, 1);

  const TorusThroughPlane sc;
  const auto torus = sc.torus();
  const auto plane = sc.plane();

  tracer::TrackOptions options;
  options.tolerance = kTolerance;
  options.parallelThreshold = std::numeric_limits<int>::max();  // serial: compare CPU
  const tracer::Tracker tracker(torus, plane, kT0, kT1, options);
  const std::vector<double> times = tracker.evenTimes(kFrames);

  // --- Method 1: tracking. Construction and seeding are inside the timed region. ---------
  double trackFull = std::numeric_limits<double>::infinity();
  double trackSeed = trackFull;
  tracer::TrackResult tracked;
  for (int rep = 0; rep < kRepeats; ++rep) {
    double c = cpuSeconds();
    const tracer::Tracker tr(torus, plane, kT0, kT1, options);
    tracer::TrackResult full = tr.run(tr.evenTimes(kFrames));
    trackFull = std::min(trackFull, cpuSeconds() - c);
    c = cpuSeconds();
    const tracer::Tracker ts(torus, plane, kT0, kT1, options);
    const tracer::TrackResult seedOnly = ts.run({kT0});  // kept: its destruction is not timed
    trackSeed = std::min(trackSeed, cpuSeconds() - c);
    tracked = std::move(full);
  }
  const double trackPerFrame = trackFull / kFrames;
  // Frame 0 is the seeding itself; the other kFrames - 1 frames are evolved.
  const double evolvePerFrame = (trackFull - trackSeed) / (kFrames - 1);

  Deviation trackDev, evolvedDev;  // evolvedDev: frames after t0 (no seeded samples)
  std::vector<double> trackWrong;
  long trackSamples = 0;
  for (const tracer::Frame& f : tracked.frames) {
    const auto exact = sc.torusAt(f.time);
    if (f.loops.size() != 1) trackWrong.push_back(f.time);
    for (const tracer::Loop& l : f.loops) {
      if (!l.closed && f.loops.size() == 1) trackWrong.push_back(f.time);  // a loop, not a segment
      for (const tracer::Sample& q : l.samples) {
        trackDev.add(exact, q.p, f.time);
        if (f.time != kT0) evolvedDev.add(exact, q.p, f.time);
      }
      trackSamples += static_cast<long>(l.samples.size());
    }
  }

  // --- Fitted curves on every kFitEvery-th frame. ------------------------------------------
  double fitTime = std::numeric_limits<double>::infinity();
  Deviation fitDev;
  double fitReported = 0;  // fitLoop's own maximum deviation (span midpoints)
  int fitFrames = 0, fitFailures = 0, fitSamplesAdded = 0;
  std::vector<Handle(Geom_BSplineCurve)> fitted;
  std::vector<double> fittedTimes;
  for (int rep = 0; rep < kRepeats; ++rep) {
    std::vector<Handle(Geom_BSplineCurve)> curves;
    std::vector<double> curveTimes;
    int failures = 0, added = 0, frames = 0;
    double reported = 0;
    double elapsed = 0;
    for (int i = 0; i < kFrames; i += kFitEvery) {
      const tracer::Frame& f = tracked.frames[i];
      ++frames;
      for (const tracer::Loop& l : f.loops) {
        tracer::Loop copy = l;  // outside the timed region: fitLoop densifies its argument
        const double c = cpuSeconds();
        try {
          const tracer::CurveFit fit = tracer::fitLoop(tracker.pair(), f.time, copy, kTolerance);
          elapsed += cpuSeconds() - c;
          curves.push_back(fit.curve);
          curveTimes.push_back(f.time);
          reported = std::max(reported, fit.maxDeviation);
          added += fit.samplesAdded;
        } catch (const tracer::Error&) {
          elapsed += cpuSeconds() - c;
          ++failures;
        }
      }
    }
    fitTime = std::min(fitTime, elapsed);
    fitted = std::move(curves);
    fittedTimes = std::move(curveTimes);
    fitFrames = frames;
    fitFailures = failures;
    fitSamplesAdded = added;
    fitReported = reported;
  }
  int fitSpans = 0;
  for (size_t k = 0; k < fitted.size(); ++k) {
    const Handle(Geom_BSplineCurve)& c = fitted[k];
    const auto exact = sc.torusAt(fittedTimes[k]);
    for (int j = 1; j < c->NbKnots(); ++j) {
      const double a = c->Knot(j), b = c->Knot(j + 1);
      for (int m = 0; m < kFitPointsPerSpan; ++m)
        fitDev.add(exact, toVec(c->Value(a + (b - a) * m / kFitPointsPerSpan)), fittedTimes[k]);
      ++fitSpans;
    }
  }

  // --- Method 2: GeomAPI_IntSS from scratch at every frame. Snapshots are built (and timed)
  // outside the IntSS region: a translated snapshot is a B-spline copy, not intersection work.
  std::vector<Handle(Geom_Surface)> snapA, snapB;
  const double snapTime =
      tracer::bench::minTime(kRepeats, [&] { tracer::bench::snapshots(*torus, *plane, times, snapA, snapB); });

  double intssTime = std::numeric_limits<double>::infinity();
  long intssLinesTimed = 0;  // used, so the work cannot be optimised away
  for (int rep = 0; rep < kRepeats; ++rep) {
    long lines = 0;
    const double c = cpuSeconds();
    for (int i = 0; i < kFrames; ++i) {
      try {
        GeomAPI_IntSS inter(snapA[i], snapB[i], kTolerance);
        if (inter.IsDone()) lines += inter.NbLines();
      } catch (const Standard_Failure&) {
        // Counted in the analysis pass below.
      }
    }
    intssTime = std::min(intssTime, cpuSeconds() - c);
    intssLinesTimed = lines;
  }
  const double intssPerFrame = intssTime / kFrames;

  // Analysis pass, untimed: the same computation again, then sampling and chaining.
  Deviation intssDev;
  std::vector<IntssFrame> intssFrames;
  int minLines = std::numeric_limits<int>::max(), maxLines = 0, infiniteLines = 0;
  std::vector<tracer::bench::IntssFrame> lines;
  tracer::bench::intssFrames(snapA, snapB, kTolerance, lines, [&](size_t i, const Handle(Geom_Curve)& c) {
    const auto exact = sc.torusAt(times[i]);
    const double f = c->FirstParameter(), l = c->LastParameter();
    for (int m = 0; m < kIntssPointsPerLine; ++m)
      intssDev.add(exact, toVec(c->Value(f + (l - f) * m / (kIntssPointsPerLine - 1))), times[i]);
  });
  for (int i = 0; i < kFrames; ++i) {
    IntssFrame fr;
    fr.time = times[i];
    fr.failure = lines[i].failure;
    fr.lines = lines[i].lines;
    infiniteLines += lines[i].infinite;
    const tracer::bench::LineChains ch = tracer::bench::chainLines(lines[i].ends, kJoinDistance);
    fr.components = ch.components;
    fr.openComponents = ch.open;
    fr.gap = ch.gap;
    minLines = std::min(minLines, fr.lines);
    maxLines = std::max(maxLines, fr.lines);
    intssFrames.push_back(fr);
  }
  std::vector<double> intssWrong, intssCountWrong, intssOpen, intssFailed;
  double minGap = std::numeric_limits<double>::infinity(), maxGap = 0;  // over open frames
  for (const IntssFrame& fr : intssFrames) {
    if (fr.openComponents > 0) {
      minGap = std::min(minGap, fr.gap);
      maxGap = std::max(maxGap, fr.gap);
    }
    if (!fr.wrong()) continue;
    intssWrong.push_back(fr.time);
    if (!fr.failure.empty()) intssFailed.push_back(fr.time);
    if (fr.components != 1) intssCountWrong.push_back(fr.time);
    if (fr.openComponents > 0) intssOpen.push_back(fr.time);
  }

  // --- Report. ------------------------------------------------------------------------------
  const double ratioAmortised = intssPerFrame / trackPerFrame;
  const double ratioEvolution = intssPerFrame / evolvePerFrame;
  const bool passAmortised = ratioAmortised >= 100, passEvolution = ratioEvolution >= 100;
  const double fitPerFrame = fitTime / fitFrames;
  timespec res;
  clock_getres(CLOCK_PROCESS_CPUTIME_ID, &res);
  const double ms = 1e3;

  std::printf("Tracking vs GeomAPI_IntSS: torus through plane\n");
  std::printf("  t in [%.2f, %.2f], %d evenly spaced frames (one loop each, no event), tolerance %.0e\n",
              kT0, kT1, kFrames, kTolerance);
  std::printf("Machine: %s, %u hardware threads; OCCT %s; %s; build type %s\n", cpuModel().c_str(),
              std::thread::hardware_concurrency(), OCC_VERSION_COMPLETE, "compiler " __VERSION__,
              TRACER_BENCH_BUILD_TYPE);
  std::printf("  all times are single-thread process CPU time (TBB limited to 1 thread, tracking\n"
              "  serial), clock resolution %.0f ns, minimum of %d runs\n\n",
              res.tv_sec * 1e9 + res.tv_nsec, kRepeats);

  std::printf("CPU time                                          total [ms]   per frame [ms]\n");
  std::printf("  tracking, whole run (construction + seeding)   %10.3f   %10.5f  (/ %d frames)\n",
              trackFull * ms, trackPerFrame * ms, kFrames);
  std::printf("  tracking, seeding alone (times {%.2f})         %10.3f\n", kT0, trackSeed * ms);
  std::printf("  tracking, evolution only (whole - seeding)     %10.3f   %10.5f  (/ %d evolved frames)\n",
              (trackFull - trackSeed) * ms, evolvePerFrame * ms, kFrames - 1);
  std::printf("  IntSS from scratch (snapshots excluded)        %10.3f   %10.5f  (/ %d frames)\n",
              intssTime * ms, intssPerFrame * ms, kFrames);
  std::printf("  snapshots for IntSS (not in the line above)    %10.3f   %10.5f\n", snapTime * ms,
              snapTime / kFrames * ms);
  std::printf("  curve fit, fitLoop on every %dth frame         %10.3f   %10.5f  (/ %d fitted frames)\n\n",
              kFitEvery, fitTime * ms, fitPerFrame * ms, fitFrames);

  std::printf("CPU ratio IntSS / tracking per frame (target: tracking <= 1/100 of IntSS)\n");
  std::printf("  amortised with seeding   %8.1f   %s\n", ratioAmortised, passAmortised ? "PASS" : "FAIL");
  std::printf("  evolution only           %8.1f   %s\n\n", ratioEvolution, passEvolution ? "PASS" : "FAIL");

  auto deviationRow = [](const std::string& label, const Deviation& d) {
    std::printf("  %-40s %8ld    %.3e    %.3e    %.3f\n", label.c_str(), d.points, d.torus, d.plane,
                d.worstTime);
  };
  std::printf("Max deviation from the exact surfaces         points    torus        plane z=0    worst at t\n");
  deviationRow("tracking samples, all frames", trackDev);
  deviationRow("tracking samples, evolved frames only", evolvedDev);
  deviationRow("tracking fitted curves, " + std::to_string(fitFrames) + " frames", fitDev);
  deviationRow("IntSS lines, " + std::to_string(kIntssPointsPerLine) + " points per line", intssDev);
  std::printf("  fitted curves sampled at %d points per knot span, %d spans\n", kFitPointsPerSpan,
              fitSpans);
  std::printf("  fitLoop: its own span-midpoint deviation max %.3e, %d samples added, %d failures\n",
              fitReported, fitSamplesAdded, fitFailures);
  std::printf("  tracking: %.1f samples per frame on average; %ld steps (%ld rejected), %.2f refine\n"
              "  iterations per sample; seeding: %d IntSS lines, %d seed points, %d curves marched\n",
              double(trackSamples) / kFrames, tracked.stats.steps, tracked.stats.rejectedSteps,
              tracked.stats.meanRefineIterations(), tracked.stats.seed.intssLines,
              tracked.stats.seed.seedPoints, tracked.stats.seed.marched);
  std::printf("  IntSS: %d to %d lines per frame, %d lines with infinite bounds skipped\n\n", minLines,
              maxLines, infiniteLines);

  std::printf("Frames with a wrong loop count\n");
  std::printf("  tracking  %3zu of %d: %s\n", trackWrong.size(), kFrames, timesList(trackWrong).c_str());
  std::printf("  IntSS     %3zu of %d: %s\n", intssWrong.size(), kFrames, timesList(intssWrong).c_str());
  std::printf("    components != 1: %zu; with a missing piece (an unmatched end): %zu; IntSS failed: %zu\n",
              intssCountWrong.size(), intssOpen.size(), intssFailed.size());
  std::printf("    (IntSS line ends closer than %.0e are joined into components)\n", kJoinDistance);
  if (!intssOpen.empty())
    std::printf("    gap at an unmatched end, to the nearest other end: %.3e to %.3e\n", minGap, maxGap);

  if (!jsonPath.empty()) {
    std::ofstream out(jsonPath);
    if (!out) {
      std::cerr << "cannot write " << jsonPath << "\n";
      return 1;
    }
    out.precision(10);
    out << "{\n"
        << "  \"scenario\": \"torus-through-plane\",\n"
        << "  \"t0\": " << kT0 << ", \"t1\": " << kT1 << ", \"frames\": " << kFrames
        << ", \"tolerance\": " << kTolerance << ",\n"
        << "  \"machine\": {\"cpu\": \"" << cpuModel() << "\", \"hardware_threads\": "
        << std::thread::hardware_concurrency() << ", \"occt\": \"" << OCC_VERSION_COMPLETE
        << "\", \"build_type\": \"" << TRACER_BENCH_BUILD_TYPE
        << "\", \"timing\": \"single-thread process CPU time, min of " << kRepeats << " runs\"},\n"
        << "  \"cpu_seconds\": {\"tracking_total\": " << trackFull << ", \"tracking_seeding\": " << trackSeed
        << ", \"tracking_per_frame_amortised\": " << trackPerFrame
        << ", \"tracking_per_frame_evolution\": " << evolvePerFrame << ", \"intss_total\": " << intssTime
        << ", \"intss_per_frame\": " << intssPerFrame << ", \"snapshots_total\": " << snapTime
        << ", \"fit_per_fitted_frame\": " << fitPerFrame << "},\n"
        << "  \"ratio\": {\"amortised\": " << ratioAmortised << ", \"evolution_only\": " << ratioEvolution
        << ", \"target\": 100, \"pass_amortised\": " << (passAmortised ? "true" : "false")
        << ", \"pass_evolution_only\": " << (passEvolution ? "true" : "false") << "},\n"
        << "  \"deviation\": {\n"
        << "    \"tracking_samples\": {\"points\": " << trackDev.points << ", \"torus\": " << trackDev.torus
        << ", \"plane\": " << trackDev.plane << ", \"worst_time\": " << trackDev.worstTime << "},\n"
        << "    \"tracking_samples_evolved\": {\"points\": " << evolvedDev.points << ", \"torus\": "
        << evolvedDev.torus << ", \"plane\": " << evolvedDev.plane << ", \"worst_time\": "
        << evolvedDev.worstTime << "},\n"
        << "    \"tracking_fit\": {\"frames\": " << fitFrames << ", \"points\": " << fitDev.points
        << ", \"torus\": " << fitDev.torus << ", \"plane\": " << fitDev.plane
        << ", \"worst_time\": " << fitDev.worstTime << ", \"fitloop_reported\": " << fitReported << ", \"failures\": " << fitFailures << "},\n"
        << "    \"intss\": {\"points\": " << intssDev.points << ", \"torus\": " << intssDev.torus
        << ", \"plane\": " << intssDev.plane << ", \"worst_time\": " << intssDev.worstTime << "}\n"
        << "  },\n"
        << "  \"wrong_frames\": {\n"
        << "    \"tracking\": " << jsonList(trackWrong) << ",\n"
        << "    \"intss\": " << jsonList(intssWrong) << ",\n"
        << "    \"intss_component_count\": " << jsonList(intssCountWrong) << ",\n"
        << "    \"intss_missing_piece\": " << jsonList(intssOpen) << ",\n"
        << "    \"intss_failed\": " << jsonList(intssFailed) << ",\n"
        << "    \"intss_gap_max\": " << maxGap << "\n"
        << "  },\n"
        << "  \"intss_lines\": {\"min\": " << minLines << ", \"max\": " << maxLines
        << ", \"timed_total\": " << intssLinesTimed << "}\n"
        << "}\n";
    std::printf("\nWrote %s\n", jsonPath.c_str());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::string jsonPath;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--json") == 0 && i + 1 < argc) {
      jsonPath = argv[++i];
    } else {
      std::cerr << "usage: " << argv[0] << " [--json PATH]\n";
      return 2;
    }
  }
  try {
    return run(jsonPath);
  } catch (const std::exception& e) {
    std::cerr << "track_vs_intss: " << e.what() << "\n";
  } catch (const Standard_Failure& e) {
    std::cerr << "track_vs_intss: OCCT: " << e.GetMessageString() << "\n";
  }
  return 1;
}
