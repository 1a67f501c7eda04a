// A tool through a cone's apex (issue 12): the cone x^2 + y^2 = (z tan a)^2, 0 <= z <= 2, of
// BRepPrimAPI_MakeCone(0, 1, 2) (apex at the origin, tan a = 1/2), static, against a moving
// plane or sphere. The events at the apex are no tangencies (the cone has no tangent plane
// there): they happen when the tool's surface passes through the origin, a time known in closed
// form. The curve counts of every frame are checked against a brute-force count of sign regions
// on a polar grid of the cone made without the tracker (the apex one node, the angle periodic).
#include <gtest/gtest.h>

#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepPrimAPI_MakeCone.hxx>
#include <BRep_Tool.hxx>
#include <Geom_ConicalSurface.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <gp_Pln.hxx>
#include <cmath>
#include <algorithm>
#include <functional>
#include <numeric>

#include "event_checks.h"
#include "scenarios.h"
#include "tracer/track/tracker.h"

namespace tracer {
namespace {

constexpr double kTanA = 0.5, kHeight = 2;

TopoDS_Face coneFace() {
  for (TopExp_Explorer it(BRepPrimAPI_MakeCone(0, 1, kHeight).Shape(), TopAbs_FACE); it.More(); it.Next()) {
    const TopoDS_Face f = TopoDS::Face(it.Current());
    if (!Handle(Geom_ConicalSurface)::DownCast(BRep_Tool::Surface(f)).IsNull()) return f;
  }
  return {};
}

std::shared_ptr<const DeformingSurface> staticCone() {
  return std::make_shared<DeformingSurface>(Surface::fromFace(coneFace()), makeStaticField());
}

// Distance of p (near the cone) from it: the cone's generators make the angle a with the axis.
double coneDistance(const Vec3& p) {
  const double ca = 1 / std::sqrt(1 + kTanA * kTanA), sa = kTanA * ca;
  return std::abs(std::hypot(p.x(), p.y()) * ca - p.z() * sa);
}

// The point of the cone at slant distance r along the generator at angle phi.
Vec3 conePoint(double phi, double r) {
  const double ca = 1 / std::sqrt(1 + kTanA * kTanA), sa = kTanA * ca;
  return Vec3(r * sa * std::cos(phi), r * sa * std::sin(phi), r * ca);
}

// Curves of the cone face with the zero set of f (f < 0 inside the tool), counted without the
// tracker: on an n x n polar grid (phi periodic, r from 0 at the apex, one node, to the rim),
// the 4-connected regions of one sign number curves + 1 (the face is a disk), and the segments
// are half the sign changes along the rim.
struct Count {
  int loops = 0, segments = 0;
};
Count gridCount(const std::function<double(const Vec3&)>& f, int n) {
  const double L = kHeight * std::sqrt(1 + kTanA * kTanA);
  const int nodes = 1 + n * n;  // node 0 the apex, then (i, j) with r = L j / n, j = 1..n
  std::vector<int> parent(nodes);
  std::iota(parent.begin(), parent.end(), 0);
  std::function<int(int)> root = [&](int k) { return parent[k] == k ? k : parent[k] = root(parent[k]); };
  std::vector<bool> neg(nodes);
  auto id = [&](int i, int j) { return j == 0 ? 0 : 1 + ((i % n + n) % n) * n + (j - 1); };
  neg[0] = f(Vec3::Zero()) < 0;
  for (int i = 0; i < n; ++i)
    for (int j = 1; j <= n; ++j) neg[id(i, j)] = f(conePoint(2 * M_PI * i / n, L * j / n)) < 0;
  auto join = [&](int a, int b) {
    if (neg[a] == neg[b]) parent[root(a)] = root(b);
  };
  for (int i = 0; i < n; ++i)
    for (int j = 1; j <= n; ++j) {
      join(id(i, j), id(i, j - 1));
      join(id(i, j), id(i + 1, j));
    }
  int regions = 0, changes = 0;
  for (int k = 0; k < nodes; ++k) regions += root(k) == k ? 1 : 0;
  for (int i = 0; i < n; ++i) changes += neg[id(i, n)] != neg[id(i + 1, n)] ? 1 : 0;
  Count c;
  c.segments = changes / 2;
  c.loops = regions - 1 - c.segments;
  return c;
}

// Checks every frame: samples on the cone and on the tool (its distance function `dist` at the
// frame's sample time), counts against the grid at two resolutions (frames where they disagree,
// a curve finer than the grid, are skipped and counted), every frame verified.
void checkFrames(const TrackResult& res, const std::function<double(const Vec3&, double)>& f,
                 const std::function<double(const Vec3&, double)>& dist, int* skipped) {
  double worst = 0;
  for (const Frame& fr : res.frames) {
    EXPECT_TRUE(fr.verified) << "t=" << fr.time;
    Count got;
    for (const Loop& l : fr.loops) {
      (l.closed ? got.loops : got.segments) += 1;
      for (const Sample& q : l.samples)
        worst = std::max({worst, coneDistance(q.p), std::abs(dist(q.p, fr.sampleTime))});
    }
    auto at = [&](const Vec3& p) { return f(p, fr.sampleTime); };
    const Count a = gridCount(at, 360), b = gridCount(at, 720);
    if (a.loops != b.loops || a.segments != b.segments) {
      ++*skipped;
      continue;
    }
    EXPECT_EQ(got.loops, b.loops) << "t=" << fr.time;
    EXPECT_EQ(got.segments, b.segments) << "t=" << fr.time;
  }
  EXPECT_LE(worst, 1e-7);
}

// The apex events of a run (detail 'apex').
std::vector<const Event*> apexEvents(const TrackResult& res) {
  std::vector<const Event*> out;
  for (const Event& e : res.events)
    if (e.detail == "apex") out.push_back(&e);
  return out;
}

// A square plane face through `point` with unit normal n, translated by v over [0, 1].
std::shared_ptr<const DeformingSurface> movingPlane(const Vec3& point, const Vec3& n, const Vec3& v) {
  const gp_Pln pln(gp_Pnt(point.x(), point.y(), point.z()), gp_Dir(n.x(), n.y(), n.z()));
  const TopoDS_Face face = BRepBuilderAPI_MakeFace(pln, -4, 4, -4, 4).Face();
  return std::make_shared<DeformingSurface>(Surface::fromFace(face), makeTranslationField(v));
}

// A plane whose normal is 20 degrees off the axis (less than 90 - a = 63.4: it meets the cone
// near the apex in an ellipse) rises through the apex: no curve before t* = 0.5 / (n.v), one
// loop after, born at the apex at t*; run backwards, the loop dies there.
TEST(TrackApex, TiltedPlaneThroughTheApexCreatesALoopAtTheExactTime) {
  const double b = 20 * M_PI / 180;
  const Vec3 n(std::sin(b) * std::cos(0.7), std::sin(b) * std::sin(0.7), std::cos(b));
  const Vec3 v(0.3, 0.1, 1.0), p0 = -0.5 * n;
  const double tStar = 0.5 / n.dot(v);
  auto f = [&](const Vec3& p, double t) { return n.dot(p - p0 - t * v); };  // < 0 below the plane
  for (bool forward : {true, false}) {
    Tracker tracker(staticCone(), movingPlane(p0, n, v), forward ? 0 : 1, forward ? 1 : 0);
    std::vector<double> times = withFramesAround(tracker.evenTimes(21), {tStar});
    if (!forward) std::reverse(times.begin(), times.end());
    const TrackResult res = tracker.run(times);
    const std::vector<const Event*> apex = apexEvents(res);
    ASSERT_EQ(res.events.size(), 1u) << "forward " << forward;
    ASSERT_EQ(apex.size(), 1u);
    EXPECT_EQ(apex[0]->kind, forward ? "create" : "annihilate");
    EXPECT_NEAR(apex[0]->time, tStar, 1e-9);
    EXPECT_LE(apex[0]->point.norm(), 1e-9);
    EXPECT_FALSE(apex[0]->reseeded);
    EXPECT_EQ(res.stats.fallbacks, 0);
    EXPECT_EQ(res.stats.evolutionReseeds, 0);
    int skipped = 0;
    checkFrames(res, f, f, &skipped);
    EXPECT_LE(skipped, 2);
    for (const Frame& fr : res.frames)
      EXPECT_EQ(fr.loops.size(), fr.time < tStar ? 0u : 1u) << fr.time;
  }
}

// A steep plane (normal 75 degrees off the axis: it cuts the cone in two generators when it
// passes through the apex) sweeps across it: one segment (a hyperbola's branch, ending on the
// rim) before and after; at t* it jumps from one side of the apex to the other ('apex_pass').
TEST(TrackApex, SteepPlaneArcPassesOverTheApex) {
  const double b = 75 * M_PI / 180;
  const Vec3 n(std::sin(b), 0, std::cos(b));
  const Vec3 v(0.6, 0.2, 0.1), p0 = -0.25 * n;
  const double tStar = 0.25 / n.dot(v);
  auto f = [&](const Vec3& p, double t) { return n.dot(p - p0 - t * v); };
  Tracker tracker(staticCone(), movingPlane(p0, n, v), 0, 1);
  const TrackResult res = tracker.run(withFramesAround(tracker.evenTimes(21), {tStar}));
  const std::vector<const Event*> apex = apexEvents(res);
  ASSERT_EQ(res.events.size(), 1u);
  ASSERT_EQ(apex.size(), 1u);
  EXPECT_EQ(apex[0]->kind, "apex_pass");
  EXPECT_NEAR(apex[0]->time, tStar, 1e-9);
  EXPECT_EQ(res.stats.fallbacks, 0);
  EXPECT_EQ(res.stats.evolutionReseeds, 0);
  int skipped = 0;
  checkFrames(res, f, f, &skipped);
  EXPECT_LE(skipped, 2);
  for (const Frame& fr : res.frames) EXPECT_EQ(fr.loops.size(), 1u) << fr.time;
}

// A sphere of radius 0.6 rising off the axis, centre c(t) = (0.2, 0.1, -0.8 + 2 t), reaches the
// apex at the roots of |c(t)| = 0.6 (t = 0.4 -+ sqrt(0.31) / 2). At both its normal at the apex
// is 21.8 degrees off the axis: a loop round the apex is born when the apex enters the ball (its
// top passes) and another when the apex leaves it (its bottom passes: the ball then cuts the
// cone in two circles). The other events (the ball's tangencies with the cone) are the
// transition search's; the counts of every frame are the grid's.
TEST(TrackApex, SphereThroughTheApexAtTheRootsOfItsDistance) {
  const Vec3 c0(0.2, 0.1, -0.8), v(0, 0, 2);
  const double r = 0.6;
  const double t1 = 0.4 - std::sqrt(0.31) / 2, t2 = 0.4 + std::sqrt(0.31) / 2;
  const auto sphere = std::make_shared<DeformingSurface>(Surface::fromFace(scenarios::makeSphereFace(c0, r)),
                                                         makeTranslationField(v));
  auto f = [&](const Vec3& p, double t) { return (p - c0 - t * v).norm() - r; };
  Tracker tracker(staticCone(), sphere, 0, 1);
  const TrackResult res = tracker.run(withFramesAround(tracker.evenTimes(41), {t1, t2}));
  const std::vector<const Event*> apex = apexEvents(res);
  ASSERT_EQ(apex.size(), 2u);
  EXPECT_NEAR(apex[0]->time, t1, 1e-9);
  EXPECT_NEAR(apex[1]->time, t2, 1e-9);
  EXPECT_EQ(apex[0]->kind, "create");
  EXPECT_EQ(apex[1]->kind, "create");
  EXPECT_EQ(res.stats.fallbacks, 0);
  EXPECT_EQ(res.stats.evolutionReseeds, 0);
  int skipped = 0;
  checkFrames(res, f, f, &skipped);
  EXPECT_LE(skipped, 3);
}

// The apex is found on the face's own surface: a pole row without a tangent plane, unlike a
// sphere's poles.
TEST(TrackApex, ConeApexIsAnApexAndSpherePolesAreNot) {
  const Surface cone = Surface::fromFace(coneFace());
  int apexes = 0;
  for (int dir = 0; dir < 2; ++dir)
    for (int end = 0; end < 2; ++end) {
      apexes += cone.apex(dir, end) ? 1 : 0;
      if (cone.apex(dir, end)) EXPECT_TRUE(cone.pole(dir, end));
    }
  EXPECT_EQ(apexes, 1);
  const Surface sphere = Surface::fromFace(scenarios::makeSphereFace(Vec3::Zero(), 1));
  for (int dir = 0; dir < 2; ++dir)
    for (int end = 0; end < 2; ++end) EXPECT_FALSE(sphere.apex(dir, end));
}

}  // namespace
}  // namespace tracer
