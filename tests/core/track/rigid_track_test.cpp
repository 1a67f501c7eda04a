// Tracking under rigid motions (rotations, screws, keyframed placements) against analytic
// answers: event times from the geometry of the turning faces, the curves per frame.
#include <gtest/gtest.h>

#include <BRepAdaptor_Surface.hxx>
#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepFilletAPI_MakeFillet.hxx>
#include <BRepPrimAPI_MakeBox.hxx>
#include <BRepPrimAPI_MakeCylinder.hxx>
#include <BRep_Tool.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Edge.hxx>
#include <TopoDS_Vertex.hxx>
#include <gp_Ax3.hxx>
#include <gp_Pln.hxx>

#include <Eigen/Geometry>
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

// A torus (R = 2, r = 0.7) centred at (0, 0, 0.3), its axis first vertical, turning by a half
// turn about the horizontal x axis through its centre over t in [0, 1] (phi = pi t), through
// the static plane z = 0. The height on a torus whose axis makes the angle phi with z has the
// critical values c_z +- R sin(phi) +- r: the minimum 0.3 - 2 s - 0.7 < 0 and the maximum > 0
// always (s = |sin phi|), the saddles 0.3 + 2 s - 0.7 and 0.3 - 2 s + 0.7 cross the plane's
// height where s = 0.2 and s = 0.5. The plane cuts two loops while exactly one saddle is below
// it (s < 0.2 or s > 0.5), else one: events at t = asin(0.2)/pi, 1/6, 5/6, 1 - asin(0.2)/pi.
TEST(RigidTrack, TorusTumblingThroughAPlane) {
  auto a = moving(scenarios::makeTorusFace(Vec3(0, 0, 0.3), Vec3::UnitZ(), 2, 0.7),
                  makeRotationMotion(Vec3(0, 0, 0.3), Vec3::UnitX(), M_PI, 0, 1));
  auto b = still(scenarios::makeSquarePlaneFace(4, 0));
  Tracker tracker(a, b, 0, 1);
  const TrackResult res = tracker.run(tracker.evenTimes(61));
  const double e = std::asin(0.2) / M_PI;
  const double times[4] = {e, 1.0 / 6, 5.0 / 6, 1 - e};
  const char* kinds[4] = {"merge", "split", "merge", "split"};
  ASSERT_EQ(res.events.size(), 4u) << eventList(res);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(res.events[i].kind, kinds[i]) << i;
    EXPECT_NEAR(res.events[i].time, times[i], 1e-9) << i;
  }
  for (const Frame& f : res.frames) {
    const double s = std::abs(std::sin(M_PI * f.sampleTime));
    const size_t expected = (s < 0.2 || s > 0.5) ? 2 : 1;
    EXPECT_EQ(f.loops.size(), expected) << f.time;
    // On the plane and on the turned torus.
    const Vec3 axis = Eigen::AngleAxisd(M_PI * f.sampleTime, Vec3::UnitX()) * Vec3::UnitZ();
    const scenarios::Torus torus{Vec3(0, 0, 0.3), axis, 2, 0.7};
    for (const Loop& l : f.loops)
      for (const Sample& q : l.samples) {
        EXPECT_LT(std::abs(q.p.z()), 1e-7);
        EXPECT_LT(torus.distance(q.p), 1e-7);
      }
  }
}

TopoDS_Face faceOfType(const TopoDS_Shape& shape, GeomAbs_SurfaceType type, const std::function<bool(const TopoDS_Face&)>& pick = {}) {
  for (TopExp_Explorer it(shape, TopAbs_FACE); it.More(); it.Next()) {
    const TopoDS_Face f = TopoDS::Face(it.Current());
    if (BRepAdaptor_Surface(f).GetType() == type && (!pick || pick(f))) return f;
  }
  return {};
}

// A cylinder of radius 0.4 whose axis is tilted by beta = 20 degrees from z, screwed about the
// z axis (270 degrees, advance -0.6 over t in [0, 1]) through the top face of a box (z = 0):
// at every frame the curve is the ellipse of the turned, lowered axis line: centred where the
// axis meets z = 0, semi-axes 0.4 across the axis's horizontal direction and 0.4 / cos(beta)
// along it.
TEST(RigidTrack, ScrewedCylinderThroughABoxFace) {
  const double beta = 20 * M_PI / 180, rho = 0.4;
  const Vec3 a0(std::sin(beta), 0, std::cos(beta)), hit0(0.5, 0, 0);
  const Vec3 base = hit0 - 1.5 * a0;
  BRepPrimAPI_MakeCylinder cyl(gp_Ax2(gp_Pnt(base.x(), base.y(), base.z()), gp_Dir(a0.x(), a0.y(), a0.z())), rho, 3);
  const TopoDS_Face side = faceOfType(cyl.Shape(), GeomAbs_Cylinder);
  BRepPrimAPI_MakeBox box(gp_Pnt(-3, -3, -2), gp_Pnt(3, 3, 0));
  const TopoDS_Face top = faceOfType(box.Shape(), GeomAbs_Plane, [](const TopoDS_Face& f) {
    return std::abs(BRepAdaptor_Surface(f).Plane().Location().Z()) < 1e-12 &&
           std::abs(BRepAdaptor_Surface(f).Plane().Axis().Direction().Z()) > 0.5;
  });
  ASSERT_FALSE(side.IsNull());
  ASSERT_FALSE(top.IsNull());
  const double angle = 1.5 * M_PI, advance = -0.6;
  auto a = moving(side, makeScrewMotion(Vec3::Zero(), Vec3::UnitZ(), angle, advance, 0, 1));
  auto b = still(top);
  Tracker tracker(a, b, 0, 1);
  const TrackResult res = tracker.run(tracker.evenTimes(41));
  EXPECT_TRUE(res.events.empty()) << eventList(res);
  double worst = 0;
  for (const Frame& f : res.frames) {
    ASSERT_EQ(f.loops.size(), 1u) << f.time;
    EXPECT_TRUE(f.loops[0].closed);
    const double th = angle * f.time, dz = advance * f.time;
    const Vec3 dir = Eigen::AngleAxisd(th, Vec3::UnitZ()) * a0;
    const Vec3 onAxis = Eigen::AngleAxisd(th, Vec3::UnitZ()) * hit0 + Vec3(0, 0, dz);
    const Vec3 centre = onAxis - dz / dir.z() * dir;
    const Vec3 major = Vec3(dir.x(), dir.y(), 0).normalized(), minor = Vec3::UnitZ().cross(major);
    for (const Sample& q : f.loops[0].samples) {
      const Vec3 d = q.p - centre;
      const double x = d.dot(major) / (rho / std::cos(beta)), y = d.dot(minor) / rho;
      worst = std::max({worst, std::abs(std::hypot(x, y) - 1) * rho, std::abs(q.p.z())});
    }
  }
  EXPECT_LT(worst, 1e-7);
}

// Four keyframed placements of a sphere (radius 0.5) past the fillet face (radius 1, axis the
// y axis, the quarter x, z >= 0) of a filleted box edge; the screw between keyframes turns by
// up to 60 degrees. The curve exists while the sphere's centre is within 1.5 of the axis: the
// create and annihilate times are the roots of that distance along the exact path (found here
// by bisection on the closed-form motion); the keyframes in between, where the centre's
// velocity jumps, are no events and the curve runs on through them.
TEST(RigidTrack, KeyframedSpherePastAFilletFace) {
  BRepPrimAPI_MakeBox mkBox(gp_Pnt(-1, -2, -1), gp_Pnt(1, 2, 1));
  BRepFilletAPI_MakeFillet fillet(mkBox.Shape());
  for (TopExp_Explorer it(mkBox.Shape(), TopAbs_EDGE); it.More(); it.Next()) {
    const TopoDS_Edge edge = TopoDS::Edge(it.Current());
    const gp_Pnt p = BRep_Tool::Pnt(TopExp::FirstVertex(edge)), q = BRep_Tool::Pnt(TopExp::LastVertex(edge));
    if (std::abs(p.X() - 1) < 1e-9 && std::abs(q.X() - 1) < 1e-9 && std::abs(p.Z() - 1) < 1e-9 && std::abs(q.Z() - 1) < 1e-9)
      fillet.Add(1.0, edge);
  }
  fillet.Build();
  ASSERT_TRUE(fillet.IsDone());
  const TopoDS_Face face = faceOfType(fillet.Shape(), GeomAbs_Cylinder);
  ASSERT_FALSE(face.IsNull());
  const Vec3 d45 = Vec3(1, 0, 1).normalized();
  const std::vector<double> times = {0, 1.0 / 3, 2.0 / 3, 1};
  const double dist[4] = {1.9, 1.4, 1.42, 1.9}, ys[4] = {-0.5, -0.1, 0.2, 0.5}, turns[4] = {0, 40, 100, 130};
  std::vector<Rigid> keys;
  for (int j = 0; j < 4; ++j)
    keys.push_back({Eigen::AngleAxisd(turns[j] * M_PI / 180, Vec3(1, 2, 3).normalized()).toRotationMatrix(),
                    dist[j] * d45 + Vec3(0, ys[j], 0)});
  const RigidMotionPtr m = makePlacementMotion(times, keys);
  auto a = moving(scenarios::makeSphereFace(keys[0].p, 0.5), m);
  auto b = still(face);
  // The truth: the sphere's centre m(t) p0 at distance 1.5 from the y axis.
  auto f = [&](double t) {
    const Vec3 c = m->at(t).apply(keys[0].p);
    return std::hypot(c.x(), c.z()) - 1.5;
  };
  std::vector<double> roots;
  const int n = 3000;
  for (int i = 0; i < n; ++i) {
    double lo = double(i) / n, hi = double(i + 1) / n;
    if ((f(lo) < 0) == (f(hi) < 0)) continue;
    for (int it = 0; it < 100; ++it) {
      const double mid = 0.5 * (lo + hi);
      ((f(mid) < 0) == (f(lo) < 0) ? lo : hi) = mid;
    }
    roots.push_back(0.5 * (lo + hi));
  }
  ASSERT_EQ(roots.size(), 2u);
  for (double t : times) {
    const Vec3 c = m->at(t).apply(keys[0].p);
    EXPECT_GT(std::atan2(c.z(), c.x()), 0.6);  // the curve stays inside the face's quarter
    EXPECT_LT(std::atan2(c.z(), c.x()), 0.97);
  }
  Tracker tracker(a, b, 0, 1);
  const TrackResult res = tracker.run(tracker.evenTimes(31));
  ASSERT_EQ(res.events.size(), 2u) << eventList(res);
  EXPECT_EQ(res.events[0].kind, "create");
  EXPECT_NEAR(res.events[0].time, roots[0], 1e-9);
  EXPECT_EQ(res.events[1].kind, "annihilate");
  EXPECT_NEAR(res.events[1].time, roots[1], 1e-9);
  ASSERT_LT(roots[0], 1.0 / 3);
  ASSERT_GT(roots[1], 2.0 / 3);
  // Frames at and around the keyframes: one loop, on both surfaces, continuous (its size
  // changes by little between frames 1e-6 apart across the keyframe).
  const std::vector<double> around = {0.3, 1.0 / 3 - 1e-6, 1.0 / 3, 1.0 / 3 + 1e-6, 0.5, 2.0 / 3 - 1e-6, 2.0 / 3, 2.0 / 3 + 1e-6, 0.7};
  const TrackResult near = tracker.run(around);
  ASSERT_EQ(near.events.size(), 1u) << eventList(near);  // the create only: none at a keyframe
  EXPECT_NEAR(near.events[0].time, roots[0], 1e-9);
  std::vector<double> lengths;
  for (const Frame& fr : near.frames) {
    ASSERT_EQ(fr.loops.size(), 1u) << fr.time;
    const Vec3 c = m->at(fr.sampleTime).apply(keys[0].p);
    for (const Sample& q : fr.loops[0].samples) {
      EXPECT_LT(std::abs((q.p - c).norm() - 0.5), 1e-7);
      EXPECT_LT(std::abs(std::hypot(q.p.x(), q.p.z()) - 1), 1e-7);
    }
    lengths.push_back(fr.loops[0].polygonLength());
  }
  for (size_t i : {1u, 2u, 5u, 6u}) EXPECT_NEAR(lengths[i], lengths[i + 1], 1e-4) << i;
}

}  // namespace
}  // namespace tracer
