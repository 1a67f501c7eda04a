// Transition points and whole runs with events:
//   1. the transition points of torus-through-plane on [0,1] (exact: 0.075, 0.425, 0.575, 0.925);
//   2. the transition points of two bicubic B-spline sheets (4x4 patches each), one translated
//      through the other, checked against the surfaces themselves;
//   3. a 1001-frame tracked run of torus-through-plane on [0,1] with its four events, vs
//      GeomAPI_IntSS recomputed at every frame: CPU time per frame and wrong loop counts;
//   4. the same for an open face: plane-through-cylinder (a bounded cylinder patch, six
//      boundary events: segments born at corners, merged on an edge, ends jumping corners, a
//      segment dying on an edge), segment counts against the exact ones.
// All times are single-thread process CPU time (TBB limited to one thread).
//
// Usage: transitions_vs_intss

#include <BRepBuilderAPI_MakeFace.hxx>
#include <Geom_BSplineSurface.hxx>
#include <Standard_Failure.hxx>
#include <TColStd_Array1OfInteger.hxx>
#include <TColStd_Array1OfReal.hxx>
#include <TColgp_Array2OfPnt.hxx>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <iostream>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "bench_support.h"
#include "scenarios.h"
#include "tracer/core/error.h"
#include "tracer/track/tracker.h"
#include "tracer/track/transition.h"

namespace {

using tracer::Vec3;
using tracer::bench::chainLines;
using tracer::bench::minTime;
using tracer::scenarios::PlaneThroughCylinder;
using tracer::scenarios::TorusThroughPlane;

constexpr double kExactTimes[4] = {0.075, 0.425, 0.575, 0.925};
constexpr const char* kExactKinds[4] = {"create", "split", "merge", "annihilate"};
constexpr int kFrames = 1001;
constexpr double kTolerance = 1e-7;
constexpr double kEventSkip = 1e-9;    // frames this close to an event are not judged
constexpr double kJoinDistance = 1e-6;  // IntSS line ends closer than this are one point
constexpr int kListed = 30;

// Signed error of t against the nearest exact event time of the torus scenario.
double exactError(double t) {
  double best = std::numeric_limits<double>::infinity();
  for (double e : kExactTimes)
    if (std::abs(t - e) < std::abs(best)) best = t - e;
  return best;
}

bool nearEvent(double t) {
  for (double e : kExactTimes)
    if (std::abs(t - e) <= kEventSkip) return true;
  return false;
}

void printStats(const tracer::TransitionStats& s) {
  std::printf("  stats: %ld cell pairs, %ld culled by normal cones, %ld pairs solved, %ld solver boxes (%ld discarded, %ld "
              "certified, max depth %d), %ld roots before merging, %ld singular dropped\n",
              s.cellPairs, s.pairsConeCulled, s.pairsSolved, s.solver.boxes, s.solver.discarded, s.solver.certified,
              s.solver.maxDepth, s.rootsFound, s.singularRoots);
}

std::string timesList(const std::vector<double>& times) {
  std::string s;
  char buf[32];
  for (size_t i = 0; i < times.size() && i < kListed; ++i) {
    std::snprintf(buf, sizeof buf, "%s%.3f", i ? ", " : "", times[i]);
    s += buf;
  }
  if (times.size() > kListed) s += ", ...";
  return s.empty() ? "-" : s;
}

using tracer::scenarios::makeBicubicSheet;

// --- 4. An open face: tracking vs IntSS per frame, segment counts against the exact ones. ----
void openSurfaceCase(const tracer::TrackOptions& options) {
  const PlaneThroughCylinder sc;
  const auto cylinder = sc.cylinder();
  const auto plane = sc.plane();
  const std::vector<double> exact = PlaneThroughCylinder::eventTimes();
  const std::vector<std::string> kinds = PlaneThroughCylinder::eventKinds();
  auto atEvent = [&](double t) {
    return std::any_of(exact.begin(), exact.end(),
                       [&](double e) { return std::abs(t - e) <= kEventSkip; });
  };
  const tracer::Tracker tracker(cylinder, plane, 0, 1, options);
  const std::vector<double> times = tracker.evenTimes(kFrames);
  const tracer::bench::TrackVsIntss timed = tracer::bench::trackVsIntss(cylinder, plane, options, times, kTolerance);
  const tracer::TrackResult& tracked = timed.tracked;
  std::vector<double> trackWrong;
  double worstEnd = 0;
  for (const tracer::Frame& f : tracked.frames) {
    for (const tracer::Loop& l : f.loops) {
      if (l.closed) continue;
      for (const tracer::Sample* q : {&l.samples.front(), &l.samples.back()})
        worstEnd = std::max(worstEnd, tracker.pair().residual(*q, f.sampleTime).norm());
    }
    if (atEvent(f.time)) continue;
    bool wrong = static_cast<int>(f.loops.size()) != PlaneThroughCylinder::segments(f.time);
    for (const tracer::Loop& l : f.loops) wrong |= l.closed;
    if (wrong) trackWrong.push_back(f.time);
  }
  const std::vector<tracer::bench::IntssFrame>& frames = timed.frames;
  std::vector<double> intssWrong;
  int intssFailed = 0;
  for (int i = 0; i < kFrames; ++i) {
    if (atEvent(times[i])) continue;
    if (frames[i].failed()) {
      ++intssFailed;
      intssWrong.push_back(times[i]);
      continue;
    }
    const tracer::bench::LineChains ch = chainLines(frames[i].ends, kJoinDistance);
    // Segments are open components: the count must match, and every component must be open.
    if (ch.components != PlaneThroughCylinder::segments(times[i]) || ch.open != ch.components)
      intssWrong.push_back(times[i]);
  }
  std::printf(
      "4. Open face: plane through a bounded cylinder patch, t in [0,1], %d frames (tolerance "
      "%.0e)\n",
      kFrames, kTolerance);
  tracer::bench::printTrackVsIntss(timed, kFrames);
  std::printf("  events reported by the tracker: %zu (exact: %zu); boundary points found: %zu\n",
              tracked.events.size(), exact.size(), tracked.boundaryPoints.size());
  for (size_t k = 0; k < tracked.events.size(); ++k) {
    const tracer::Event& e = tracked.events[k];
    const double err =
        k < exact.size() ? e.time - exact[k] : std::numeric_limits<double>::quiet_NaN();
    std::printf("    %-20s %-5s t = %.15f  error %+.3e  %s\n", e.kind.c_str(), e.boundary.c_str(),
                e.time, err, k < kinds.size() && kinds[k] == e.kind ? "ok" : "WRONG KIND");
  }
  std::printf("  segment end points: largest |X^ - X| %.2e\n", worstEnd);
  std::printf("  frames with a wrong segment count (frames within %.0e of an event skipped)\n",
              kEventSkip);
  std::printf("    tracking %3zu of %d: %s\n", trackWrong.size(), kFrames,
              timesList(trackWrong).c_str());
  std::printf("    IntSS    %3zu of %d: %s  (failed: %d)\n", intssWrong.size(), kFrames,
              timesList(intssWrong).c_str(), intssFailed);
  std::printf("  tracking: zero wrong frames (target): %s\n", trackWrong.empty() ? "PASS" : "FAIL");
}

int run() {
  tbb::global_control oneThread(tbb::global_control::max_allowed_parallelism, 1);
  const double ms = 1e3;
  const TorusThroughPlane sc;
  const auto torus = sc.torus();
  const auto plane = sc.plane();

  // --- 1. Transition points of torus-through-plane. ------------------------------------------
  {
    const tracer::IntersectionPair pair(torus, plane);
    std::vector<tracer::TransitionPoint> pts;
    tracer::TransitionStats stats;
    const double t = minTime(5, [&] {
      tracer::TransitionStats s;
      pts = tracer::findTransitionPoints(pair, 0, 1, {}, &s);
      stats = s;
    });
    std::printf("1. Transition points, torus through plane, t in [0,1]\n");
    std::printf("  CPU time (min of 5): %.3f ms   target < 500 ms: %s\n", t * ms,
                t < 0.5 ? "PASS" : "FAIL");
    printStats(stats);
    std::printf("  %zu points (exact: 4)\n", pts.size());
    for (const auto& p : pts)
      std::printf("    t = %.15f  %-10s  error %+.3e  certified %d\n", p.t,
                  tracer::toString(p.type).c_str(), exactError(p.t), int(p.certified));
    std::printf("\n");
  }

  // --- 2. Transition points of two bicubic B-spline sheets. ----------------------------------
  {
    const TopoDS_Face fa = makeBicubicSheet([](double x, double y) { return 0.3 * std::sin(x) * std::cos(y) + 0.75; });
    const TopoDS_Face fb = makeBicubicSheet([](double x, double y) { return 0.2 * std::cos(1.3 * x + 0.4) * std::sin(0.7 * y); });
    const auto a = std::make_shared<tracer::DeformingSurface>(tracer::Surface::fromFace(fa),
                                                              tracer::makeTranslationField(Vec3(0, 0, -1.5)));
    const auto b = std::make_shared<tracer::DeformingSurface>(tracer::Surface::fromFace(fb),
                                                              tracer::makeStaticField());
    const tracer::IntersectionPair pair(a, b);
    std::vector<tracer::TransitionPoint> pts;
    tracer::TransitionStats stats;
    const double t = minTime(3, [&] {
      tracer::TransitionStats s;
      pts = tracer::findTransitionPoints(pair, 0, 1, {}, &s);
      stats = s;
    });
    std::printf("2. Transition points, two bicubic B-spline sheets (7x7 poles, 4x4 patches each),\n"
                "   A: z = 0.3 sin x cos y + 0.75 moved by (0,0,-1.5); B: z = 0.2 cos(1.3x+0.4) sin(0.7y) static\n");
    std::printf("  CPU time (min of 3): %.3f ms   target < 5000 ms: %s\n", t * ms,
                t < 5 ? "PASS" : "FAIL");
    printStats(stats);
    // What the normal cones buy: the same search with every box-overlapping pair solved.
    tracer::TransitionOptions all;
    all.normalCones = false;
    std::vector<tracer::TransitionPoint> same;
    const double tAll = minTime(3, [&] { same = tracer::findTransitionPoints(pair, 0, 1, all); });
    std::printf("  without normal-cone culling: %.3f ms, %zu points; ratio %.2f\n", tAll * ms, same.size(), tAll / t);
    std::printf("  %zu points\n", pts.size());
    int bad = 0;
    for (const auto& p : pts) {
      const tracer::DeformedD1 x = pair.a().d1(p.s, p.t), y = pair.b().d1(p.sh, p.t);
      const double res = (y.X - x.X).norm();
      const double par = x.normal().normalized().cross(y.normal().normalized()).norm();
      const bool ok = res < 1e-9 && par < 1e-7;
      if (!ok) ++bad;
      std::printf("    t = %.12f  %-10s  s = (%.6f, %.6f)  s^ = (%.6f, %.6f)  P = (%.6f, %.6f, %.6f)\n"
                  "        |X^-X| = %.2e  |n x n^| = %.2e  certified %d  %s\n",
                  p.t, tracer::toString(p.type).c_str(), p.s.x(), p.s.y(), p.sh.x(), p.sh.y(),
                  p.point.x(), p.point.y(), p.point.z(), res, par, int(p.certified),
                  ok ? "ok" : "FAILS CHECK");
    }
    std::printf("  points failing |X^-X| < 1e-9 or |n x n^| < 1e-7: %d\n\n", bad);
  }

  // --- 3. Whole run with events vs IntSS at every frame. -------------------------------------
  tracer::TrackOptions options;
  options.tolerance = kTolerance;
  options.parallelThreshold = std::numeric_limits<int>::max();
  const tracer::Tracker tracker(torus, plane, 0, 1, options);
  const std::vector<double> times = tracker.evenTimes(kFrames);

  const tracer::bench::TrackVsIntss timed = tracer::bench::trackVsIntss(torus, plane, options, times, kTolerance);
  const tracer::TrackResult& tracked = timed.tracked;
  std::vector<double> trackWrong;
  int openLoops = 0;
  for (const tracer::Frame& f : tracked.frames) {
    for (const tracer::Loop& l : f.loops) openLoops += !l.closed;
    if (nearEvent(f.time)) continue;
    if (static_cast<int>(f.loops.size()) != TorusThroughPlane::loopCount(f.time)) trackWrong.push_back(f.time);
  }

  // IntSS: snapshots outside the timing; each frame's intersection timed, then analysed.
  const std::vector<tracer::bench::IntssFrame>& frames = timed.frames;
  std::vector<double> intssWrong;
  int intssFailed = 0, intssOpenFrames = 0, infiniteLines = 0;
  double minGap = std::numeric_limits<double>::infinity(), maxGap = 0;  // over open frames
  int minLines = std::numeric_limits<int>::max(), maxLines = 0;
  for (int i = 0; i < kFrames; ++i) {
    const double t = times[i];
    const tracer::bench::IntssFrame& fr = frames[i];
    infiniteLines += fr.infinite;
    minLines = std::min(minLines, fr.lines);
    maxLines = std::max(maxLines, fr.lines);
    if (nearEvent(t)) continue;
    const int expected = TorusThroughPlane::loopCount(t);
    if (fr.failed()) {
      ++intssFailed;
      intssWrong.push_back(t);
      continue;
    }
    if (expected == 0 && fr.lines == 0) continue;
    const tracer::bench::LineChains ch = chainLines(fr.ends, kJoinDistance);
    if (ch.open > 0) {
      ++intssOpenFrames;
      minGap = std::min(minGap, ch.gap);
      maxGap = std::max(maxGap, ch.gap);
    }
    if (ch.components != expected || ch.open > 0) intssWrong.push_back(t);
  }

  std::printf("3. Torus through plane, t in [0,1], %d frames, with events (tolerance %.0e)\n", kFrames,
              kTolerance);
  tracer::bench::printTrackVsIntss(timed, kFrames);
  std::printf("  events reported by the tracker: %zu (exact: 4)\n", tracked.events.size());
  for (const tracer::Event& e : tracked.events) {
    double err = std::numeric_limits<double>::quiet_NaN();
    for (int k = 0; k < 4; ++k)
      if (e.kind == kExactKinds[k]) err = e.time - kExactTimes[k];
    std::printf("    %-10s t = %.15f  error %+.3e  offset %.3e\n", e.kind.c_str(), e.time, err, e.offset);
  }
  std::printf("  transition points in the result: %zu\n", tracked.transitions.size());
  std::printf("  frames with a wrong loop count (frames within %.0e of an event skipped)\n", kEventSkip);
  std::printf("    tracking %3zu of %d: %s  (open loops over all frames: %d)\n", trackWrong.size(), kFrames,
              timesList(trackWrong).c_str(), openLoops);
  std::printf("    IntSS    %3zu of %d: %s\n", intssWrong.size(), kFrames, timesList(intssWrong).c_str());
  std::printf("      IntSS failed: %d; frames with an open component: %d; infinite lines skipped: %d;\n"
              "      %d to %d lines per frame (line ends closer than %.0e joined)\n",
              intssFailed, intssOpenFrames, infiniteLines, minLines, maxLines, kJoinDistance);
  if (intssOpenFrames > 0)
    std::printf("      gap at an unmatched end, to the nearest other end: %.3e to %.3e\n", minGap, maxGap);
  std::printf("  tracking: zero wrong frames (target): %s\n\n",
              trackWrong.empty() ? "PASS" : "FAIL");
  openSurfaceCase(options);
  return 0;
}

}  // namespace

int main() {
  try {
    return run();
  } catch (const std::exception& e) {
    std::cerr << "transitions_vs_intss: " << e.what() << "\n";
  } catch (const Standard_Failure& e) {
    std::cerr << "transitions_vs_intss: OCCT: " << e.GetMessageString() << "\n";
  }
  return 1;
}
