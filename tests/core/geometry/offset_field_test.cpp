// Tests of the offset fields U(s): static, translation, morph, normal offset, poles, and the
// transversality check.
#include <gtest/gtest.h>

#include <BRepBuilderAPI_Transform.hxx>
#include <BRepPrimAPI_MakeCylinder.hxx>
#include <TopoDS.hxx>
#include <gp_Ax1.hxx>
#include <gp_Ax2.hxx>
#include <gp_Trsf.hxx>

#include <functional>
#include <limits>

#include "geometry_test_support.h"
#include "scenarios.h"
#include "tracer/core/error.h"
#include "tracer/geometry/offset_field.h"

namespace tracer {
namespace {

using namespace geomtest;

const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

// Checks d1/d2 of a field against central differences of value() and d1().
void expectFieldDerivativesMatchFD(const OffsetField& f, const Vec2& s, double h, double tol1,
                                   double tol2) {
  SCOPED_TRACE(::testing::Message() << "s = " << s.transpose());
  auto U = [&](const Vec2& x) { return f.value(x); };
  auto Uu = [&](const Vec2& x) { return f.d1(x).du; };
  auto Uv = [&](const Vec2& x) { return f.d1(x).dv; };
  const FieldD1 a = f.d1(s);
  const FieldD2 b = f.d2(s);
  EXPECT_TRUE(closeRel(b.u, a.u, 1e-14, "d2.u vs d1.u"));
  EXPECT_TRUE(closeRel(b.du, a.du, 1e-13, "d2.du vs d1.du"));
  EXPECT_TRUE(closeRel(b.dv, a.dv, 1e-13, "d2.dv vs d1.dv"));
  EXPECT_TRUE(closeRel(a.du, centralDiff(U, s, 0, h), tol1, "du"));
  EXPECT_TRUE(closeRel(a.dv, centralDiff(U, s, 1, h), tol1, "dv"));
  EXPECT_TRUE(closeRel(b.duu, centralDiff(Uu, s, 0, h), tol2, "duu"));
  EXPECT_TRUE(closeRel(b.duv, centralDiff(Uu, s, 1, h), tol2, "duv (from du)"));
  EXPECT_TRUE(closeRel(b.duv, centralDiff(Uv, s, 0, h), tol2, "duv (from dv)"));
  EXPECT_TRUE(closeRel(b.dvv, centralDiff(Uv, s, 1, h), tol2, "dvv"));
}

// ---- Static and translation ----------------------------------------------------------------

TEST(GeometryOffsetField, StaticIsZero) {
  const OffsetFieldPtr f = makeStaticField();
  ASSERT_TRUE(f);
  EXPECT_EQ(f->kind(), FieldKind::Static);
  EXPECT_EQ(f->constant(), Vec3::Zero());
  EXPECT_FALSE(f->describe().empty());
  Sampler rng(1);
  for (int k = 0; k < 20; ++k) {
    const Vec2 s(rng.uniform(-10, 10), rng.uniform(-10, 10));
    const FieldD2 d = f->d2(s);
    EXPECT_EQ(f->value(s), Vec3::Zero());
    for (const Vec3& v : {d.u, d.du, d.dv, d.duu, d.duv, d.dvv}) EXPECT_EQ(v, Vec3::Zero());
  }
}

TEST(GeometryOffsetField, TranslationIsConstant) {
  const Vec3 v(0.25, -1.5, 3);
  const OffsetFieldPtr f = makeTranslationField(v);
  EXPECT_EQ(f->kind(), FieldKind::Translation);
  EXPECT_EQ(f->constant(), v);
  Sampler rng(2);
  for (int k = 0; k < 20; ++k) {
    const Vec2 s(rng.uniform(-10, 10), rng.uniform(-10, 10));
    const FieldD2 d = f->d2(s);
    const FieldD1 e = f->d1(s);
    EXPECT_EQ(f->value(s), v);
    EXPECT_EQ(d.u, v);
    EXPECT_EQ(e.u, v);
    for (const Vec3& w : {d.du, d.dv, d.duu, d.duv, d.dvv, e.du, e.dv}) EXPECT_EQ(w, Vec3::Zero());
  }
}

// The header rejects only a zero vector; a tiny non-zero one (whose squared norm underflows)
// is still a translation.
TEST(GeometryOffsetField, TinyNonZeroTranslationIsAccepted) {
  EXPECT_NO_THROW(makeTranslationField(Vec3(0, 0, 1e-300)));
  EXPECT_NO_THROW(makeTranslationField(Vec3(1e-170, 0, 0)));
}

TEST(GeometryOffsetField, TranslationRejectsZeroAndNonFinite) {
  EXPECT_THROW(makeTranslationField(Vec3::Zero()), InvalidInput);
  EXPECT_THROW(makeTranslationField(Vec3(kNaN, 0, 0)), InvalidInput);
  EXPECT_THROW(makeTranslationField(Vec3(1, kNaN, 1)), InvalidInput);
  EXPECT_THROW(makeTranslationField(Vec3(0, 0, kInf)), InvalidInput);
  EXPECT_THROW(makeTranslationField(Vec3(-kInf, 0, 0)), InvalidInput);
}

// ---- Morph ---------------------------------------------------------------------------------

// phi: the affine map of base's box onto target's box, computed here independently.
Vec2 affine(const ParamBox& from, const ParamBox& to, const Vec2& s) {
  return {to.u0 + (s.x() - from.u0) / from.extent(0) * to.extent(0),
          to.v0 + (s.y() - from.v0) / from.extent(1) * to.extent(1)};
}

TEST(GeometryOffsetField, MorphReachesTheTargetAtTimeOne) {
  const Surface base = Surface::fromFace(scenarios::makeSquarePlaneFace(2, 0));
  const Surface target = Surface::fromFace(makeCylinderFace(0.8, 2, M_PI));
  const OffsetFieldPtr f = makeMorphField(base, target);
  EXPECT_EQ(f->kind(), FieldKind::Morph);
  Sampler rng(3);
  for (int k = 0; k < 100; ++k) {
    const Vec2 s = rng.inBox(base.box());
    const Vec3 x = base.point(s), y = target.point(affine(base.box(), target.box(), s));
    EXPECT_TRUE(closeRel(x + f->value(s), y, 1e-12, "X(s,1)"));
    // On the exact half cylinder: x^2 + y^2 = 0.8^2, y >= 0, 0 <= z <= 2.
    const Vec3 q = x + f->value(s);
    EXPECT_NEAR(std::hypot(q.x(), q.y()), 0.8, 1e-10);
    EXPECT_GE(q.y(), -1e-10);
  }
  // The corners map to the corners.
  const ParamBox b = base.box(), t = target.box();
  EXPECT_TRUE(closeRel(base.point(Vec2(b.u0, b.v0)) + f->value(Vec2(b.u0, b.v0)),
                       target.point(Vec2(t.u0, t.v0)), 1e-12, "corner 00"));
  EXPECT_TRUE(closeRel(base.point(Vec2(b.u1, b.v1)) + f->value(Vec2(b.u1, b.v1)),
                       target.point(Vec2(t.u1, t.v1)), 1e-12, "corner 11"));
}

TEST(GeometryOffsetField, MorphDerivativesMatchFiniteDifferences) {
  const Surface base = Surface::fromFace(makeSphereFace());
  const Surface target = Surface::fromFace(
      scenarios::makeTorusFace(Vec3(0, 1, 0), Vec3(0, 0, 1), 2.0, 0.5));
  const OffsetFieldPtr f = makeMorphField(base, target);
  // Keep the differences off the base's patch boundaries and the pre-images of the target's.
  std::vector<double> ku = patchKnots(base, 0), kv = patchKnots(base, 1);
  for (double k : patchKnots(target, 0))
    ku.push_back(base.box().u0 + (k - target.box().u0) / target.box().extent(0) * base.box().extent(0));
  for (double k : patchKnots(target, 1))
    kv.push_back(base.box().v0 + (k - target.box().v0) / target.box().extent(1) * base.box().extent(1));
  Sampler rng(4);
  int checked = 0;
  while (checked < 40) {
    const Vec2 s = rng.inBox(base.box(), 0.01);
    if (near(ku, s.x(), 1e-3) || near(kv, s.y(), 1e-3)) continue;
    expectFieldDerivativesMatchFD(*f, s, 1e-5, 1e-6, 1e-5);
    ++checked;
  }
}

TEST(GeometryOffsetField, MorphBetweenPeriodicSurfacesWraps) {
  const Surface base = Surface::fromFace(makeCylinderFace(0.8, 2));
  const TopoDS_Face bigger = faceOfType<Geom_CylindricalSurface>(
      BRepPrimAPI_MakeCylinder(gp_Ax2(gp_Pnt(1, 0, -1), gp_Dir(0, 0, 1)), 1.5, 3).Shape());
  const Surface target = Surface::fromFace(bigger);
  ASSERT_TRUE(base.periodic(0));
  ASSERT_TRUE(target.periodic(0));
  const OffsetFieldPtr f = makeMorphField(base, target);
  Sampler rng(5);
  for (int k = 0; k < 50; ++k) {
    const Vec2 s = rng.inBox(base.box());
    const Vec3 y = base.point(s) + f->value(s);
    EXPECT_NEAR(std::hypot(y.x() - 1, y.y()), 1.5, 1e-10);
    EXPECT_TRUE(closeRel(y, target.point(affine(base.box(), target.box(), s)), 1e-12, "X(s,1)"));
    for (int m : {-1, 1, 2}) {
      const Vec2 t = s + Vec2(m * base.period(0), 0);
      const FieldD2 a = f->d2(s), b = f->d2(t);
      EXPECT_TRUE(closeRel(b.u, a.u, 1e-12, "U periodic"));
      EXPECT_TRUE(closeRel(b.du, a.du, 1e-10, "U_u periodic"));
      EXPECT_TRUE(closeRel(b.duu, a.duu, 1e-9, "U_uu periodic"));
    }
  }
}

TEST(GeometryOffsetField, MorphOpenBaseOntoPeriodicTargetIsAllowed) {
  const Surface base = Surface::fromFace(makeCylinderFace(0.8, 2, M_PI));
  const Surface target = Surface::fromFace(makeCylinderFace(1.2, 2));
  OffsetFieldPtr f;
  ASSERT_NO_THROW(f = makeMorphField(base, target));
  const Vec2 s(0.3, 0.4);
  EXPECT_NEAR(std::hypot((base.point(s) + f->value(s)).x(), (base.point(s) + f->value(s)).y()), 1.2,
              1e-10);
}

TEST(GeometryOffsetField, MorphPeriodicBaseOntoOpenTargetIsRejected) {
  const Surface torus = Surface::fromFace(scenarios::makeTorusFace(Vec3::Zero(), Vec3(0, 0, 1), 2, 0.5));
  const Surface plane = Surface::fromFace(scenarios::makeSquarePlaneFace(2, 0));
  const Surface cylinder = Surface::fromFace(makeCylinderFace(0.8, 2));       // u periodic
  const Surface half = Surface::fromFace(makeCylinderFace(0.8, 2, M_PI));     // open
  for (const auto& [b, t] : {std::pair<const Surface*, const Surface*>{&torus, &plane},
                             {&cylinder, &half},
                             {&torus, &cylinder}}) {  // torus v periodic, cylinder v open
    try {
      makeMorphField(*b, *t);
      ADD_FAILURE() << "no exception";
    } catch (const InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find("periodic"), std::string::npos) << e.what();
    }
  }
}

// ---- Normal offset -------------------------------------------------------------------------

TEST(GeometryOffsetField, NormalOffsetOnSphere) {
  const SphereSpec sp;
  const Surface sphere = Surface::fromFace(makeSphereFace(sp));
  constexpr double tol = 1e-7;
  for (double d : {0.25, -0.4}) {
    SCOPED_TRACE(::testing::Message() << "d = " << d);
    const OffsetFieldPtr f = makeNormalOffsetField(sphere, d, tol);
    EXPECT_EQ(f->kind(), FieldKind::NormalOffset);
    Sampler rng(6);
    for (int k = 0; k < 300; ++k) {
      const Vec2 s = rng.inBox(sphere.box());
      const Vec3 U = f->value(s);
      const Vec3 n = (sphere.point(s) - sp.centre) / sp.R;  // exact outward normal
      EXPECT_NEAR(U.norm(), std::abs(d), tol);
      EXPECT_LE((U - d * n).norm(), tol) << "s = " << s.transpose();
    }
    // At the poles too, where the base's normal vanishes.
    for (double v : {sphere.box().v0, sphere.box().v1}) {
      const Vec2 s(sphere.box().u0 + 0.3, v);
      const Vec3 n = (sphere.point(s) - sp.centre) / sp.R;
      EXPECT_LE((f->value(s) - d * n).norm(), tol);
    }
  }
}

TEST(GeometryOffsetField, NormalOffsetDerivativesOnSphere) {
  const SphereSpec sp;
  const Surface sphere = Surface::fromFace(makeSphereFace(sp));
  const double d = 0.25;
  const OffsetFieldPtr f = makeNormalOffsetField(sphere, d, 1e-7);
  Sampler rng(7);
  for (int k = 0; k < 30; ++k) {
    const Vec2 s = rng.inBox(sphere.box(), 0.05);
    // The fit's own derivatives against differences of its values.
    expectFieldDerivativesMatchFD(*f, s, 1e-5, 1e-6, 1e-4);
    // And, loosely, against the exact field d (x - c)/R: U_u = d x_u / R.
    const SurfaceD1 x = sphere.d1(s);
    const FieldD1 u = f->d1(s);
    EXPECT_TRUE(closeRel(u.du, d * x.du / sp.R, 1e-3, "U_u vs exact"));
    EXPECT_TRUE(closeRel(u.dv, d * x.dv / sp.R, 1e-3, "U_v vs exact"));
  }
}

TEST(GeometryOffsetField, NormalOffsetOnPlaneIsConstant) {
  const Surface plane = Surface::fromFace(scenarios::makeSquarePlaneFace(2, 0.5));
  const OffsetFieldPtr f = makeNormalOffsetField(plane, 0.3, 1e-9);
  Sampler rng(8);
  for (int k = 0; k < 100; ++k) {
    const Vec2 s = rng.inBox(plane.box());
    const FieldD2 d = f->d2(s);
    EXPECT_TRUE(closeRel(d.u, Vec3(0, 0, 0.3), 1e-9, "U"));
    for (const Vec3& w : {d.du, d.dv, d.duu, d.duv, d.dvv}) EXPECT_LT(w.norm(), 1e-9);
  }
}

// A cone with its apex on the face: the normal is undefined at the apex itself, but the field
// d n(s) has a limit along each generatrix (parameter line u = const), which NormEstim gives.
TEST(GeometryOffsetField, NormalOffsetOnConeWithApex) {
  const TopoDS_Face face = makeConeFace(1, 0, 2);  // apex at (0, 0, 2)
  ASSERT_FALSE(face.IsNull());
  const Surface cone = Surface::fromFace(face);
  constexpr double d = 0.2, tol = 1e-6;
  OffsetFieldPtr f;
  ASSERT_NO_THROW(f = makeNormalOffsetField(cone, d, tol));
  // Which end of v is the apex.
  const double apexV =
      (cone.point(Vec2(0.1, cone.box().v1)) - Vec3(0, 0, 2)).norm() < 1e-9 ? cone.box().v1 : cone.box().v0;
  ASSERT_LT((cone.point(Vec2(0.7, apexV)) - Vec3(0, 0, 2)).norm(), 1e-9);
  Sampler rng(12);
  for (int k = 0; k < 100; ++k) {
    const Vec2 s = rng.inBox(cone.box(), 0.01);
    // Exact unit normal of rho = 1 - z/2: +-(cos th, sin th, 1/2)/|.|, sign taken from x_u x x_v.
    const Vec3 p = cone.point(s);
    const double th = std::atan2(p.y(), p.x());
    Vec3 n = Vec3(std::cos(th), std::sin(th), 0.5).normalized();
    if (n.dot(cone.d1(s).normal()) < 0) n = -n;
    EXPECT_LE((f->value(s) - d * n).norm(), tol) << "s = " << s.transpose();
    // At the apex, the limit along the generatrix through s.
    const Vec2 a(s.x(), apexV);
    EXPECT_LE((f->value(a) - d * n).norm(), tol) << "apex, u = " << s.x();
  }
}

// Spheres, cylinders (here turned and moved off the origin) and planes: the unit normal is
// affine in the point, and the normal offset is that function, exact (to rounding) at any
// fitting tolerance, with the base's derivatives: U = d (x - c) / R on a sphere,
// d (I - a a^T)(x - c) / r on a cylinder. A cone's normal is not affine: fitted.
TEST(GeometryOffsetField, NormalOffsetOfSphereCylinderAndPlaneIsExact) {
  const SphereSpec sp;
  gp_Trsf turn;
  turn.SetRotation(gp_Ax1(gp_Pnt(0, 0, 0), gp_Dir(1, 1, 0)), 0.7);
  gp_Trsf move;
  move.SetTranslation(gp_Vec(0.4, -1.1, 2.0));
  const gp_Trsf place = move * turn;
  const TopoDS_Face cylFace = TopoDS::Face(BRepBuilderAPI_Transform(makeCylinderFace(0.8, 2.0), place, true).Shape());
  const Vec3 axis = toVec(gp_Vec(gp_Dir(0, 0, 1).Transformed(place)));
  const Vec3 origin = toVec(gp_Pnt(0, 0, 0).Transformed(place));
  const Eigen::Matrix3d project = Eigen::Matrix3d::Identity() - axis * axis.transpose();
  const Surface sphere = Surface::fromFace(makeSphereFace(sp));
  const Surface cylinder = Surface::fromFace(cylFace);
  const Surface plane = Surface::fromFace(scenarios::makeSquarePlaneFace(2, 0.5));
  struct Case {
    const Surface* base;
    std::function<Vec3(const Vec3&)> n;  // the exact unit normal at a point, up to sign
    Eigen::Matrix3d dn;                  // its derivative in the point
  };
  const Case cases[] = {{&sphere, [&](const Vec3& x) { return Vec3((x - sp.centre) / sp.R); },
                         Eigen::Matrix3d::Identity() / sp.R},
                        {&cylinder, [&](const Vec3& x) { return Vec3(project * (x - origin) / 0.8); }, project / 0.8},
                        {&plane, [](const Vec3&) { return Vec3(0, 0, 1); }, Eigen::Matrix3d::Zero()}};
  for (const Case& c : cases) {
    for (double d : {0.3, -0.45}) {
      SCOPED_TRACE(::testing::Message() << "case " << (&c - cases) << ", d = " << d);
      const OffsetFieldPtr f = makeNormalOffsetField(*c.base, d, 1e-3);
      Eigen::Matrix3d A;
      Vec3 b;
      EXPECT_TRUE(f->affineInPoint(A, b));
      EXPECT_EQ(f->bezierPatches(), nullptr);
      Sampler rng(21);
      for (int k = 0; k < 200; ++k) {
        const Vec2 s = rng.inBox(c.base->box());
        const SurfaceD2 x = c.base->d2(s);
        const double sign = c.n(x.p).dot(x.normal()) < 0 ? -1 : 1;  // the B-spline form's side
        const FieldD2 u = f->d2(s);
        EXPECT_LE((u.u - sign * d * c.n(x.p)).norm(), 1e-12) << "s = " << s.transpose();
        EXPECT_LE((u.du - sign * d * c.dn * x.du).norm(), 1e-12 * (1 + x.du.norm()));
        EXPECT_LE((u.dv - sign * d * c.dn * x.dv).norm(), 1e-12 * (1 + x.dv.norm()));
        EXPECT_LE((u.duv - sign * d * c.dn * x.duv).norm(), 1e-12 * (1 + x.duv.norm()));
      }
    }
  }
  const Surface cone = Surface::fromFace(makeConeFace(1, 0.4, 2));
  Eigen::Matrix3d A;
  Vec3 b;
  EXPECT_FALSE(makeNormalOffsetField(cone, 0.2, 1e-6)->affineInPoint(A, b));
}

TEST(GeometryOffsetField, NormalOffsetRejectsBadArguments) {
  const Surface plane = Surface::fromFace(scenarios::makeSquarePlaneFace(2, 0));
  EXPECT_THROW(makeNormalOffsetField(plane, 0, 1e-7), InvalidInput);
  EXPECT_THROW(makeNormalOffsetField(plane, kNaN, 1e-7), InvalidInput);
  EXPECT_THROW(makeNormalOffsetField(plane, kInf, 1e-7), InvalidInput);
  EXPECT_THROW(makeNormalOffsetField(plane, 1, 0), InvalidInput);
  EXPECT_THROW(makeNormalOffsetField(plane, 1, -1e-7), InvalidInput);
  EXPECT_THROW(makeNormalOffsetField(plane, 1, kNaN), InvalidInput);
}

// A smooth, nearly flat bicubic sheet with many knot spans in u (150, as in imported B-spline
// faces): its normal offset is as easy to fit as on a few spans.
TEST(GeometryOffsetField, NormalOffsetOnFinelyKnottedBase) {
  const int spans = 150;
  std::vector<double> knots;
  std::vector<int> mults;
  for (int i = 0; i <= spans; ++i) {
    knots.push_back(static_cast<double>(i) / spans);
    mults.push_back(i == 0 || i == spans ? 4 : 1);
  }
  const int nu = spans + 3, nv = 4;
  TColgp_Array2OfPnt poles(1, nu, 1, nv);
  for (int i = 1; i <= nu; ++i)
    for (int j = 1; j <= nv; ++j)
      poles(i, j) = gp_Pnt(static_cast<double>(i) / nu, (j - 1) / 3.0, 0.05 * std::sin(4.0 * i / nu));
  TColStd_Array1OfReal uk(1, spans + 1), vk(1, 2);
  TColStd_Array1OfInteger um(1, spans + 1), vm(1, 2);
  for (int i = 0; i <= spans; ++i) uk(i + 1) = knots[i], um(i + 1) = mults[i];
  vk(1) = 0, vk(2) = 1, vm(1) = vm(2) = 4;
  Handle(Geom_BSplineSurface) bs = new Geom_BSplineSurface(poles, uk, vk, um, vm, 3, 3);
  const Surface base = Surface::fromFace(makeFace(bs));
  OffsetFieldPtr f;
  ASSERT_NO_THROW(f = makeNormalOffsetField(base, 0.1, 1e-6));
  Sampler rng(13);
  for (int k = 0; k < 100; ++k) {
    const Vec2 s = rng.inBox(base.box());
    EXPECT_LE((f->value(s) - 0.1 * base.d1(s).normal().normalized()).norm(), 1e-6);
  }
}

// ---- Poles ---------------------------------------------------------------------------------

std::vector<std::vector<Vec3>> polesOf(const Handle(Geom_BSplineSurface)& s) {
  std::vector<std::vector<Vec3>> p(s->NbUPoles(), std::vector<Vec3>(s->NbVPoles()));
  for (int i = 0; i < s->NbUPoles(); ++i)
    for (int j = 0; j < s->NbVPoles(); ++j) p[i][j] = toVec(s->Pole(i + 1, j + 1));
  return p;
}

TEST(GeometryOffsetField, PolesOfTheBaseReproduceTheBase) {
  const Handle(Geom_BSplineSurface) bs = makeRandomBSpline(
      21, 3, 2, {0, 0.3, 0.55, 1}, {4, 1, 2, 4}, {0, 0.5, 2}, {3, 1, 3}, false);
  const Surface base = Surface::fromFace(makeFace(bs));
  const OffsetFieldPtr f = makePoleField(base, polesOf(base.bspline()));
  EXPECT_EQ(f->kind(), FieldKind::Poles);
  Sampler rng(9);
  for (int k = 0; k < 200; ++k) {
    const Vec2 s = rng.inBox(base.box());
    const SurfaceD2 x = base.d2(s);
    const FieldD2 u = f->d2(s);
    EXPECT_TRUE(closeRel(u.u, x.p, 1e-12, "U = x"));
    EXPECT_TRUE(closeRel(u.du, x.du, 1e-11, "U_u = x_u"));
    EXPECT_TRUE(closeRel(u.dv, x.dv, 1e-11, "U_v = x_v"));
    EXPECT_TRUE(closeRel(u.duu, x.duu, 1e-10, "U_uu = x_uu"));
    EXPECT_TRUE(closeRel(u.duv, x.duv, 1e-10, "U_uv = x_uv"));
    EXPECT_TRUE(closeRel(u.dvv, x.dvv, 1e-10, "U_vv = x_vv"));
  }
}

TEST(GeometryOffsetField, PolesOfPeriodicBaseReproduceTheBase) {
  const Handle(Geom_BSplineSurface) bs = makeRandomBSpline(
      22, 3, 3, {0, 1, 2, 3, 4, 5, 6}, {1, 1, 1, 1, 1, 1, 1}, {0, 1, 2}, {4, 1, 4}, false, true);
  const Surface base = Surface::fromFace(makeFace(bs));
  ASSERT_TRUE(base.periodic(0));
  const auto poles = polesOf(base.bspline());
  ASSERT_EQ(static_cast<int>(poles.size()), 6);  // each periodic pole once
  const OffsetFieldPtr f = makePoleField(base, poles);
  Sampler rng(10);
  for (int k = 0; k < 100; ++k) {
    const Vec2 s = rng.inBox(base.box());
    EXPECT_TRUE(closeRel(f->value(s), base.point(s), 1e-12, "U = x"));
    EXPECT_TRUE(closeRel(f->d1(s).du, base.d1(s).du, 1e-11, "U_u = x_u"));
  }
  // The field is as smooth across the seam as the base.
  for (double v : {0.2, 1.7}) {
    EXPECT_TRUE(closeRel(f->value(Vec2(base.box().u1, v)), f->value(Vec2(base.box().u0, v)), 1e-12,
                         "seam"));
    EXPECT_TRUE(closeRel(f->d1(Vec2(base.box().u1, v)).du, f->d1(Vec2(base.box().u0, v)).du, 1e-10,
                         "seam du"));
  }
}

TEST(GeometryOffsetField, ConstantPolesOnRationalBaseGiveAConstantField) {
  // The field is non-rational: equal poles give that vector everywhere (partition of unity),
  // also on a rational, doubly periodic base.
  const Surface torus = Surface::fromFace(scenarios::makeTorusFace(Vec3::Zero(), Vec3(0, 0, 1), 2, 0.5));
  const Handle(Geom_BSplineSurface)& s = torus.bspline();
  const Vec3 v(0.1, -0.7, 2);
  const OffsetFieldPtr f = makePoleField(
      torus, std::vector<std::vector<Vec3>>(s->NbUPoles(), std::vector<Vec3>(s->NbVPoles(), v)));
  Sampler rng(11);
  for (int k = 0; k < 100; ++k) {
    const FieldD2 d = f->d2(rng.inBox(torus.box()));
    EXPECT_TRUE(closeRel(d.u, v, 1e-13, "U"));
    for (const Vec3& w : {d.du, d.dv, d.duu, d.duv, d.dvv}) EXPECT_LT(w.norm(), 1e-11);
  }
}

TEST(GeometryOffsetField, PolesRejectWrongCountsAndNaN) {
  const Handle(Geom_BSplineSurface) bs =
      makeRandomBSpline(23, 3, 2, {0, 0.5, 1}, {4, 1, 4}, {0, 1}, {3, 3}, false);
  const Surface base = Surface::fromFace(makeFace(bs));
  const auto good = polesOf(base.bspline());
  ASSERT_NO_THROW(makePoleField(base, good));
  auto fewerRows = good;
  fewerRows.pop_back();
  EXPECT_THROW(makePoleField(base, fewerRows), InvalidInput);
  auto moreRows = good;
  moreRows.push_back(good.back());
  EXPECT_THROW(makePoleField(base, moreRows), InvalidInput);
  auto shortRow = good;
  shortRow[1].pop_back();
  EXPECT_THROW(makePoleField(base, shortRow), InvalidInput);
  auto longRow = good;
  longRow.back().push_back(Vec3::Zero());
  EXPECT_THROW(makePoleField(base, longRow), InvalidInput);
  EXPECT_THROW(makePoleField(base, {}), InvalidInput);
  auto nan = good;
  nan[2][1].y() = kNaN;
  EXPECT_THROW(makePoleField(base, nan), InvalidInput);
  auto inf = good;
  inf[0][0].x() = kInf;
  EXPECT_THROW(makePoleField(base, inf), InvalidInput);
}

// ---- Transversality ------------------------------------------------------------------------

TEST(GeometryOffsetField, CheckTransversal) {
  const Surface plane = Surface::fromFace(scenarios::makeSquarePlaneFace(2, 0));
  // Sliding in its own plane: rejected.
  EXPECT_THROW(checkTransversal(plane, *makeTranslationField(Vec3(1, 0, 0))), DegenerateGeometry);
  EXPECT_THROW(checkTransversal(plane, *makeTranslationField(Vec3(0.3, -2, 0))), DegenerateGeometry);
  // Along the normal or obliquely: fine.
  EXPECT_NO_THROW(checkTransversal(plane, *makeTranslationField(Vec3(0, 0, 1))));
  EXPECT_NO_THROW(checkTransversal(plane, *makeTranslationField(Vec3(1, 1, 0.01))));
  EXPECT_NO_THROW(checkTransversal(plane, *makeStaticField()));
  EXPECT_NO_THROW(checkTransversal(plane, *makeNormalOffsetField(plane, 0.5, 1e-7)));
  // A sphere moved in any direction moves (its normal takes every direction).
  const Surface sphere = Surface::fromFace(makeSphereFace());
  for (const Vec3& v : {Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1), Vec3(-0.3, 0.2, 0.9)})
    EXPECT_NO_THROW(checkTransversal(sphere, *makeTranslationField(v)));
  // A cylinder slid along its axis does not move.
  const Surface cylinder = Surface::fromFace(makeCylinderFace(0.8, 2));
  EXPECT_THROW(checkTransversal(cylinder, *makeTranslationField(Vec3(0, 0, 2))), DegenerateGeometry);
  EXPECT_NO_THROW(checkTransversal(cylinder, *makeTranslationField(Vec3(0, 1, 0))));
  // A field that is zero everywhere (zero poles) is rejected too.
  const auto& bs = plane.bspline();
  const OffsetFieldPtr zero = makePoleField(
      plane, std::vector<std::vector<Vec3>>(bs->NbUPoles(), std::vector<Vec3>(bs->NbVPoles(), Vec3::Zero())));
  EXPECT_THROW(checkTransversal(plane, *zero), DegenerateGeometry);
  // Tangent poles (in-plane vectors, varying) are rejected; a normal component is accepted.
  std::vector<std::vector<Vec3>> tangent(bs->NbUPoles(), std::vector<Vec3>(bs->NbVPoles()));
  for (int i = 0; i < bs->NbUPoles(); ++i)
    for (int j = 0; j < bs->NbVPoles(); ++j) tangent[i][j] = Vec3(i + 1, 2 * j - 1, 0);
  EXPECT_THROW(checkTransversal(plane, *makePoleField(plane, tangent)), DegenerateGeometry);
  tangent[0][0].z() = 0.1;
  EXPECT_NO_THROW(checkTransversal(plane, *makePoleField(plane, tangent)));
}

}  // namespace
}  // namespace tracer
