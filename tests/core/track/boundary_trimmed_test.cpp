// Faces trimmed inside their UV box: a tilted plane sweeps a square with a circular hole.
// The line x + 0.3 y = a (a = -1.6 + t) meets the square's corners at a = -1.3, -0.7, 0.7, 1.3
// and touches the hole (radius 0.3) at |a| = 0.3 sqrt(1.09); every frame's segments are
// counted, independently, by sampling the line.
#include <gtest/gtest.h>

#include <BRepBuilderAPI_MakeFace.hxx>
#include <algorithm>
#include <cmath>
#include <gp_Pln.hxx>

#include "event_checks.h"
#include "scenarios.h"
#include "tracer/track/tracker.h"

namespace tracer {
namespace {

constexpr double kHole = 0.3, kTilt = 0.3;

// The vertical plane x + kTilt y = a0, a patch long enough that its own edges stay away.
TopoDS_Face tiltedPlane(double a0) {
  const gp_Dir n(1, kTilt, 0), d(-kTilt, 1, 0);
  return BRepBuilderAPI_MakeFace(gp_Pln(gp_Ax3(gp_Pnt(a0, 0, 0), n, d)), -3, 3, -1, 1).Face();
}

bool inRegion(double x, double y, double slack = 0) {
  return std::abs(x) <= 1 + slack && std::abs(y) <= 1 + slack && std::hypot(x, y) >= kHole - slack;
}

// Components of the line x = a - kTilt y inside the region, by sampling y.
int segmentsOnLine(double a) {
  int runs = 0;
  bool inside = false;
  for (int i = 0; i <= 40000; ++i) {
    const double y = -1.0 + 2.0 * i / 40000;
    const bool in = inRegion(a - kTilt * y, y);
    if (in && !inside) ++runs;
    inside = in;
  }
  return runs;
}

TEST(BoundaryTrimmed, TiltedPlaneSweepsAHoledSquare) {
  const double a0 = -1.6;
  const auto square = std::make_shared<DeformingSurface>(Surface::fromFace(scenarios::makeHoledSquareFace(1, kHole)), makeStaticField());
  const auto plane = std::make_shared<DeformingSurface>(Surface::fromFace(tiltedPlane(a0)),
                                                        makeTranslationField(Vec3(1, 0, 0)));
  const double touch = kHole * std::sqrt(1 + kTilt * kTilt);
  const std::vector<double> exact = {-1.3 - a0, -0.7 - a0, -touch - a0, touch - a0, 0.7 - a0, 1.3 - a0};
  const std::vector<std::string> kinds = {"vertex_create",  "vertex_jump", "boundary_split",
                                          "boundary_merge", "vertex_jump", "vertex_annihilate"};
  Tracker tracker(square, plane, 0, 3.2);
  const TrackResult res = tracker.run(withFramesAround(tracker.evenTimes(65), exact));
  expectEvents(res, exact, kinds);
  double worstEnd = 0, worstSample = 0;
  int framesWithTwo = 0;
  for (const Frame& f : res.frames) {
    const double a = a0 + f.sampleTime;
    int segments = 0;
    for (const Loop& l : f.loops) {
      EXPECT_FALSE(l.closed) << "t=" << f.time;
      ++segments;
      for (const Sample& q : l.samples) {
        worstSample = std::max({worstSample, std::abs(q.p.z()), std::abs(q.p.x() + kTilt * q.p.y() - a)});
        EXPECT_TRUE(inRegion(q.p.x(), q.p.y(), 1e-9)) << "t=" << f.time << " " << q.p.transpose();
      }
      for (const Sample* e : {&l.samples.front(), &l.samples.back()}) {
        const double x = e->p.x(), y = e->p.y();
        const double off = std::min({std::abs(std::abs(x) - 1), std::abs(std::abs(y) - 1),
                                     std::abs(std::hypot(x, y) - kHole)});
        worstEnd = std::max(worstEnd, off);
      }
    }
    // A frame at a segment's birth or death holds its point instead (the line touches there,
    // which the line's count takes as a segment or as none).
    if (f.points.empty())
      EXPECT_EQ(segments, segmentsOnLine(a)) << "t=" << f.time;
    else
      EXPECT_LE(std::abs(segments - segmentsOnLine(a)), static_cast<int>(f.points.size())) << "t=" << f.time;
    framesWithTwo += segments == 2 ? 1 : 0;
  }
  EXPECT_LT(worstEnd, 1e-8);
  EXPECT_LT(worstSample, 1e-8);
  EXPECT_GE(framesWithTwo, 12);
}

// The same sweep backwards in time meets the same events in reverse order.
TEST(BoundaryTrimmed, TiltedPlaneSweepsBackwards) {
  const double a0 = -1.6;
  const auto square = std::make_shared<DeformingSurface>(Surface::fromFace(scenarios::makeHoledSquareFace(1, kHole)), makeStaticField());
  const auto plane = std::make_shared<DeformingSurface>(Surface::fromFace(tiltedPlane(a0)),
                                                        makeTranslationField(Vec3(1, 0, 0)));
  Tracker tracker(square, plane, 2.6, 0.6);
  const TrackResult res = tracker.run(tracker.evenTimes(41));
  const double touch = kHole * std::sqrt(1 + kTilt * kTilt);
  const std::vector<double> exact = {0.7 - a0, touch - a0, -touch - a0, -0.7 - a0};
  const std::vector<std::string> kinds = {"vertex_jump", "boundary_split", "boundary_merge", "vertex_jump"};
  expectEvents(res, exact, kinds);
  for (const Frame& f : res.frames) EXPECT_EQ(static_cast<int>(f.loops.size()), segmentsOnLine(a0 + f.sampleTime));
}

}  // namespace
}  // namespace tracer
