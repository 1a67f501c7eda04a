// Tracking between events, checked against exact answers: the torus-through-plane scenario,
// a torus whose loops cross the periodic seams, a sphere growing by a normal offset, a plane
// morphing into a higher one, runs backwards in time, the sampling bounds, and a curve
// across a crease of a face.
#include "tracer/track/tracker.h"

#include <gtest/gtest.h>

#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepBuilderAPI_Transform.hxx>
#include <Geom_BSplineSurface.hxx>
#include <TColStd_Array1OfInteger.hxx>
#include <TColStd_Array1OfReal.hxx>
#include <TColgp_Array2OfPnt.hxx>
#include <gp_Ax3.hxx>
#include <gp_Pln.hxx>
#include <BRepPrimAPI_MakeSphere.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>

#include <cmath>

#include "scenarios.h"
#include "tracer/core/error.h"

namespace tracer {
namespace {

using scenarios::TorusThroughPlane;

TopoDS_Face sphereFace(const Vec3& c, double r) {
  BRepPrimAPI_MakeSphere mk(gp_Pnt(c.x(), c.y(), c.z()), r);
  TopExp_Explorer it(mk.Shape(), TopAbs_FACE);
  return TopoDS::Face(it.Current());
}

// Largest distance of any sample from the two exact surfaces of the torus scenario.
double worstDeviation(const TorusThroughPlane& sc, const TrackResult& res) {
  double worst = 0;
  for (const Frame& f : res.frames) {
    const scenarios::Torus torus = sc.torusAt(f.time);
    for (const Loop& l : f.loops)
      for (const Sample& q : l.samples)
        worst = std::max({worst, torus.distance(q.p), TorusThroughPlane::planeDistance(q.p)});
  }
  return worst;
}

TEST(TrackTracker, TorusThroughPlaneBetweenEventsIsExact) {
  const TorusThroughPlane sc;
  Tracker tracker(sc.torus(), sc.plane(), 0.10, 0.40);
  const TrackResult res = tracker.run(tracker.evenTimes(301));
  ASSERT_EQ(res.frames.size(), 301u);
  for (const Frame& f : res.frames) {
    EXPECT_EQ(static_cast<int>(f.loops.size()), TorusThroughPlane::loopCount(f.time)) << "t=" << f.time;
    for (const Loop& l : f.loops) {
      EXPECT_TRUE(l.closed);
      EXPECT_GE(l.samples.size(), 8u);
    }
  }
  EXPECT_LE(worstDeviation(sc, res), 1e-7);
  EXPECT_TRUE(res.events.empty());
  EXPECT_EQ(res.stats.rejectedSteps, 0);
}

// The velocity a step ends with is the next step's (Loop::motion): only samples new to a loop
// (inserted by the resampling, made by an event's surgery, seeded) are evaluated at a step's
// start. Frames and events are those of a run whose steps evaluate every sample, since the kept
// velocity is the same function of the same jets.
TEST(TrackTracker, StepsReuseTheVelocitiesTheirRefinementEndedWith) {
  const TorusThroughPlane sc;
  Tracker tracker(sc.torus(), sc.plane(), 0.0, 1.0);
  const TrackResult res = tracker.run(tracker.evenTimes(1001));
  const TrackStats& st = res.stats;
  EXPECT_GT(st.velocitiesEvaluated, 0);  // the seeded and surgery-made samples' first steps
  EXPECT_LT(st.velocitiesEvaluated, st.samplesEvolved / 4) << st.velocitiesEvaluated << " of " << st.samplesEvolved;
  EXPECT_EQ(res.events.size(), 4u);
  EXPECT_EQ(st.unverifiedFrames, 0);
  // Every sample on both exact surfaces at its frame's own time (a frame at an event shows the
  // curves just after it).
  double worst = 0;
  for (const Frame& f : res.frames)
    for (const Loop& l : f.loops)
      for (const Sample& q : l.samples)
        worst = std::max({worst, sc.torusAt(f.sampleTime).distance(q.p), TorusThroughPlane::planeDistance(q.p)});
  EXPECT_LE(worst, 1e-7);
}

TEST(TrackTracker, SamplingStaysWithinItsBounds) {
  const TorusThroughPlane sc;
  TrackOptions o;
  o.spacing = {0.15, 0.03, 0.12, 8};
  Tracker tracker(sc.torus(), sc.plane(), 0.10, 0.40, o);
  const TrackResult res = tracker.run(tracker.evenTimes(61));
  for (const Frame& f : res.frames) {
    for (const Loop& l : f.loops) {
      const auto& q = l.samples;
      const size_t n = q.size();
      for (size_t i = 0; i < n; ++i) {
        const Sample& a = q[i];
        const Sample& b = q[(i + 1) % n];
        EXPECT_LE((b.p - a.p).norm(), o.spacing.maxSpacing + 1e-12) << "t=" << f.time;
        EXPECT_LE(turningAngle(a.tangent, b.tangent), o.spacing.maxTurning + 1e-12);
        // A gap below minSpacing survives only where deleting either end would break a bound.
        if ((b.p - a.p).norm() < o.spacing.minSpacing) {
          const Sample& before = q[(i + n - 1) % n];
          const Sample& after = q[(i + 2) % n];
          const bool keepA = (b.p - before.p).norm() > 0.75 * o.spacing.maxSpacing ||
                             turningAngle(before.tangent, b.tangent) > 0.75 * o.spacing.maxTurning;
          const bool keepB = (after.p - a.p).norm() > 0.75 * o.spacing.maxSpacing ||
                             turningAngle(a.tangent, after.tangent) > 0.75 * o.spacing.maxTurning;
          EXPECT_TRUE((keepA && keepB) || n <= 8u) << "t=" << f.time << " gap " << (b.p - a.p).norm();
        }
      }
    }
  }
}

TEST(TrackTracker, AllEvolutionFieldsAndParallelAgree) {
  const TorusThroughPlane sc;
  for (EvolutionField field : {EvolutionField::Zeta, EvolutionField::Eta, EvolutionField::Chi}) {
    TrackOptions o;
    o.field = field;
    Tracker tracker(sc.torus(), sc.plane(), 0.15, 0.35, o);
    const TrackResult res = tracker.run(tracker.evenTimes(41));
    EXPECT_LE(worstDeviation(sc, res), 1e-7) << "field " << int(field);
    for (const Frame& f : res.frames) EXPECT_EQ(f.loops.size(), 1u);
  }
  // The TBB path evolves each sample exactly as the serial one does.
  TrackOptions serial, parallel;
  serial.parallelThreshold = 1 << 30;
  parallel.parallelThreshold = 1;
  const TrackResult a = Tracker(sc.torus(), sc.plane(), 0.2, 0.3, serial).run({0.25, 0.3});
  const TrackResult b = Tracker(sc.torus(), sc.plane(), 0.2, 0.3, parallel).run({0.25, 0.3});
  ASSERT_EQ(a.frames.back().loops.at(0).samples.size(), b.frames.back().loops.at(0).samples.size());
  for (size_t i = 0; i < a.frames.back().loops[0].samples.size(); ++i)
    EXPECT_EQ(a.frames.back().loops[0].samples[i].p, b.frames.back().loops[0].samples[i].p);
}

TEST(TrackTracker, RunsBackwardsInTime) {
  const TorusThroughPlane sc;
  Tracker tracker(sc.torus(), sc.plane(), 0.40, 0.10);
  const TrackResult res = tracker.run(tracker.evenTimes(31));
  EXPECT_DOUBLE_EQ(res.frames.front().time, 0.40);
  EXPECT_DOUBLE_EQ(res.frames.back().time, 0.10);
  for (const Frame& f : res.frames) EXPECT_EQ(f.loops.size(), 1u);
  EXPECT_LE(worstDeviation(sc, res), 1e-7);
}

TEST(TrackTracker, LoopsCrossPeriodicSeams) {
  // Tilted about y, the torus's lowest point lies on its u seam (the +x side): the loops
  // around it straddle the seam, and their parameters must wrap.
  const double a = 30 * M_PI / 180;
  const Vec3 axis(std::sin(a), 0, std::cos(a));
  const Vec3 centre(0, 0, 2);
  auto torus = std::make_shared<DeformingSurface>(
      Surface::fromFace(scenarios::makeTorusFace(centre, axis, 2, 0.7)), makeTranslationField(Vec3(0, 0, -4)));
  auto plane = std::make_shared<DeformingSurface>(Surface::fromFace(scenarios::makeSquarePlaneFace(4, 0)),
                                                  makeStaticField());
  Tracker tracker(torus, plane, 0.10, 0.40);
  const TrackResult res = tracker.run(tracker.evenTimes(31));
  const Surface& A = torus->base();
  int crossings[2] = {0, 0};
  for (const Frame& f : res.frames) {
    ASSERT_EQ(f.loops.size(), 1u);
    const scenarios::Torus exact{centre + f.time * Vec3(0, 0, -4), axis, 2, 0.7};
    const auto& q = f.loops[0].samples;
    for (size_t i = 0; i < q.size(); ++i) {
      EXPECT_LE(exact.distance(q[i].p), 1e-7);
      EXPECT_LE(std::abs(q[i].p.z()), 1e-7);
      const Vec2 raw = q[(i + 1) % q.size()].s - q[i].s;
      for (int dir = 0; dir < 2; ++dir) {
        EXPECT_GE(q[i].s[dir], A.box().lower(dir));  // stored wrapped
        EXPECT_LT(q[i].s[dir], A.box().upper(dir));
        if (std::abs(raw[dir]) > 0.5 * A.period(dir)) ++crossings[dir];
      }
    }
  }
  EXPECT_GT(crossings[0], 0) << "no loop crossed the u seam: the test lost its point";
}

TEST(TrackTracker, GrowingSphereThroughPlaneByNormalOffset) {
  // Sphere of radius 1 at height 0.5 grows by 0.6 over [0,1]: it meets z = 0 in a circle of
  // radius sqrt((1 + 0.6 t)^2 - 0.25).
  const Vec3 centre(0.1, -0.2, 0.5);
  const Surface base = Surface::fromFace(sphereFace(centre, 1.0));
  auto sphere = std::make_shared<DeformingSurface>(base, makeNormalOffsetField(base, 0.6, 1e-8));
  auto plane = std::make_shared<DeformingSurface>(Surface::fromFace(scenarios::makeSquarePlaneFace(3, 0)),
                                                  makeStaticField());
  Tracker tracker(sphere, plane, 0.0, 1.0);
  const TrackResult res = tracker.run(tracker.evenTimes(11));
  for (const Frame& f : res.frames) {
    ASSERT_EQ(f.loops.size(), 1u) << "t=" << f.time;
    const double radius = 1 + 0.6 * f.time;
    const double circle = std::sqrt(radius * radius - 0.25);
    for (const Sample& q : f.loops[0].samples) {
      EXPECT_NEAR(q.p.z(), 0.0, 1e-7);
      EXPECT_NEAR(std::hypot(q.p.x() - centre.x(), q.p.y() - centre.y()), circle, 2e-7) << "t=" << f.time;
    }
  }
}

TEST(TrackTracker, PlaneMorphingIntoAHigherPlaneCutsASphere) {
  // The plane z = -0.5 morphs into z = 0.5 (same square): a static unit sphere at the origin
  // is cut in circles of radius sqrt(1 - z(t)^2), z(t) = -0.5 + t.
  auto lower = Surface::fromFace(scenarios::makeSquarePlaneFace(2, -0.5));
  auto upper = Surface::fromFace(scenarios::makeSquarePlaneFace(2, 0.5));
  auto plane = std::make_shared<DeformingSurface>(lower, makeMorphField(lower, upper));
  auto sphere = std::make_shared<DeformingSurface>(Surface::fromFace(sphereFace(Vec3::Zero(), 1.0)),
                                                   makeStaticField());
  Tracker tracker(plane, sphere, 0.0, 1.0);
  const TrackResult res = tracker.run(tracker.evenTimes(21));
  for (const Frame& f : res.frames) {
    ASSERT_EQ(f.loops.size(), 1u);
    const double z = -0.5 + f.time;
    for (const Sample& q : f.loops[0].samples) {
      EXPECT_NEAR(q.p.z(), z, 1e-7);
      EXPECT_NEAR(q.p.norm(), 1.0, 1e-7);
    }
  }
}

TEST(TrackTracker, RejectsBadInput) {
  const TorusThroughPlane sc;
  EXPECT_THROW(Tracker(sc.torus(), sc.plane(), 0.3, 0.3), InvalidInput);
  EXPECT_THROW(Tracker(sc.torus(), sc.plane(), 0.0, std::nan("")), InvalidInput);
  Tracker tracker(sc.torus(), sc.plane(), 0.1, 0.4);
  EXPECT_THROW(tracker.evenTimes(0), InvalidInput);
  EXPECT_THROW(tracker.run({0.5}), InvalidInput);
  EXPECT_THROW(tracker.run({0.3, 0.2}), InvalidInput);
  EXPECT_THROW(tracker.run({}), InvalidInput);
  EXPECT_THROW(tracker.run({0.1, 0.4 + 1e-9}), InvalidInput);
  // A cancelled run says so.
  EXPECT_THROW(tracker.run(tracker.evenTimes(5), [](int, int, double) { return false; }), Cancelled);
}

// A time that rounds a few ulps past an end (t0 + (t1 - t0) k / n in floating point) is that end:
// the frame is tracked and reported at the end itself.
TEST(TrackTracker, TimesAnUlpPastTheEndsAreTheEnds) {
  const TorusThroughPlane sc;
  Tracker tracker(sc.torus(), sc.plane(), 0.1, 0.4);
  const double past = std::nextafter(std::nextafter(0.4, 1.0), 1.0);
  const double before = std::nextafter(0.1, 0.0);
  const TrackResult res = tracker.run({before, 0.25, past});
  ASSERT_EQ(res.frames.size(), 3u);
  EXPECT_EQ(res.frames.front().time, 0.1);
  EXPECT_EQ(res.frames.back().time, 0.4);
  EXPECT_EQ(res.frames.back().loops.size(), 1u);  // one loop on [0.10, 0.40]
}

// Two static faces are a valid input: the torus held where the moving one is at t = 0.5
// (centre on the plane: two loops) gives the same exact curves at every time, both ways.
TEST(TrackTracker, TwoStaticFacesGiveTheSameCurvesAtEveryTime) {
  const TorusThroughPlane sc;
  gp_Trsf down;
  down.SetTranslation(gp_Vec(0, 0, -2));
  const TopoDS_Face lowered = TopoDS::Face(BRepBuilderAPI_Transform(sc.torusFace(), down, true).Shape());
  auto still = std::make_shared<DeformingSurface>(Surface::fromFace(lowered), makeStaticField());
  const scenarios::Torus torus = sc.torusAt(0.5);
  for (const auto& [t0, t1] : {std::pair{0.0, 1.0}, std::pair{1.0, 0.0}}) {
    Tracker tracker(still, sc.plane(), t0, t1);
    const TrackResult res = tracker.run(tracker.evenTimes(5));
    ASSERT_EQ(res.frames.size(), 5u);
    EXPECT_TRUE(res.events.empty());
    for (const Frame& f : res.frames) {
      EXPECT_TRUE(f.verified);
      ASSERT_EQ(f.loops.size(), 2u) << "t=" << f.time;
      for (const Loop& l : f.loops) {
        EXPECT_TRUE(l.closed);
        for (const Sample& q : l.samples) {
          EXPECT_LE(torus.distance(q.p), 1e-7);
          EXPECT_LE(TorusThroughPlane::planeDistance(q.p), 1e-7);
        }
      }
    }
  }
}

// A roof: a biquadratic B-spline over x in [0, 2], y in [0, 1] with a double knot at u = 1
// (x = 1), where the face is only C0: the ridge, with slopes 1.2 and -0.6 on its two sides.
TopoDS_Face roofFace() {
  TColgp_Array2OfPnt poles(1, 5, 1, 3);
  const double xs[5] = {0, 0.5, 1, 1.5, 2}, zs[5] = {0, 0.6, 1.2, 0.9, 0.3};
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 3; ++j) poles(i + 1, j + 1) = gp_Pnt(xs[i], 0.5 * j, zs[i] + (j == 1 ? 0.15 : 0));
  TColStd_Array1OfReal uk(1, 3), vk(1, 2);
  TColStd_Array1OfInteger um(1, 3), vm(1, 2);
  uk(1) = 0, uk(2) = 1, uk(3) = 2, um(1) = 3, um(2) = 2, um(3) = 3;
  vk(1) = 0, vk(2) = 1, vm(1) = 3, vm(2) = 3;
  Handle(Geom_BSplineSurface) s = new Geom_BSplineSurface(poles, uk, vk, um, vm, 2, 2);
  return BRepBuilderAPI_MakeFace(s, 1e-9).Face();
}

// The plane through the vertical line x = 1.3, y = 0.5 with normal (0, 1, 0), moved by a
// translation along y or turned about that line: it cuts the roof across its ridge in one
// segment, from the edge x = 0 to the edge x = 2, kinked where it crosses the ridge. Nothing
// happens: no event, one segment at every frame; the evolution must carry the kink (two
// one-sided tangents at one point) without a fallback.
TEST(TrackTracker, CurveAcrossACreaseEvolvesWithoutFallbacks) {
  const gp_Pln pln(gp_Ax3(gp_Pnt(1.3, 0.5, 0), gp_Dir(0, 1, 0), gp_Dir(1, 0, 0)));
  const TopoDS_Face plane = BRepBuilderAPI_MakeFace(pln, -3, 3, -3, 3).Face();
  auto roof = std::make_shared<DeformingSurface>(Surface::fromFace(roofFace()), makeStaticField());
  const Surface planeSurface = Surface::fromFace(plane);
  // The ridge is the one crease; a sphere's and a torus's double knots (their circles) are smooth.
  ASSERT_EQ(roof->base().creases(0).size(), 1u);
  EXPECT_NEAR(roof->base().creases(0)[0], 1, 1e-12);
  EXPECT_TRUE(roof->base().creases(1).empty());
  for (const Surface& smooth : {Surface::fromFace(sphereFace(Vec3(0, 0, 0), 1)), TorusThroughPlane().torus()->base()})
    EXPECT_TRUE(smooth.creases(0).empty() && smooth.creases(1).empty());
  const double angle = 15 * M_PI / 180;
  for (int motion = 0; motion < 2; ++motion) {
    auto tool = motion == 0
                    ? std::make_shared<DeformingSurface>(planeSurface, makeTranslationField(Vec3(0, 0.4, 0)))
                    : std::make_shared<DeformingSurface>(
                          planeSurface, makeStaticField(),
                          makeRotationMotion(Vec3(1.3, 0.5, 0), Vec3::UnitZ(), angle, 0, 1));
    Tracker tracker(roof, tool, 0, 1);
    const TrackResult res = tracker.run(tracker.evenTimes(11));
    SCOPED_TRACE(motion == 0 ? "translation" : "rotation");
    EXPECT_EQ(res.stats.fallbacks, 0);
    EXPECT_EQ(res.stats.evolutionReseeds, 0);
    EXPECT_EQ(res.stats.unverifiedFrames, 0);
    EXPECT_TRUE(res.events.empty());
    for (const Frame& f : res.frames) {
      ASSERT_EQ(f.loops.size(), 1u) << "t = " << f.time;
      const Loop& l = f.loops.front();
      EXPECT_FALSE(l.closed);
      // The plane at time t: through (1.3, 0.5 + 0.4 t) with normal (0, 1, 0), or turned by
      // angle t about the vertical line through (1.3, 0.5).
      const double th = motion == 1 ? angle * f.time : 0;
      const Vec3 n(-std::sin(th), std::cos(th), 0), c(1.3, 0.5 + (motion == 0 ? 0.4 * f.time : 0), 0);
      double worst = 0, xmin = 3, xmax = -1;
      for (const Sample& q : l.samples) {
        worst = std::max(worst, std::abs((q.p - c).dot(n)));
        xmin = std::min(xmin, q.p.x());
        xmax = std::max(xmax, q.p.x());
      }
      EXPECT_LT(worst, 1e-7) << "t = " << f.time;
      EXPECT_NEAR(xmin, 0, 1e-9);  // from edge to edge, across the ridge
      EXPECT_NEAR(xmax, 2, 1e-9);
    }
  }
}

// A sheet x = 2u, y = w^3, z = c w^2 (w = 2v - 1): S_v vanishes along the line v = 1/2, where
// the face has no normal. With c = 0 it is a plane given a singular parametrisation; with c > 0
// the line is a cuspidal edge, as on a swept tube whose path bends tighter than its radius
// (sweep_face 48 of the fuzz harness hung there: the resampling bisected the same 3D point
// thousands of times, its samples differing only in v). A plane x - 0.3 y = 0.8 + 0.4 t cuts
// the sheet from edge to edge across the line.
TopoDS_Face singularLineSheet(double c) {
  TColgp_Array2OfPnt poles(1, 2, 1, 4);
  const double ys[4] = {-1, 1, -1, 1};  // the Bernstein coefficients of w^3
  const double zs[4] = {c, -c / 3, -c / 3, c};  // and of c w^2
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 4; ++j) poles(i + 1, j + 1) = gp_Pnt(2.0 * i, ys[j], zs[j]);
  TColStd_Array1OfReal uk(1, 2), vk(1, 2);
  TColStd_Array1OfInteger um(1, 2), vm(1, 2);
  uk(1) = 0, uk(2) = 1, um(1) = 2, um(2) = 2;
  vk(1) = 0, vk(2) = 1, vm(1) = 4, vm(2) = 4;
  Handle(Geom_BSplineSurface) s = new Geom_BSplineSurface(poles, uk, vk, um, vm, 1, 3);
  return BRepBuilderAPI_MakeFace(s, 1e-9).Face();
}

TEST(TrackTracker, CurveAcrossALineWithoutNormalStaysSparse) {
  for (double c : {0.0, 0.3}) {
    SCOPED_TRACE(c == 0 ? "plane with a singular parametrisation" : "cuspidal edge");
    auto sheet = std::make_shared<DeformingSurface>(Surface::fromFace(singularLineSheet(c)), makeStaticField());
    const Vec3 n = Vec3(1, -0.3, 0).normalized();
    const gp_Pln pln(gp_Ax3(gp_Pnt(0.8, 0, 0), gp_Dir(n.x(), n.y(), n.z()), gp_Dir(0, 0, 1)));
    const TopoDS_Face plane = BRepBuilderAPI_MakeFace(pln, -4, 4, -4, 4).Face();
    auto tool = std::make_shared<DeformingSurface>(Surface::fromFace(plane), makeTranslationField(Vec3(0.4, 0, 0)));
    Tracker tracker(sheet, tool, 0, 1);
    const TrackResult res = tracker.run(tracker.evenTimes(11));
    for (const Frame& f : res.frames) {
      ASSERT_EQ(f.loops.size(), 1u) << "t = " << f.time << ", verified " << f.verified;
      const Loop& l = f.loops.front();
      EXPECT_FALSE(l.closed);
      // Length about 2.2 at the default spacing (0.25 of a unit-size pair, scaled): a few dozen
      // samples, not thousands piled on the singular line.
      EXPECT_LT(l.samples.size(), 200u) << "t = " << f.time;
      double worst = 0, ymin = 2, ymax = -2;
      for (const Sample& q : l.samples) {
        worst = std::max(worst, std::abs(q.p.x() - 0.3 * q.p.y() - (0.8 + 0.4 * f.time)));
        const double w = 2 * q.s.y() - 1;  // on the sheet: x = 2u, y = w^3, z = c w^2
        worst = std::max(worst, (q.p - Vec3(2 * q.s.x(), w * w * w, c * w * w)).norm());
        ymin = std::min(ymin, q.p.y());
        ymax = std::max(ymax, q.p.y());
      }
      EXPECT_LT(worst, 1e-7) << "t = " << f.time;
      EXPECT_NEAR(ymin, -1, 1e-9);  // from edge to edge, across the line without normal
      EXPECT_NEAR(ymax, 1, 1e-9);
    }
  }
}

}  // namespace
}  // namespace tracer
