// Rigid motions: closed-form X, X_t and derivatives against finite differences, Chasles's
// screw of a placement against the placement, keyframe continuity, the event systems' motion
// forms against the exact motion, refusals.
#include "tracer/geometry/rigid_motion.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "scenarios.h"
#include "tracer/core/error.h"
#include "tracer/geometry/deforming_surface.h"
#include "tracer/track/motion_forms.h"
#include "tracer/track/transition_system.h"

namespace tracer {
namespace {

Rigid randomPlacement(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  Rigid g;
  g.R = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized().toRotationMatrix();
  g.p = Vec3(u(rng), u(rng), u(rng)) * 2;
  return g;
}

TEST(RigidMotion, RotationTurnsUniformlyAboutItsAxis) {
  const Vec3 c(1, 2, 3), k = Vec3(1, 1, 0).normalized();
  const RigidMotionPtr m = makeRotationMotion(c, Vec3(2, 2, 0), 2 * M_PI, 0.5, 1.5);
  const Vec3 y(0.3, -0.4, 2);
  for (double t : {0.5, 0.75, 1.0, 1.3, 1.5, 2.0}) {
    const double theta = 2 * M_PI * (t - 0.5);
    const Vec3 expected = c + Eigen::AngleAxisd(theta, k) * (y - c);
    EXPECT_LT((m->at(t).apply(y) - expected).norm(), 1e-14) << t;
  }
}

TEST(RigidMotion, ScrewAdvancesInProportionToTheTurn) {
  const RigidMotionPtr m = makeScrewMotion(Vec3(0, 0, 0), Vec3(0, 0, 3), M_PI, 2.0, 0, 1);
  const Vec3 y(1, 0, 0);
  EXPECT_LT((m->at(0.5).apply(y) - Vec3(0, 1, 1)).norm(), 1e-15);
  EXPECT_LT((m->at(1).apply(y) - Vec3(-1, 0, 2)).norm(), 1e-15);
  // A run backwards: the face as given at t0 = 1.
  const RigidMotionPtr b = makeScrewMotion(Vec3(0, 0, 0), Vec3(0, 0, 1), M_PI, 2.0, 1, 0);
  EXPECT_LT((b->at(1).apply(y) - y).norm(), 1e-15);
  EXPECT_LT((b->at(0).apply(y) - Vec3(-1, 0, 2)).norm(), 1e-15);
}

TEST(RigidMotion, ChaslesScrewReproducesThePlacement) {
  std::mt19937 rng(7);
  for (int i = 0; i < 200; ++i) {
    const Rigid g = randomPlacement(rng);
    const ScrewParameters s = screwOf(g);
    EXPECT_GE(s.angle, 0);
    EXPECT_LE(s.angle, M_PI + 1e-15);
    EXPECT_NEAR(s.point.dot(s.axis), 0, 1e-12);
    for (const Vec3& y : {Vec3(0, 0, 0), Vec3(1, -2, 0.5)}) {
      const Vec3 viaScrew = s.point + axisRotation(s.axis, s.angle) * (y - s.point) + s.advance * s.axis;
      EXPECT_LT((viaScrew - g.apply(y)).norm(), 1e-12);
    }
  }
  // A pure translation.
  const ScrewParameters tr = screwOf({Mat3::Identity(), Vec3(0, 3, 4)});
  EXPECT_EQ(tr.angle, 0);
  EXPECT_NEAR(tr.advance, 5, 1e-15);
}

TEST(RigidMotion, PlacementsPassThroughEveryKeyframeContinuously) {
  std::mt19937 rng(3);
  const std::vector<double> times = {0, 0.3, 0.7, 1.0};
  std::vector<Rigid> keys;
  for (size_t j = 0; j < times.size(); ++j) keys.push_back(randomPlacement(rng));
  const RigidMotionPtr m = makePlacementMotion(times, keys);
  const Vec3 y(0.2, 0.5, -0.7);
  const Rigid inv0 = keys[0].inverse();
  for (size_t j = 0; j < times.size(); ++j) {
    const Vec3 expected = (keys[j] * inv0).apply(y);
    EXPECT_LT((m->at(times[j]).apply(y) - expected).norm(), 1e-12) << j;
    // Continuous across the keyframe: both sides' limits agree.
    EXPECT_LT((m->at(times[j] - 1e-12).apply(y) - expected).norm(), 1e-9) << j;
  }
  // Every inner keyframe is a break of the time pieces (the end screws continue smoothly).
  const std::vector<double> br = m->breaks(-0.1, 1.1);
  for (double t : {0.3, 0.7})
    EXPECT_TRUE(std::any_of(br.begin(), br.end(), [&](double b) { return std::abs(b - t) < 1e-15; })) << t;
}

TEST(RigidMotion, BreaksBoundTheTurnAndDoNotDependOnTheRange) {
  const RigidMotionPtr m = makeRotationMotion(Vec3::Zero(), Vec3::UnitZ(), 2 * M_PI, 0, 1);
  const std::vector<double> b = m->breaks(0, 1);
  ASSERT_EQ(b.size(), 11u);  // 12 pieces of 30 degrees
  for (size_t i = 0; i < b.size(); ++i) EXPECT_NEAR(b[i], (i + 1) / 12.0, 1e-15);
  EXPECT_TRUE(m->breaks(b[2], b[3]).empty());
  EXPECT_EQ(m->breaks(0.05, 0.2).size(), 2u);
}

TEST(RigidMotion, DeformingSurfaceDerivativesMatchFiniteDifferences) {
  const TopoDS_Face sphere = scenarios::makeSphereFace(Vec3(0.3, 0, 0.1), 0.8);
  const Surface base = Surface::fromFace(sphere);
  std::mt19937 rng(11);
  const std::vector<Rigid> keys = {Rigid{}, randomPlacement(rng), randomPlacement(rng)};
  const RigidMotionPtr motions[] = {
      makeRotationMotion(Vec3(1, 0, 0), Vec3(0, 1, 1), 3.0, 0, 1),
      makeScrewMotion(Vec3(0, 1, 0), Vec3(1, 0, 1), -2.0, 0.7, 0, 1),
      makePlacementMotion({0, 0.4, 1}, keys)};
  for (const RigidMotionPtr& m : motions) {
    for (const OffsetFieldPtr& f : {makeStaticField(), makeNormalOffsetField(base, 0.2, 1e-7)}) {
      const DeformingSurface X(base, f, m);
      const double h = 1e-5;
      for (double t : {0.1, 0.55, 0.9}) {
        const Vec2 s(1.0, 0.3);
        const DeformedD2 d = X.d2(s, t);
        const DeformedD1 d1 = X.d1(s, t);
        EXPECT_LT((d.X - X.point(s, t)).norm(), 1e-14);
        EXPECT_LT((d1.U - d.U).norm(), 1e-13);
        const Vec3 Xt = (X.point(s, t + h) - X.point(s, t - h)) / (2 * h);
        EXPECT_LT((d.U - Xt).norm(), 1e-7) << m->describe() << " t=" << t;
        const Vec3 Xu = (X.point(s + Vec2(h, 0), t) - X.point(s - Vec2(h, 0), t)) / (2 * h);
        EXPECT_LT((d.X0 - Xu).norm(), 1e-7);
        const Vec3 Xtu = (X.d1(s + Vec2(h, 0), t).U - X.d1(s - Vec2(h, 0), t).U) / (2 * h);
        EXPECT_LT((d.U0 - Xtu).norm(), 1e-6);
        const Vec3 Xtv = (X.d1(s + Vec2(0, h), t).U - X.d1(s - Vec2(0, h), t).U) / (2 * h);
        EXPECT_LT((d.U1 - Xtv).norm(), 1e-6);
        const Vec3 Xuv = (X.d1(s + Vec2(0, h), t).X0 - X.d1(s - Vec2(0, h), t).X0) / (2 * h);
        EXPECT_LT((d.X01 - Xuv).norm(), 1e-6);
      }
      // The snapshot is the surface at that time.
      const Handle(Geom_BSplineSurface) snap = X.snapshot(0.65, 1e-7);
      const Vec2 s(0.7, -0.4);
      const gp_Pnt q = snap->Value(s.x(), s.y());
      EXPECT_LT((Vec3(q.X(), q.Y(), q.Z()) - X.point(s, 0.65)).norm(), 1e-6);
    }
  }
}

TEST(RigidMotion, CellFormsAreTheExactMotionToRounding) {
  // The event systems' forms (Taylor polynomials of cos and sin on a 30-degree piece) against
  // the closed form, on a grid of the cell and the piece.
  const TopoDS_Face sphere = scenarios::makeSphereFace(Vec3(0.3, 0, 0.1), 0.8);
  const Surface base = Surface::fromFace(sphere);
  const RigidMotionPtr m = makeScrewMotion(Vec3(1, 0, 0), Vec3(0, 1, 1), 2 * M_PI, 0.5, 0, 1);
  const DeformingSurface X(base, makeStaticField(), m);
  const double t0 = 5.0 / 12, t1 = 6.0 / 12;
  double worst = 0;
  for (const DeformedCell& c : deformedCells(X, t0, t1)) {
    for (int i = 0; i <= 4; ++i)
      for (int j = 0; j <= 4; ++j)
        for (int k = 0; k <= 8; ++k) {
          const double x[3] = {i / 4.0, j / 4.0, k / 8.0};
          const Vec2 s(c.box.u0 + x[0] * c.box.extent(0), c.box.v0 + x[1] * c.box.extent(1));
          const double t = t0 + x[2] * (t1 - t0);
          const double D = c.D.evaluate(x);
          const Vec3 N(c.N[0].evaluate(x), c.N[1].evaluate(x), c.N[2].evaluate(x));
          worst = std::max(worst, (N / D - X.point(s, t)).norm());
        }
  }
  EXPECT_LT(worst, 1e-14);
  EXPECT_LE(taylorDegree(M_PI / 12), 12);
  EXPECT_THROW(deformedCells(X, 0, 0.5), std::logic_error);  // more than one piece
}

TEST(RigidMotion, CellFormsInAMovingFrameAreTheInverseMotion) {
  // The event systems of a pair with one rigidly moving face are built in that face's moving
  // frame: a static face's forms there are g(t)^-1 x (RigidMotion::at inverted in closed
  // form), the moving face's own forms its body, x + t U, of degree 0 in t for a static field.
  const Surface sphere = Surface::fromFace(scenarios::makeSphereFace(Vec3(0.3, 0, 0.1), 0.8));
  const Surface plane = Surface::fromFace(scenarios::makeSquarePlaneFace(1, 0.2));
  const RigidMotionPtr m = makeScrewMotion(Vec3(1, 0, 0), Vec3(0, 1, 1), -2 * M_PI, 0.7, 0, 1);
  const DeformingSurface still(sphere, makeStaticField()), moving(plane, makeStaticField(), m);
  EXPECT_EQ(systemFrame(still, moving), m.get());
  EXPECT_EQ(systemFrame(moving, still), m.get());
  EXPECT_EQ(systemFrame(still, still), nullptr);
  EXPECT_EQ(systemFrame(moving, moving), nullptr);
  const double t0 = 7.0 / 12, t1 = 8.0 / 12;
  double worst = 0, worstBody = 0;
  int degree = 0;
  for (const DeformedCell& c : deformedCells(still, t0, t1, m.get())) {
    degree = std::max(degree, c.N[0].degree(2));
    for (int i = 0; i <= 4; ++i)
      for (int j = 0; j <= 4; ++j)
        for (int k = 0; k <= 8; ++k) {
          const double x[3] = {i / 4.0, j / 4.0, k / 8.0};
          const Vec2 s(c.box.u0 + x[0] * c.box.extent(0), c.box.v0 + x[1] * c.box.extent(1));
          const double t = t0 + x[2] * (t1 - t0);
          const Vec3 N(c.N[0].evaluate(x), c.N[1].evaluate(x), c.N[2].evaluate(x));
          worst = std::max(worst, (N / c.D.evaluate(x) - m->at(t).inverse().apply(sphere.point(s))).norm());
        }
  }
  for (const DeformedCell& c : deformedCells(moving, t0, t1, m.get())) {
    EXPECT_EQ(c.N[0].degree(2), 0);
    const double x[3] = {0.3, 0.6, 0.5};
    const Vec2 s(c.box.u0 + 0.3 * c.box.extent(0), c.box.v0 + 0.6 * c.box.extent(1));
    const Vec3 N(c.N[0].evaluate(x), c.N[1].evaluate(x), c.N[2].evaluate(x));
    worstBody = std::max(worstBody, (N / c.D.evaluate(x) - plane.point(s)).norm());
  }
  EXPECT_LT(worst, 1e-14);
  EXPECT_LT(worstBody, 1e-15);
  EXPECT_EQ(degree, taylorDegree(M_PI / 12));  // as the forward forms, not twice
}

TEST(RigidMotion, RefusesBadInputAndIllDefinedCombinations) {
  const Surface plane = Surface::fromFace(scenarios::makeSquarePlaneFace(1, 0));
  EXPECT_THROW(makeRotationMotion(Vec3::Zero(), Vec3::Zero(), 1, 0, 1), InvalidInput);
  EXPECT_THROW(makeRotationMotion(Vec3::Zero(), Vec3::UnitZ(), 0, 0, 1), InvalidInput);
  EXPECT_THROW(makeRotationMotion(Vec3::Zero(), Vec3::UnitZ(), 1, 1, 1), InvalidInput);
  EXPECT_THROW(makeScrewMotion(Vec3::Zero(), Vec3::UnitZ(), 0, 0, 0, 1), InvalidInput);
  EXPECT_THROW(makePlacementMotion({0}, {Rigid{}}), InvalidInput);
  EXPECT_THROW(makePlacementMotion({0, 0}, {Rigid{}, Rigid{}}), InvalidInput);
  EXPECT_THROW(makePlacementMotion({0, 1}, {Rigid{}, Rigid{}}), InvalidInput);
  Rigid skew;
  skew.R(0, 1) = 0.5;
  EXPECT_THROW(makePlacementMotion({0, 1}, {Rigid{}, skew}), InvalidInput);
  const RigidMotionPtr tilt = makeRotationMotion(Vec3::Zero(), Vec3::UnitX(), 1, 0, 1);
  EXPECT_THROW(DeformingSurface(plane, makeTranslationField(Vec3(0, 0, 1)), tilt), InvalidInput);
  EXPECT_THROW(DeformingSurface(plane, makeMorphField(plane, plane), tilt), InvalidInput);
  // A plane turning about its own normal slides in itself.
  EXPECT_THROW(DeformingSurface(plane, makeStaticField(), makeRotationMotion(Vec3::Zero(), Vec3::UnitZ(), 1, 0, 1)),
               DegenerateGeometry);
  EXPECT_NO_THROW(DeformingSurface(plane, makeStaticField(), tilt));
}

}  // namespace
}  // namespace tracer
