// What the tracking-vs-IntSS benchmarks share: process CPU time, GeomAPI_IntSS on frozen
// snapshots of two deforming surfaces frame by frame, and the chaining of IntSS lines into
// connected components by their end points.
#pragma once

#include <GeomAPI_IntSS.hxx>
#include <Geom_Curve.hxx>
#include <Geom_Surface.hxx>
#include <Precision.hxx>
#include <Standard_Failure.hxx>

#include <algorithm>
#include <cstdio>
#include <memory>
#include <ctime>
#include <functional>
#include <limits>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

#include "tracer/geometry/deforming_surface.h"
#include "tracer/track/tracker.h"

namespace tracer::bench {

// CPU time of the whole process; with TBB held to one thread this is single-thread time.
inline double cpuSeconds() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

inline Vec3 toVec(const gp_Pnt& p) { return Vec3(p.X(), p.Y(), p.Z()); }

// IntSS lines chained into components by their end points (union-find): a line joins its own
// two ends; ends closer than joinDistance are one point. A component is open if one of its
// ends meets no other end; gap: the largest distance from such an end to the nearest other end.
struct LineChains {
  int components = 0, open = 0;
  double gap = 0;
};
inline LineChains chainLines(const std::vector<std::pair<Vec3, Vec3>>& ends, double joinDistance) {
  const int n = static_cast<int>(ends.size()) * 2;
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  auto point = [&](int i) { return i % 2 ? ends[i / 2].second : ends[i / 2].first; };
  std::vector<bool> met(n, false);
  for (int i = 0; i < n; i += 2) parent[find(i)] = find(i + 1);
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      if ((point(i) - point(j)).norm() < joinDistance) {
        met[i] = met[j] = true;
        parent[find(i)] = find(j);
      }
  std::vector<int> roots, openRoots;
  for (int i = 0; i < n; ++i) {
    const int r = find(i);
    if (std::find(roots.begin(), roots.end(), r) == roots.end()) roots.push_back(r);
    if (!met[i] && std::find(openRoots.begin(), openRoots.end(), r) == openRoots.end())
      openRoots.push_back(r);
  }
  LineChains out;
  for (int i = 0; i < n; ++i) {
    if (met[i]) continue;
    double nearest = std::numeric_limits<double>::infinity();
    for (int j = 0; j < n; ++j)
      if (j != i) nearest = std::min(nearest, (point(i) - point(j)).norm());
    out.gap = std::max(out.gap, nearest);
  }
  out.components = static_cast<int>(roots.size());
  out.open = static_cast<int>(openRoots.size());
  return out;
}

// Frozen snapshots of a and b at each time (B-spline copies, not intersection work: the
// benchmarks keep them out of the IntSS timing).
inline void snapshots(const DeformingSurface& a, const DeformingSurface& b, const std::vector<double>& times,
                      std::vector<Handle(Geom_Surface)>& snapA, std::vector<Handle(Geom_Surface)>& snapB) {
  const size_t n = times.size();
  snapA.resize(n);
  snapB.resize(n);
  for (size_t i = 0; i < n; ++i) {
    snapA[i] = a.snapshot(times[i], 1e-9);
    snapB[i] = b.snapshot(times[i], 1e-9);
  }
}

// What GeomAPI_IntSS returned at one frame.
struct IntssFrame {
  std::string failure;                      // set if IntSS failed ("not done", or the exception)
  int lines = 0, infinite = 0;              // lines returned; of them with infinite range
  std::vector<std::pair<Vec3, Vec3>> ends;  // end points of each finite line
  bool failed() const { return !failure.empty(); }
};

// GeomAPI_IntSS of one frame's snapshots; `seconds` gets the CPU time of the intersection
// alone (construction, or up to its exception), not of reading the lines. Every finite line
// is passed to perLine, if given.
inline IntssFrame intersectFrame(const Handle(Geom_Surface)& a, const Handle(Geom_Surface)& b, double tolerance,
                                 double& seconds,
                                 const std::function<void(const Handle(Geom_Curve)&)>& perLine = {}) {
  IntssFrame f;
  const double c = cpuSeconds();
  try {
    GeomAPI_IntSS inter(a, b, tolerance);
    seconds = cpuSeconds() - c;
    if (!inter.IsDone()) {
      f.failure = "not done";
      return f;
    }
    f.lines = inter.NbLines();
    for (int k = 1; k <= f.lines; ++k) {
      const Handle(Geom_Curve) cv = inter.Line(k);
      const double lo = cv->FirstParameter(), hi = cv->LastParameter();
      if (Precision::IsInfinite(lo) || Precision::IsInfinite(hi)) {
        ++f.infinite;
        continue;
      }
      if (perLine) perLine(cv);
      f.ends.emplace_back(toVec(cv->Value(lo)), toVec(cv->Value(hi)));
    }
  } catch (const Standard_Failure& e) {
    seconds = cpuSeconds() - c;
    f.failure = std::string("exception: ") + e.GetMessageString();
  }
  return f;
}

// IntSS at every frame of prebuilt snapshots (one run); returns the CPU time of the
// intersections alone. perLine(i, line) sees every finite line of frame i.
inline double intssFrames(const std::vector<Handle(Geom_Surface)>& snapA, const std::vector<Handle(Geom_Surface)>& snapB,
                          double tolerance, std::vector<IntssFrame>& out,
                          const std::function<void(size_t, const Handle(Geom_Curve)&)>& perLine = {}) {
  out.assign(snapA.size(), {});
  double total = 0;
  for (size_t i = 0; i < snapA.size(); ++i) {
    double seconds = 0;
    std::function<void(const Handle(Geom_Curve)&)> each;
    if (perLine) each = [&](const Handle(Geom_Curve)& c) { perLine(i, c); };
    out[i] = intersectFrame(snapA[i], snapB[i], tolerance, seconds, each);
    total += seconds;
  }
  return total;
}

// Minimum CPU time of `repeats` runs of f.
inline double minTime(int repeats, const std::function<void()>& f) {
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < repeats; ++i) {
    const double c = cpuSeconds();
    f();
    best = std::min(best, cpuSeconds() - c);
  }
  return best;
}

// One case of tracking vs IntSS at every frame: the minimum CPU time of 3 whole tracked runs
// over [0, 1] (Tracker built inside; `tracked` is the last result, the previous result's
// destruction is inside the timing, negligible), and IntSS on snapshots at the same times
// (snapshots made outside the timing, one run).
struct TrackVsIntss {
  double trackSeconds = 0, intssSeconds = 0;
  tracer::TrackResult tracked;
  std::vector<IntssFrame> frames;
};
inline TrackVsIntss trackVsIntss(const std::shared_ptr<const DeformingSurface>& a,
                                 const std::shared_ptr<const DeformingSurface>& b, const TrackOptions& options,
                                 const std::vector<double>& times, double tolerance) {
  TrackVsIntss r;
  r.trackSeconds = minTime(3, [&] {
    const Tracker tr(a, b, 0, 1, options);
    TrackResult run = tr.run(times);
    r.tracked = std::move(run);
  });
  std::vector<Handle(Geom_Surface)> snapA, snapB;
  snapshots(*a, *b, times, snapA, snapB);
  r.intssSeconds = intssFrames(snapA, snapB, tolerance, r.frames);
  return r;
}

// The timing rows of such a case: totals, per frame, and the ratio against the target 100.
inline void printTrackVsIntss(const TrackVsIntss& r, int frames) {
  const double ms = 1e3;
  const double trackPerFrame = r.trackSeconds / frames, intssPerFrame = r.intssSeconds / frames;
  const double ratio = intssPerFrame / trackPerFrame;
  std::printf("  tracking, whole run (min of 3)   %10.3f ms total   %10.5f ms per frame\n",
              r.trackSeconds * ms, trackPerFrame * ms);
  std::printf("  IntSS at every frame (1 run)     %10.3f ms total   %10.5f ms per frame\n",
              r.intssSeconds * ms, intssPerFrame * ms);
  std::printf("  ratio IntSS / tracking per frame: %.1f   target >= 100: %s\n", ratio,
              ratio >= 100 ? "PASS" : "FAIL");
}

}  // namespace tracer::bench
