// Open faces against counts made without the tracker: a sphere moving across a bicubic B-spline
// sheet with random pole heights (every frame's loops and segments against a brute-force count
// of sign regions on a fine (u, v) grid), and a sphere across the top face of a real OCCT box
// (exact event times from the circle of section).
#include <gtest/gtest.h>

#include <BRepGProp_Face.hxx>
#include <BRepPrimAPI_MakeBox.hxx>
#include <BRep_Tool.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <cmath>

#include "event_checks.h"
#include "scenarios.h"
#include "tracer/track/tracker.h"

namespace tracer {
namespace {

using scenarios::GridCount;
using scenarios::SphereSectionGrid;

// Checks every frame of a run of a static face A against a moving sphere B (centre(t), radius):
// counts against the grid (frames where two grid resolutions disagree are skipped: a curve
// smaller than the grid), samples on the sphere, segment ends exactly on A's box.
void checkAgainstGrid(const Tracker& tracker, const TrackResult& res,
                      const std::function<Vec3(double)>& centre, double radius, int* skipped,
                      int* withSegments) {
  const Surface& A = tracker.pair().a().base();
  const SphereSectionGrid coarse(A, 301), fine(A, 601);
  const ParamBox& box = A.box();
  const double bound[4] = {box.u0, box.u1, box.v0, box.v1};
  double worst = 0;
  for (const Frame& f : res.frames) {
    const Vec3 c = centre(f.sampleTime);
    const GridCount g1 = coarse.count(c, radius), g2 = fine.count(c, radius);
    int loops = 0, segments = 0;
    for (const Loop& l : f.loops) {
      (l.closed ? loops : segments) += 1;
      for (const Sample& q : l.samples)
        worst = std::max(worst, std::abs((q.p - c).norm() - radius));
      if (l.closed) continue;
      for (int e = 0; e < 2; ++e) {
        ASSERT_EQ(l.ends[e].side, 0) << "t=" << f.time;
        const Sample& q = e == 0 ? l.samples.front() : l.samples.back();
        EXPECT_EQ(q.s[l.ends[e].curve / 2], bound[l.ends[e].curve]) << "t=" << f.time;
      }
    }
    if (!g1.ok || !g2.ok || g1.loops != g2.loops || g1.segments != g2.segments) {
      ++*skipped;
      continue;
    }
    EXPECT_EQ(loops, g2.loops) << "t=" << f.time;
    EXPECT_EQ(segments, g2.segments) << "t=" << f.time;
    if (segments > 0) ++*withSegments;
  }
  EXPECT_LE(worst, 1e-7);
}

TEST(BoundaryFaces, SphereAcrossBumpySheet) {
  const auto sheet = std::make_shared<DeformingSurface>(
      Surface::fromFace(scenarios::makeBumpySheetFace(2, 0.15, 42)), makeStaticField());
  const Vec3 c0(-3, 0.3, 0.2), v(6, 0, 0);
  const double r = 0.8;
  const auto sphere = std::make_shared<DeformingSurface>(
      Surface::fromFace(scenarios::makeSphereFace(c0, r)), makeTranslationField(v));
  Tracker tracker(sheet, sphere, 0, 1);
  const TrackResult res = tracker.run(tracker.evenTimes(101));
  int skipped = 0, withSegments = 0;
  checkAgainstGrid(
      tracker, res, [&](double t) { return Vec3(c0 + t * v); }, r, &skipped, &withSegments);
  EXPECT_LE(skipped, 3);
  EXPECT_GE(withSegments, 10);  // the sphere crosses both u-edges
  // Entering across x = -2 and leaving across x = 2: at least a segment born, a segment that
  // closes into a loop, a loop that opens, and a segment that dies.
  std::vector<std::string> kinds;
  for (const Event& e : res.events) kinds.push_back(e.kind);
  for (const char* k : {"boundary_create", "segment_closes", "loop_opens", "boundary_annihilate"})
    EXPECT_NE(std::find(kinds.begin(), kinds.end(), k), kinds.end()) << k;
}

// The top face of the box [0,2]^3 and the sphere of radius 0.8 centred (-1 + 4t, 1, 2.3): the
// section is the circle of radius rho = sqrt(0.55) about (xc, 1) in z = 2. It touches x = 0
// from outside at xc = -rho (a segment is born), leaves it at xc = rho (the segment closes),
// touches x = 2 at 2 - rho (the loop opens) and shrinks into it at 2 + rho.
TEST(BoundaryFaces, SphereAcrossBoxFace) {
  BRepPrimAPI_MakeBox mk(2, 2, 2);
  TopoDS_Face top;
  for (TopExp_Explorer it(mk.Shape(), TopAbs_FACE); it.More(); it.Next()) {
    const TopoDS_Face f = TopoDS::Face(it.Current());
    BRepGProp_Face prop(f);
    double u0, u1, v0, v1;
    prop.Bounds(u0, u1, v0, v1);
    gp_Pnt p;
    gp_Vec n;
    prop.Normal(0.5 * (u0 + u1), 0.5 * (v0 + v1), p, n);
    if (std::abs(p.Z() - 2) < 1e-12 && n.Z() > 0) top = f;
  }
  ASSERT_FALSE(top.IsNull());
  const auto face = std::make_shared<DeformingSurface>(Surface::fromFace(top), makeStaticField());
  const Vec3 c0(-1, 1, 2.3), v(4, 0, 0);
  const auto sphere = std::make_shared<DeformingSurface>(
      Surface::fromFace(scenarios::makeSphereFace(c0, 0.8)), makeTranslationField(v));
  const double rho = std::sqrt(0.55);
  const std::vector<double> exact = {(1 - rho) / 4, (1 + rho) / 4, (3 - rho) / 4, (3 + rho) / 4};
  const std::vector<std::string> kinds = {"boundary_create", "segment_closes", "loop_opens",
                                          "boundary_annihilate"};
  Tracker tracker(face, sphere, 0, 1);
  const TrackResult res = tracker.run(withFramesAround(tracker.evenTimes(81), exact));
  expectEvents(res, exact, kinds);
  int skipped = 0, withSegments = 0;
  checkAgainstGrid(
      tracker, res, [&](double t) { return Vec3(c0 + t * v); }, 0.8, &skipped, &withSegments);
  EXPECT_LE(skipped, 4);
  EXPECT_GE(withSegments, 20);
}

}  // namespace
}  // namespace tracer
