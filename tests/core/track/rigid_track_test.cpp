// Tracking under rigid motions (rotations, screws, keyframed placements) against analytic
// answers: event times from the geometry of the turning faces, the curves per frame.
#include <gtest/gtest.h>

#include <BRepBuilderAPI_MakeFace.hxx>
#include <gp_Ax3.hxx>
#include <gp_Pln.hxx>

#include <cmath>

#include "scenarios.h"
#include "tracer/track/tracker.h"

namespace tracer {
namespace {

std::shared_ptr<const DeformingSurface> moving(const TopoDS_Face& f, RigidMotionPtr m) {
  return std::make_shared<DeformingSurface>(Surface::fromFace(f), makeStaticField(), std::move(m));
}
std::shared_ptr<const DeformingSurface> still(const TopoDS_Face& f) {
  return std::make_shared<DeformingSurface>(Surface::fromFace(f), makeStaticField());
}

// The first event of `kind` within `tol` of time t, or null.
const Event* eventNear(const TrackResult& r, const std::string& kind, double t, double tol) {
  for (const Event& e : r.events)
    if (e.kind == kind && std::abs(e.time - t) <= tol) return &e;
  return nullptr;
}

std::string eventList(const TrackResult& r) {
  std::string s;
  for (const Event& e : r.events) s += e.kind + "@" + std::to_string(e.time) + " ";
  return s;
}

// A 2 x 2 plate in the plane x = 0 (y, z in [0, 2]: Part.makePlane(2, 2) turned to face x)
// turning once about the z axis through the origin over t in [0, 1], theta = 2 pi t, against
// the sphere of radius 0.5 centred at C = (1.2, 0, 0.3). The plate's plane has normal
// n = (cos theta, sin theta, 0) and the plate covers the half-plane of e = (-sin theta,
// cos theta, 0) >= 0: the sphere's centre is at distance 1.2 |cos theta| from the plane and at
// C.e = -1.2 sin theta along it, so the plate meets the sphere for theta in (pi, 2 pi) only,
// between the angles where 1.2 |cos theta| = 0.5 (create, annihilate: the plane touches the
// sphere at a point inside the plate). The circle, of radius sqrt(0.25 - 1.44 cos^2) centred
// at C - (C.n) n, reaches below z = 0 (the plate's edge) where its radius exceeds 0.3, i.e.
// |cos theta| < 1/3: there it is a segment, between the two boundary tangencies.
TEST(RigidTrack, PlateRotatingAgainstASphere) {
  const gp_Pln pln(gp_Ax3(gp_Pnt(0, 0, 0), gp_Dir(1, 0, 0), gp_Dir(0, 1, 0)));
  const TopoDS_Face plate = BRepBuilderAPI_MakeFace(pln, 0, 2, 0, 2).Face();
  const Vec3 C(1.2, 0, 0.3);
  const double r = 0.5;
  auto a = moving(plate, makeRotationMotion(Vec3::Zero(), Vec3::UnitZ(), 2 * M_PI, 0, 1));
  auto b = still(scenarios::makeSphereFace(C, r));
  TrackOptions o;
  o.tolerance = 1e-8;
  Tracker tracker(a, b, 0, 1, o);
  const TrackResult res = tracker.run(tracker.evenTimes(97));
  const double tc = (M_PI + std::acos(5.0 / 12)) / (2 * M_PI), ta = (2 * M_PI - std::acos(5.0 / 12)) / (2 * M_PI);
  const double to = (M_PI + std::acos(1.0 / 3)) / (2 * M_PI), tcl = (2 * M_PI - std::acos(1.0 / 3)) / (2 * M_PI);
  ASSERT_EQ(res.events.size(), 4u) << eventList(res);
  EXPECT_EQ(res.events[0].kind, "create");
  EXPECT_NEAR(res.events[0].time, tc, 1e-9);
  EXPECT_EQ(res.events[1].kind, "loop_opens");
  EXPECT_NEAR(res.events[1].time, to, 1e-9);
  EXPECT_EQ(res.events[2].kind, "segment_closes");
  EXPECT_NEAR(res.events[2].time, tcl, 1e-9);
  EXPECT_EQ(res.events[3].kind, "annihilate");
  EXPECT_NEAR(res.events[3].time, ta, 1e-9);
  // The transition points themselves, exact to the solver's precision.
  int found = 0;
  for (const TransitionPoint& p : res.transitions)
    if (std::abs(p.t - tc) < 1e-12 || std::abs(p.t - ta) < 1e-12) ++found;
  EXPECT_EQ(found, 2);
  // The curves per frame: on the circle of that frame, one closed loop or one segment.
  double worst = 0;
  for (const Frame& f : res.frames) {
    const double th = 2 * M_PI * f.sampleTime;
    const Vec3 n(std::cos(th), std::sin(th), 0);
    const double d = C.dot(n);
    const bool meets = th > M_PI && std::abs(d) < r;
    if (!meets || std::abs(f.sampleTime - tc) < 1e-6 || std::abs(f.sampleTime - ta) < 1e-6) {
      if (std::abs(f.sampleTime - tc) > 1e-3 && std::abs(f.sampleTime - ta) > 1e-3)
        EXPECT_EQ(f.loops.size(), meets ? 1u : 0u) << f.time;
      continue;
    }
    ASSERT_EQ(f.loops.size(), 1u) << f.time;
    const double rho = std::sqrt(r * r - d * d);
    const Vec3 centre = C - d * n;
    const bool open = std::abs(std::cos(th)) < 1.0 / 3;
    EXPECT_EQ(f.loops[0].closed, !open) << f.time;
    for (const Sample& q : f.loops[0].samples) {
      worst = std::max({worst, std::abs(q.p.dot(n)), std::abs((q.p - centre).norm() - rho)});
      EXPECT_GE(q.p.z(), -1e-9);
    }
  }
  EXPECT_LT(worst, 1e-7);
}

}  // namespace
}  // namespace tracer
