// Tests of tracer::DeformingSurface X(s,t) = x(s) + t U(s): composition, derivatives by finite
// differences, periodic wrapping and B-spline snapshots.
#include <gtest/gtest.h>

#include "geometry_test_support.h"
#include "scenarios.h"
#include "tracer/core/error.h"
#include "tracer/geometry/deforming_surface.h"

namespace tracer {
namespace {

using namespace geomtest;

const SphereSpec kSphere{};

struct Case {
  std::string name;
  std::shared_ptr<DeformingSurface> surface;
  // Parameters where derivatives may jump besides the base's patch boundaries (the pre-images
  // of a morph target's patch boundaries).
  std::vector<double> breaksU = {}, breaksV = {};
};

std::vector<Case> cases() {
  std::vector<Case> c;
  const Surface sphere = Surface::fromFace(makeSphereFace(kSphere));
  const Surface plane = Surface::fromFace(scenarios::makeSquarePlaneFace(2, 0));
  const Surface torus = Surface::fromFace(
      scenarios::makeTorusFace(Vec3(0, 0, 1), Vec3(0.3, 0, 1).normalized(), 2, 0.6));
  const Surface half = Surface::fromFace(makeCylinderFace(0.8, 2, M_PI));
  c.push_back({"static sphere", std::make_shared<DeformingSurface>(sphere, makeStaticField())});
  c.push_back({"translated sphere",
               std::make_shared<DeformingSurface>(sphere, makeTranslationField(Vec3(0.5, -1, 2)))});
  c.push_back({"translated torus",
               std::make_shared<DeformingSurface>(torus, makeTranslationField(Vec3(0, 0, -4)))});
  c.push_back({"offset sphere",
               std::make_shared<DeformingSurface>(sphere, makeNormalOffsetField(sphere, 0.3, 1e-7))});
  Case morph{"plane to half cylinder",
              std::make_shared<DeformingSurface>(plane, makeMorphField(plane, half))};
  for (double k : patchKnots(half, 0))
    morph.breaksU.push_back(plane.box().u0 + (k - half.box().u0) / half.box().extent(0) * plane.box().extent(0));
  for (double k : patchKnots(half, 1))
    morph.breaksV.push_back(plane.box().v0 + (k - half.box().v0) / half.box().extent(1) * plane.box().extent(1));
  c.push_back(morph);
  return c;
}

TEST(GeometryDeformingSurface, ConstructorChecks) {
  const Surface plane = Surface::fromFace(scenarios::makeSquarePlaneFace(2, 0));
  EXPECT_THROW(DeformingSurface(plane, nullptr), InvalidInput);
  EXPECT_THROW(DeformingSurface(plane, makeTranslationField(Vec3(1, 2, 0))), DegenerateGeometry);
  EXPECT_NO_THROW(DeformingSurface(plane, makeTranslationField(Vec3(1, 2, 0.5))));
  const DeformingSurface st(plane, makeStaticField());
  EXPECT_TRUE(st.isStatic());
  EXPECT_FALSE(DeformingSurface(plane, makeTranslationField(Vec3(0, 0, 1))).isStatic());
}

TEST(GeometryDeformingSurface, PointIsBasePlusTimesField) {
  Sampler rng(31);
  for (const Case& c : cases()) {
    SCOPED_TRACE(c.name);
    const DeformingSurface& X = *c.surface;
    for (int k = 0; k < 50; ++k) {
      const Vec2 s = rng.inBox(X.base().box());
      for (double t : {0.0, 0.35, 1.0, -0.8, 2.5}) {
        const Vec3 expected = X.base().point(s) + t * X.field().value(s);
        EXPECT_TRUE(closeRel(X.point(s, t), expected, 1e-13, "X(s,t)"));
        EXPECT_TRUE(closeRel(X.d1(s, t).X, expected, 1e-13, "d1.X"));
        EXPECT_TRUE(closeRel(X.d2(s, t).X, expected, 1e-13, "d2.X"));
        EXPECT_TRUE(closeRel(X.d1(s, t).U, X.field().value(s), 1e-14, "d1.U"));
      }
    }
  }
}

TEST(GeometryDeformingSurface, ExactShapesOverTime) {
  Sampler rng(32);
  const Surface sphere = Surface::fromFace(makeSphereFace(kSphere));
  const Vec3 v(0.5, -1, 2);
  const DeformingSurface moved(sphere, makeTranslationField(v));
  const double d = 0.3, tol = 1e-7;
  const DeformingSurface grown(sphere, makeNormalOffsetField(sphere, d, tol));
  for (int k = 0; k < 100; ++k) {
    const Vec2 s = rng.inBox(sphere.box());
    for (double t : {0.0, 0.4, 1.0, 3.0}) {
      // The translated sphere is the sphere about c + t v; the offset one has radius R + t d.
      EXPECT_NEAR((moved.point(s, t) - kSphere.centre - t * v).norm(), kSphere.R, 1e-10);
      EXPECT_NEAR((grown.point(s, t) - kSphere.centre).norm(), kSphere.R + t * d, 1e-10 + t * tol);
    }
  }
}

TEST(GeometryDeformingSurface, StaticIgnoresTime) {
  const Surface sphere = Surface::fromFace(makeSphereFace(kSphere));
  const DeformingSurface X(sphere, makeStaticField());
  Sampler rng(33);
  for (int k = 0; k < 20; ++k) {
    const Vec2 s = rng.inBox(sphere.box());
    const SurfaceD2 x = sphere.d2(s);
    for (double t : {-3.0, 0.0, 7.0}) {
      EXPECT_EQ(X.point(s, t), x.p);
      const DeformedD2 d = X.d2(s, t);
      EXPECT_EQ(d.X0, x.du);
      EXPECT_EQ(d.X1, x.dv);
      EXPECT_EQ(d.X00, x.duu);
      EXPECT_EQ(d.X01, x.duv);
      EXPECT_EQ(d.X11, x.dvv);
      EXPECT_EQ(d.U, Vec3::Zero());
      EXPECT_EQ(X.d1(s, t).U, Vec3::Zero());
    }
  }
}

TEST(GeometryDeformingSurface, DerivativesMatchFiniteDifferences) {
  Sampler rng(34);
  constexpr double h = 1e-5;
  for (const Case& c : cases()) {
    SCOPED_TRACE(c.name);
    const DeformingSurface& X = *c.surface;
    const Surface& base = X.base();
    for (double t : {0.0, 0.6, -1.3}) {
      auto P = [&](const Vec2& s) { return X.point(s, t); };
      auto X0 = [&](const Vec2& s) { return X.d1(s, t).X0; };
      auto X1 = [&](const Vec2& s) { return X.d1(s, t).X1; };
      auto U = [&](const Vec2& s) { return X.d1(s, t).U; };
      int checked = 0;
      while (checked < 15) {
        const Vec2 s = rng.awayFromKnots(base, 1e-3, 0.02);
        if (near(c.breaksU, s.x(), 1e-3) || near(c.breaksV, s.y(), 1e-3)) continue;
        ++checked;
        const DeformedD1 a = X.d1(s, t);
        const DeformedD2 b = X.d2(s, t);
        const Vec3 fd0 = centralDiff(P, s, 0, h);
        EXPECT_TRUE(closeRel(a.X0, fd0, 1e-6, "X0"));
        EXPECT_TRUE(closeRel(a.X1, centralDiff(P, s, 1, h), 1e-6, "X1"));
        EXPECT_TRUE(closeRel(a.normal(), a.X0.cross(a.X1), 1e-14, "normal"));
        EXPECT_TRUE(closeRel(b.X0, a.X0, 1e-13, "d2.X0"));
        EXPECT_TRUE(closeRel(b.X1, a.X1, 1e-13, "d2.X1"));
        EXPECT_TRUE(closeRel(b.U, a.U, 1e-14, "d2.U"));
        EXPECT_TRUE(closeRel(b.X00, centralDiff(X0, s, 0, h), 1e-5, "X00"));
        EXPECT_TRUE(closeRel(b.X01, centralDiff(X0, s, 1, h), 1e-5, "X01 (from X0)"));
        EXPECT_TRUE(closeRel(b.X01, centralDiff(X1, s, 0, h), 1e-5, "X01 (from X1)"));
        EXPECT_TRUE(closeRel(b.X11, centralDiff(X1, s, 1, h), 1e-5, "X11"));
        EXPECT_TRUE(closeRel(b.U0, centralDiff(U, s, 0, h), 1e-6, "U0"));
        EXPECT_TRUE(closeRel(b.U1, centralDiff(U, s, 1, h), 1e-6, "U1"));
        // And the time derivative of X is U.
        EXPECT_TRUE(closeRel((X.point(s, t + h) - X.point(s, t - h)) / (2 * h), a.U, 1e-8, "X_t"));
      }
    }
  }
}

TEST(GeometryDeformingSurface, PeriodicBaseWrapsTheField) {
  const Surface torus = Surface::fromFace(
      scenarios::makeTorusFace(Vec3(0, 0, 1), Vec3(0.3, 0, 1).normalized(), 2, 0.6));
  const Surface sphere = Surface::fromFace(makeSphereFace(kSphere));
  const DeformingSurface a(torus, makeNormalOffsetField(torus, -0.2, 1e-6));
  const DeformingSurface b(sphere, makeNormalOffsetField(sphere, 0.3, 1e-7));
  Sampler rng(35);
  for (const DeformingSurface* X : {&a, &b}) {
    const Surface& base = X->base();
    for (int k = 0; k < 40; ++k) {
      const Vec2 s = rng.inBox(base.box());
      for (int dir = 0; dir < 2; ++dir) {
        if (!base.periodic(dir)) continue;
        for (int m : {-1, 1, 2}) {
          Vec2 shifted = s;
          shifted[dir] += m * base.period(dir);
          const DeformedD2 p = X->d2(s, 0.7), q = X->d2(shifted, 0.7);
          EXPECT_TRUE(closeRel(X->point(shifted, 0.7), X->point(s, 0.7), 1e-12, "point"));
          EXPECT_TRUE(closeRel(q.X, p.X, 1e-12, "X"));
          EXPECT_TRUE(closeRel(q.X0, p.X0, 1e-10, "X0"));
          EXPECT_TRUE(closeRel(q.U, p.U, 1e-12, "U"));
          EXPECT_TRUE(closeRel(q.X11, p.X11, 1e-9, "X11"));
        }
      }
    }
  }
}

// ---- Snapshots -----------------------------------------------------------------------------

Vec3 at(const Handle(Geom_BSplineSurface)& s, const Vec2& x) { return toVec(s->Value(x.x(), x.y())); }

TEST(GeometryDeformingSurface, SnapshotStaticIsTheBase) {
  const Surface sphere = Surface::fromFace(makeSphereFace(kSphere));
  const DeformingSurface X(sphere, makeStaticField());
  for (double t : {0.0, 0.5, 3.0}) {
    const Handle(Geom_BSplineSurface) snap = X.snapshot(t, 1e-7);
    ASSERT_FALSE(snap.IsNull());
    Sampler rng(36);
    for (int k = 0; k < 50; ++k) {
      const Vec2 s = rng.inBox(sphere.box());
      EXPECT_TRUE(closeRel(at(snap, s), X.point(s, t), 1e-12, "static snapshot"));
    }
  }
}

TEST(GeometryDeformingSurface, SnapshotTranslationIsExact) {
  const Surface torus = Surface::fromFace(
      scenarios::makeTorusFace(Vec3(0, 0, 1), Vec3(0.3, 0, 1).normalized(), 2, 0.6));
  const DeformingSurface X(torus, makeTranslationField(Vec3(0.2, 0.1, -4)));
  for (double t : {0.0, 0.25, 1.0, -0.5}) {
    const Handle(Geom_BSplineSurface) snap = X.snapshot(t, 1e-3);
    ASSERT_FALSE(snap.IsNull());
    // Exact (not a fit within the loose tolerance asked for).
    Sampler rng(37);
    for (int k = 0; k < 100; ++k) {
      const Vec2 s = rng.inBox(torus.box());
      EXPECT_TRUE(closeRel(at(snap, s), X.point(s, t), 1e-12, "translated snapshot"));
    }
  }
  // The snapshot is a new surface: the base is not moved.
  const Handle(Geom_BSplineSurface) snap = X.snapshot(1.0, 1e-7);
  EXPECT_NE(snap.get(), torus.bspline().get());
  const Vec2 s(1.0, 2.0);
  EXPECT_TRUE(closeRel(at(torus.bspline(), s), torus.point(s), 1e-12, "base untouched"));
}

TEST(GeometryDeformingSurface, SnapshotOfNormalOffsetIsWithinTolerance) {
  const Surface plane = Surface::fromFace(scenarios::makeSquarePlaneFace(2, 0));
  const Surface sphere = Surface::fromFace(makeSphereFace(kSphere));
  const Surface torus = Surface::fromFace(
      scenarios::makeTorusFace(Vec3(0, 0, 1), Vec3(0.3, 0, 1).normalized(), 2, 0.6));
  struct S {
    const char* name;
    const Surface* base;
    double d, fieldTol, snapTol;
  };
  for (const S& c : {S{"plane", &plane, 0.4, 1e-8, 1e-7}, S{"sphere", &sphere, 0.3, 1e-7, 1e-6},
                     S{"torus", &torus, -0.2, 1e-6, 1e-5}}) {
    SCOPED_TRACE(c.name);
    const DeformingSurface X(*c.base, makeNormalOffsetField(*c.base, c.d, c.fieldTol));
    for (double t : {0.5, 1.0}) {
      Handle(Geom_BSplineSurface) snap;
      ASSERT_NO_THROW(snap = X.snapshot(t, c.snapTol));
      ASSERT_FALSE(snap.IsNull());
      double u0, u1, v0, v1;
      snap->Bounds(u0, u1, v0, v1);
      EXPECT_NEAR(u0, c.base->box().u0, 1e-12);
      EXPECT_NEAR(u1, c.base->box().u1, 1e-12);
      EXPECT_NEAR(v0, c.base->box().v0, 1e-12);
      EXPECT_NEAR(v1, c.base->box().v1, 1e-12);
      Sampler rng(38);
      for (int k = 0; k < 300; ++k) {
        const Vec2 s = rng.inBox(c.base->box());
        EXPECT_LE((at(snap, s) - X.point(s, t)).norm(), c.snapTol) << "s = " << s.transpose();
      }
    }
  }
}

TEST(GeometryDeformingSurface, SnapshotOfMorphIsWithinTolerance) {
  const Surface plane = Surface::fromFace(scenarios::makeSquarePlaneFace(2, 0));
  const Surface half = Surface::fromFace(makeCylinderFace(0.8, 2, M_PI));
  const DeformingSurface X(plane, makeMorphField(plane, half));
  constexpr double tol = 1e-6;
  const Handle(Geom_BSplineSurface) snap = X.snapshot(0.5, tol);
  Sampler rng(39);
  for (int k = 0; k < 300; ++k) {
    const Vec2 s = rng.inBox(plane.box());
    EXPECT_LE((at(snap, s) - X.point(s, 0.5)).norm(), tol) << "s = " << s.transpose();
  }
}

}  // namespace
}  // namespace tracer

namespace tracer {
namespace {

using namespace geomtest;

Vec3 valueAt(const Handle(Geom_BSplineSurface)& s, const Vec2& x) { return toVec(s->Value(x.x(), x.y())); }

TopoDS_Face sphereOnAxis(const Vec3& c, double r, const Vec3& axis) {
  return firstFace(BRepPrimAPI_MakeSphere(gp_Ax2(toPnt(c), gp_Dir(axis.x(), axis.y(), axis.z())), r).Shape());
}

// Issue 12 (fuzz morph_tool seed 6 and 11 more): a sphere morphing into a sphere on the same
// axis. Its snapshot was fitted by bicubic interpolation, which converges slowly on the
// sphere's rational 120-degree spans: 1.3e-8 with 512 cells, not the 1e-9 the seeding asks
// for, and the run raised NotConvergedError. The two spheres' B-splines share degrees, knots
// and weights, so the snapshot is exact: the sphere of centre (1-t) c0 + t c1 and radius
// (1-t) r0 + t r1, checked analytically.
TEST(GeometryDeformingSurface, SnapshotOfSphereMorphIsExact) {
  const Vec3 axis(0.851092080711266, -0.4137235222133963, -0.3232261086575611);
  const Vec3 c0(2.278396651736845, -1.73714978853963, 2.3133549407313927);
  const Vec3 c1(6.399528820378852, -2.638672740782742, -14.976995211335499);
  const double r0 = 2.2896692763225763, r1 = 3.9545032675654688;
  const Surface a = Surface::fromFace(sphereOnAxis(c0, r0, axis));
  const Surface b = Surface::fromFace(sphereOnAxis(c1, r1, axis));
  const DeformingSurface X(a, makeMorphField(a, b));
  for (double t : {0.25, 0.4414448464526356, 0.5640877023510633, 1.0, 1.3}) {
    SCOPED_TRACE(::testing::Message() << "t = " << t);
    SnapshotReport rep;
    Handle(Geom_BSplineSurface) snap;
    ASSERT_NO_THROW(snap = X.snapshot(t, 1e-9, &rep));
    EXPECT_TRUE(rep.exact);
    EXPECT_TRUE(rep.reached);
    const Vec3 c = (1 - t) * c0 + t * c1;
    const double r = (1 - t) * r0 + t * r1;
    Sampler rng(45);
    double worstSphere = 0, worstX = 0;
    for (int k = 0; k < 400; ++k) {
      const Vec2 s = rng.inBox(a.box());
      const Vec3 p = valueAt(snap, s);
      worstSphere = std::max(worstSphere, std::abs((p - c).norm() - r));
      worstX = std::max(worstX, (p - X.point(s, t)).norm());
    }
    EXPECT_LE(worstSphere, 1e-12 * (c.norm() + r));
    EXPECT_LE(worstX, 1e-12 * (c.norm() + r));
  }
  // Spheres on different axes: the same parametrisation (so the same weights), turned; the
  // blend is no sphere, but still exact against X.
  const Surface d = Surface::fromFace(sphereOnAxis(c1, r1, Vec3(0.2, 0.9, -0.4).normalized()));
  const DeformingSurface Y(a, makeMorphField(a, d));
  SnapshotReport rep;
  const Handle(Geom_BSplineSurface) snap = Y.snapshot(0.5, 1e-9, &rep);
  EXPECT_TRUE(rep.exact);
  Sampler rng(46);
  for (int k = 0; k < 200; ++k) {
    const Vec2 s = rng.inBox(a.box());
    EXPECT_LE((valueAt(snap, s) - Y.point(s, 0.5)).norm(), 1e-11);
  }
}

// Two non-rational sheets of different degrees and knots: made compatible (degree elevation,
// knot insertion), the snapshot is exact, on the base's parameters.
TEST(GeometryDeformingSurface, SnapshotOfMorphBetweenSheetsIsExact) {
  const Handle(Geom_BSplineSurface) s3 =
      makeRandomBSpline(47, 3, 2, {0, 0.4, 1}, {4, 1, 4}, {0, 0.5, 1}, {3, 1, 3}, false);
  const Handle(Geom_BSplineSurface) s2 =
      makeRandomBSpline(48, 2, 3, {0, 0.3, 0.7, 1}, {3, 1, 2, 3}, {0, 1}, {4, 4}, false);
  // The target on a box of its own (a part of its domain), mapped onto the base's.
  const Surface base(s3, ParamBox{0, 1, 0, 1});
  const Surface target(s2, ParamBox{0.1, 0.9, 0.2, 1});
  const DeformingSurface X(base, makeMorphField(base, target));
  for (double t : {0.3, 0.8}) {
    SnapshotReport rep;
    const Handle(Geom_BSplineSurface) snap = X.snapshot(t, 1e-9, &rep);
    EXPECT_TRUE(rep.exact);
    double u0, u1, v0, v1;
    snap->Bounds(u0, u1, v0, v1);
    EXPECT_NEAR(u0, 0, 1e-14);
    EXPECT_NEAR(u1, 1, 1e-14);
    EXPECT_NEAR(v0, 0, 1e-14);
    EXPECT_NEAR(v1, 1, 1e-14);
    Sampler rng(49);
    for (int k = 0; k < 300; ++k) {
      const Vec2 s = rng.inBox(base.box());
      EXPECT_LE((valueAt(snap, s) - X.point(s, t)).norm(), 1e-12) << "s = " << s.transpose();
    }
  }
}

// A morph with no exact form (a plane into a half cylinder: weights 1 against the circle's)
// asked for more than the fit reaches: the finest fit, reported as missing the tolerance (the
// seeding counts it) instead of NotConvergedError. Its error is measured here at random points.
TEST(GeometryDeformingSurface, SnapshotFitThatMissesTheToleranceIsTheFinestFit) {
  const Surface plane = Surface::fromFace(scenarios::makeSquarePlaneFace(2, 0));
  const Surface half = Surface::fromFace(makeCylinderFace(0.8, 2, M_PI));
  const DeformingSurface X(plane, makeMorphField(plane, half));
  SnapshotReport rep;
  Handle(Geom_BSplineSurface) snap;
  ASSERT_NO_THROW(snap = X.snapshot(0.5, 1e-13, &rep));
  EXPECT_FALSE(rep.exact);
  EXPECT_FALSE(rep.reached);
  EXPECT_GT(rep.error, 1e-13);
  EXPECT_LT(rep.error, 1e-9);
  Sampler rng(50);
  double worst = 0;
  for (int k = 0; k < 300; ++k) {
    const Vec2 s = rng.inBox(plane.box());
    worst = std::max(worst, (valueAt(snap, s) - X.point(s, 0.5)).norm());
  }
  EXPECT_LE(worst, 2 * rep.error);
  // Within reach, the same morph's fit is reported as reached.
  X.snapshot(0.5, 1e-6, &rep);
  EXPECT_FALSE(rep.exact);
  EXPECT_TRUE(rep.reached);
  EXPECT_LE(rep.error, 1e-6);
}

}  // namespace
}  // namespace tracer
