// Tests of tracer::Surface: conversion of analytic and B-spline faces, evaluation against the
// exact analytic surfaces and finite differences, periodicity, wrap/delta/contains, locations,
// and BREP string input.
#include <gtest/gtest.h>

#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepBuilderAPI_Transform.hxx>
#include <BRepPrimAPI_MakeBox.hxx>
#include <BRepTools.hxx>
#include <GeomConvert.hxx>
#include <Geom_RectangularTrimmedSurface.hxx>
#include <Geom_BSplineSurface.hxx>
#include <Geom_CylindricalSurface.hxx>
#include <Geom_SphericalSurface.hxx>
#include <Geom_SurfaceOfLinearExtrusion.hxx>
#include <Geom_SurfaceOfRevolution.hxx>
#include <Geom_ToroidalSurface.hxx>
#include <gp_Pln.hxx>
#include <gp_Trsf.hxx>

#include <sstream>

#include "geometry_test_support.h"
#include "scenarios.h"
#include "tracer/core/error.h"
#include "tracer/geometry/surface.h"

namespace tracer {
namespace {

using namespace geomtest;

// A face with its exact implicit equation.
struct AnalyticCase {
  std::string name;
  TopoDS_Face face;
  // Signed residual, zero exactly on the surface, with a gradient of norm ~1 near it.
  std::function<double(const Vec3&)> residual;
  bool periodicU, periodicV;
};

const SphereSpec kSphere{};
const Vec3 kTorusCentre(0.5, 0.2, -0.3);
const Vec3 kTorusAxis = Vec3(0.2, -0.3, 1).normalized();
constexpr double kTorusR = 2.0, kTorusr = 0.7;

double torusResidual(const Vec3& p) {
  const Vec3 q = p - kTorusCentre;
  const double h = q.dot(kTorusAxis);
  const double rho = (q - h * kTorusAxis).norm();
  return std::hypot(rho - kTorusR, h) - kTorusr;
}

std::vector<AnalyticCase> analyticCases() {
  std::vector<AnalyticCase> c;
  c.push_back({"plane", scenarios::makeSquarePlaneFace(2, 1.5),
               [](const Vec3& p) { return p.z() - 1.5; }, false, false});
  c.push_back({"sphere", makeSphereFace(kSphere),
               [](const Vec3& p) { return (p - kSphere.centre).norm() - kSphere.R; }, true, false});
  c.push_back({"cylinder", makeCylinderFace(0.8, 2),
               [](const Vec3& p) { return std::hypot(p.x(), p.y()) - 0.8; }, true, false});
  c.push_back({"half cylinder", makeCylinderFace(0.8, 2, M_PI),
               [](const Vec3& p) { return std::hypot(p.x(), p.y()) - 0.8; }, false, false});
  c.push_back({"cone", makeConeFace(1, 0.5, 2),
               [](const Vec3& p) { return std::hypot(p.x(), p.y()) - (1 - 0.25 * p.z()); }, true,
               false});
  c.push_back({"torus", scenarios::makeTorusFace(kTorusCentre, kTorusAxis, kTorusR, kTorusr),
               torusResidual, true, true});
  c.push_back({"revolution", makeRevolutionFace(),
               [](const Vec3& p) { return std::hypot(p.x(), p.y()) - revolutionRho(p.z()); }, true,
               false});
  c.push_back({"prism", makePrismFace(), prismResidual, false, false});
  // A clamped B-spline whose first and last pole rows coincide (closed, with a seam edge):
  // periodic, it wraps there.
  c.push_back({"rational B-spline", makeFace(makeNurbsRevolution()),
               [](const Vec3& p) { return std::hypot(p.x(), p.y()) - nurbsRho(p.z()); }, true,
               false});
  return c;
}

Vec3 gradient(const std::function<double(const Vec3&)>& f, const Vec3& p) {
  constexpr double h = 1e-6;
  Vec3 g;
  for (int k = 0; k < 3; ++k) {
    Vec3 e = Vec3::Zero();
    e[k] = h;
    g[k] = (f(p + e) - f(p - e)) / (2 * h);
  }
  return g;
}

TEST(GeometrySurface, AnalyticFacesHaveExpectedSurfaceTypes) {
  // Guards the premise of the other tests: each builder gives the analytic surface kind named.
  auto kind = [](const TopoDS_Face& f) {
    TopLoc_Location loc;
    return BRep_Tool::Surface(f, loc);
  };
  ASSERT_FALSE(makeSphereFace().IsNull());
  EXPECT_TRUE(kind(makeSphereFace())->IsKind(STANDARD_TYPE(Geom_SphericalSurface)));
  EXPECT_TRUE(kind(makeCylinderFace(0.8, 2))->IsKind(STANDARD_TYPE(Geom_CylindricalSurface)));
  EXPECT_TRUE(kind(makeConeFace(1, 0.5, 2))->IsKind(STANDARD_TYPE(Geom_ConicalSurface)));
  EXPECT_TRUE(kind(scenarios::makeTorusFace(kTorusCentre, kTorusAxis, kTorusR, kTorusr))
                  ->IsKind(STANDARD_TYPE(Geom_ToroidalSurface)));
  EXPECT_TRUE(kind(makeRevolutionFace())->IsKind(STANDARD_TYPE(Geom_SurfaceOfRevolution)));
  EXPECT_TRUE(kind(makePrismFace())->IsKind(STANDARD_TYPE(Geom_SurfaceOfLinearExtrusion)));
}

TEST(GeometrySurface, FromFacePointsLieOnTheExactSurface) {
  Sampler rng(11);
  for (const AnalyticCase& c : analyticCases()) {
    SCOPED_TRACE(c.name);
    ASSERT_FALSE(c.face.IsNull());
    const Surface s = Surface::fromFace(c.face);
    for (int k = 0; k < 200; ++k) {
      const Vec3 p = s.point(rng.inBox(s.box()));
      ASSERT_LE(std::abs(c.residual(p)), 1e-10 * std::max(1.0, p.norm())) << p.transpose();
    }
    // The box corners too (sphere poles, seams, ends of the profile).
    for (double u : {s.box().u0, s.box().u1})
      for (double v : {s.box().v0, s.box().v1}) {
        const Vec3 p = s.point(Vec2(u, v));
        EXPECT_LE(std::abs(c.residual(p)), 1e-10 * std::max(1.0, p.norm())) << p.transpose();
      }
  }
}

TEST(GeometrySurface, FromFaceKeepsTheFaceBoxAndCorners) {
  for (const AnalyticCase& c : analyticCases()) {
    SCOPED_TRACE(c.name);
    const Surface s = Surface::fromFace(c.face);
    double u0, u1, v0, v1;
    BRepTools::UVBounds(c.face, u0, u1, v0, v1);
    EXPECT_NEAR(s.box().u0, u0, 1e-12);
    EXPECT_NEAR(s.box().u1, u1, 1e-12);
    EXPECT_NEAR(s.box().v0, v0, 1e-12);
    EXPECT_NEAR(s.box().v1, v1, 1e-12);
    // The conversion keeps the end parameters: the corners are the original surface's corners.
    const Handle(Geom_Surface) original = BRep_Tool::Surface(c.face);
    for (double u : {u0, u1})
      for (double v : {v0, v1})
        EXPECT_TRUE(closeRel(s.point(Vec2(u, v)), toVec(original->Value(u, v)), 1e-10, "corner"));
  }
}

// The converted surface covers the same region as the face (brute force both ways: every
// point of one is within a grid step of the other's sample grid).
TEST(GeometrySurface, FromFaceCoversTheFaceRegion) {
  constexpr int n = 80;
  Sampler rng(12);
  for (const AnalyticCase& c : analyticCases()) {
    SCOPED_TRACE(c.name);
    const Surface s = Surface::fromFace(c.face);
    const Handle(Geom_Surface) original = BRep_Tool::Surface(c.face);
    const ParamBox b = s.box();
    std::vector<Vec3> gridNew, gridOld;
    double stepNew = 0, stepOld = 0;
    for (int i = 0; i <= n; ++i) {
      for (int j = 0; j <= n; ++j) {
        const Vec2 st(b.u0 + b.extent(0) * i / n, b.v0 + b.extent(1) * j / n);
        gridNew.push_back(s.point(st));
        gridOld.push_back(toVec(original->Value(st.x(), st.y())));
        if (i > 0) {
          const size_t k = gridNew.size() - 1, left = k - (n + 1);
          stepNew = std::max(stepNew, (gridNew[k] - gridNew[left]).norm());
          stepOld = std::max(stepOld, (gridOld[k] - gridOld[left]).norm());
        }
        if (j > 0) {
          const size_t k = gridNew.size() - 1;
          stepNew = std::max(stepNew, (gridNew[k] - gridNew[k - 1]).norm());
          stepOld = std::max(stepOld, (gridOld[k] - gridOld[k - 1]).norm());
        }
      }
    }
    auto nearest = [](const std::vector<Vec3>& grid, const Vec3& p) {
      double d = 1e300;
      for (const Vec3& q : grid) d = std::min(d, (q - p).norm());
      return d;
    };
    for (int k = 0; k < 30; ++k) {
      const Vec2 st = rng.inBox(b);
      EXPECT_LE(nearest(gridNew, toVec(original->Value(st.x(), st.y()))), stepNew);
      EXPECT_LE(nearest(gridOld, s.point(st)), stepOld);
    }
  }
}

// A closed but not periodic B-spline (as lofts of closed sections and sweeps of circles are)
// wraps where its face has a seam edge, and keeps its points; without a seam (half the tube)
// it does not.
TEST(GeometrySurface, ClosedBSplineWithASeamWraps) {
  Handle(Geom_CylindricalSurface) cyl = new Geom_CylindricalSurface(gp_Ax3(gp::XOY()), 1.5);
  Handle(Geom_BSplineSurface) tube = GeomConvert::SurfaceToBSplineSurface(
      new Geom_RectangularTrimmedSurface(cyl, 0.0, 2 * M_PI, 0.0, 2.0));
  if (tube->IsUPeriodic()) tube->SetUNotPeriodic();
  ASSERT_TRUE(tube->IsUClosed());
  ASSERT_FALSE(tube->IsUPeriodic());
  double u0, u1, v0, v1;
  tube->Bounds(u0, u1, v0, v1);
  const Surface whole = Surface::fromFace(BRepBuilderAPI_MakeFace(tube, u0, u1, v0, v1, 1e-7).Face());
  EXPECT_TRUE(whole.periodic(0));
  EXPECT_FALSE(whole.periodic(1));
  for (int k = 0; k <= 8; ++k) {
    const double u = u0 + (u1 - u0) * k / 8, v = v0 + (v1 - v0) * 0.3;
    const gp_Pnt p = tube->Value(u, v);
    EXPECT_LE((whole.point(Vec2(u, v)) - Vec3(p.X(), p.Y(), p.Z())).norm(), 1e-12);
  }
  // Across the seam the parameters wrap onto the start.
  EXPECT_LE((whole.point(whole.wrap(Vec2(u1 + 0.1, v0))) - whole.point(Vec2(u0 + 0.1, v0))).norm(), 1e-12);
  const double half = 0.5 * (u0 + u1);
  const Surface part = Surface::fromFace(BRepBuilderAPI_MakeFace(tube, u0, half, v0, v1, 1e-7).Face());
  EXPECT_FALSE(part.periodic(0));
}

TEST(GeometrySurface, FromFacePeriodicFlags) {
  for (const AnalyticCase& c : analyticCases()) {
    SCOPED_TRACE(c.name);
    const Surface s = Surface::fromFace(c.face);
    EXPECT_EQ(s.periodic(0), c.periodicU);
    EXPECT_EQ(s.periodic(1), c.periodicV);
    // The period is the face's u range: 2 pi on analytic faces, 1 on the NURBS revolution.
    if (c.periodicU) {
      // The analytic faces' angle; the B-spline's own knot range.
      EXPECT_NEAR(s.period(0), c.name == "rational B-spline" ? 1.0 : 2 * M_PI, 1e-12);
    }
    if (c.periodicV) {
      EXPECT_NEAR(s.period(1), 2 * M_PI, 1e-12);
    }
  }
}

TEST(GeometrySurface, FirstDerivativesMatchFiniteDifferences) {
  Sampler rng(13);
  for (const AnalyticCase& c : analyticCases()) {
    SCOPED_TRACE(c.name);
    const Surface s = Surface::fromFace(c.face);
    const double h[2] = {1e-5 * s.box().extent(0), 1e-5 * s.box().extent(1)};
    auto P = [&](const Vec2& x) { return s.point(x); };
    for (int k = 0; k < 40; ++k) {
      const Vec2 x = rng.awayFromKnots(s, 10 * std::max(h[0], h[1]), 0.001);
      const SurfaceD1 d = s.d1(x);
      EXPECT_TRUE(closeRel(d.p, s.point(x), 1e-14, "d1 position"));
      EXPECT_TRUE(closeRel(d.du, centralDiff(P, x, 0, h[0]), 1e-6, "du"));
      EXPECT_TRUE(closeRel(d.dv, centralDiff(P, x, 1, h[1]), 1e-6, "dv"));
      const SurfaceD2 e = s.d2(x);
      EXPECT_TRUE(closeRel(e.p, d.p, 1e-14, "d2 position"));
      EXPECT_TRUE(closeRel(e.du, d.du, 1e-13, "d2 du"));
      EXPECT_TRUE(closeRel(e.dv, d.dv, 1e-13, "d2 dv"));
    }
  }
}

TEST(GeometrySurface, SecondDerivativesMatchFiniteDifferences) {
  Sampler rng(14);
  for (const AnalyticCase& c : analyticCases()) {
    SCOPED_TRACE(c.name);
    const Surface s = Surface::fromFace(c.face);
    // Differences of d1 (fine step) and of point() (coarser step, roundoff ~ eps/h^2).
    const double h[2] = {1e-5 * s.box().extent(0), 1e-5 * s.box().extent(1)};
    const double H[2] = {2e-4 * s.box().extent(0), 2e-4 * s.box().extent(1)};
    auto P = [&](const Vec2& x) { return s.point(x); };
    auto Du = [&](const Vec2& x) { return s.d1(x).du; };
    auto Dv = [&](const Vec2& x) { return s.d1(x).dv; };
    for (int k = 0; k < 40; ++k) {
      const Vec2 x = rng.awayFromKnots(s, 10 * std::max(H[0], H[1]), 0.001);
      const SurfaceD2 d = s.d2(x);
      EXPECT_TRUE(closeRel(d.duu, centralDiff(Du, x, 0, h[0]), 1e-5, "duu from du"));
      EXPECT_TRUE(closeRel(d.duv, centralDiff(Du, x, 1, h[1]), 1e-5, "duv from du"));
      EXPECT_TRUE(closeRel(d.duv, centralDiff(Dv, x, 0, h[0]), 1e-5, "duv from dv"));
      EXPECT_TRUE(closeRel(d.dvv, centralDiff(Dv, x, 1, h[1]), 1e-5, "dvv from dv"));
      EXPECT_TRUE(closeRel(d.duu, secondDiff(P, x, 0, H[0]), 1e-5, "duu from point"));
      EXPECT_TRUE(closeRel(d.dvv, secondDiff(P, x, 1, H[1]), 1e-5, "dvv from point"));
      const Vec2 sc(H[0], H[1]);
      // Mixed difference on a scaled grid.
      const Vec3 mixed = (P(x + sc) - P(x + Vec2(H[0], -H[1])) - P(x + Vec2(-H[0], H[1])) +
                          P(x - sc)) / (4 * H[0] * H[1]);
      EXPECT_TRUE(closeRel(d.duv, mixed, 1e-5, "duv from point"));
    }
  }
}

TEST(GeometrySurface, NormalsAreNonZeroAndAlongTheImplicitGradient) {
  Sampler rng(15);
  for (const AnalyticCase& c : analyticCases()) {
    SCOPED_TRACE(c.name);
    const Surface s = Surface::fromFace(c.face);
    for (int k = 0; k < 60; ++k) {
      // Away from the sphere's poles (the ends of v).
      const Vec2 x = rng.inBox(s.box(), 0.02);
      const SurfaceD1 d = s.d1(x);
      const Vec3 n = d.normal();
      ASSERT_GT(n.norm(), 1e-6 * d.du.norm() * d.dv.norm() + 1e-12);
      EXPECT_NEAR(n.norm(), d.du.cross(d.dv).norm(), 1e-15 * n.norm());
      const Vec3 g = gradient(c.residual, d.p);
      ASSERT_GT(g.norm(), 0.1);
      EXPECT_LT(n.normalized().cross(g.normalized()).norm(), 1e-6) << "at " << x.transpose();
    }
  }
}

TEST(GeometrySurface, PeriodicDirectionsRepeat) {
  Sampler rng(16);
  for (const AnalyticCase& c : analyticCases()) {
    SCOPED_TRACE(c.name);
    const Surface s = Surface::fromFace(c.face);
    for (int k = 0; k < 30; ++k) {
      const Vec2 x = rng.inBox(s.box());
      for (int dir = 0; dir < 2; ++dir) {
        if (!s.periodic(dir)) continue;
        for (int m : {-2, -1, 1, 3}) {
          Vec2 y = x;
          y[dir] += m * s.period(dir);
          const SurfaceD2 a = s.d2(x), b = s.d2(y);
          EXPECT_TRUE(closeRel(b.p, a.p, 1e-12, "p"));
          EXPECT_TRUE(closeRel(b.du, a.du, 1e-10, "du"));
          EXPECT_TRUE(closeRel(b.dv, a.dv, 1e-10, "dv"));
          EXPECT_TRUE(closeRel(b.duu, a.duu, 1e-9, "duu"));
          EXPECT_TRUE(closeRel(b.dvv, a.dvv, 1e-9, "dvv"));
        }
      }
    }
  }
}

TEST(GeometrySurface, PeriodicSurfacesAreSmoothAcrossTheSeam) {
  Sampler rng(17);
  for (const AnalyticCase& c : analyticCases()) {
    SCOPED_TRACE(c.name);
    const Surface s = Surface::fromFace(c.face);
    for (int dir = 0; dir < 2; ++dir) {
      if (!s.periodic(dir)) continue;
      for (int k = 0; k < 10; ++k) {
        Vec2 x = rng.inBox(s.box(), 0.01);
        x[dir] = s.box().lower(dir);
        const double eps = 1e-7 * s.period(dir);
        Vec2 before = x, after = x;
        before[dir] -= eps;
        after[dir] += eps;
        const SurfaceD1 a = s.d1(before), b = s.d1(after);
        const Vec3 t = dir == 0 ? b.du : b.dv;
        // Position continuous, first derivatives continuous (the seam is not a crease).
        EXPECT_TRUE(closeRel((b.p - a.p) / (2 * eps), t, 1e-4, "secant across the seam"));
        EXPECT_TRUE(closeRel(a.du, b.du, 1e-5, "du across the seam"));
        EXPECT_TRUE(closeRel(a.dv, b.dv, 1e-5, "dv across the seam"));
        // The upper end of the box is the seam too.
        Vec2 top = x;
        top[dir] = s.box().upper(dir);
        EXPECT_TRUE(closeRel(s.point(top), s.point(x), 1e-10, "upper end"));
      }
    }
  }
}

TEST(GeometrySurface, WrapMapsIntoTheBoxByWholePeriods) {
  const Surface torus =
      Surface::fromFace(scenarios::makeTorusFace(kTorusCentre, kTorusAxis, kTorusR, kTorusr));
  const Surface cyl = Surface::fromFace(makeCylinderFace(0.8, 2));
  Sampler rng(18);
  for (const Surface* s : {&torus, &cyl}) {
    for (int k = 0; k < 200; ++k) {
      const Vec2 x(rng.uniform(-20, 20), rng.uniform(-20, 20));
      const Vec2 w = s->wrap(x);
      for (int dir = 0; dir < 2; ++dir) {
        if (!s->periodic(dir)) {
          EXPECT_EQ(w[dir], x[dir]);
          continue;
        }
        EXPECT_GE(w[dir], s->box().lower(dir));
        EXPECT_LT(w[dir], s->box().upper(dir));
        const double turns = (x[dir] - w[dir]) / s->period(dir);
        EXPECT_NEAR(turns, std::round(turns), 1e-12);
      }
    }
  }
  // Values in the box are unchanged.
  const Vec2 inside(1.0, 2.5);
  EXPECT_EQ(torus.wrap(inside), inside);
}

// Over a pole the parameters reflect across it and turn half a period (Surface::wrap), however
// far past it they are: a point one reflection past the south pole, one past both poles (back
// on the first turn), and five reflections out, on a full sphere (both v ends are poles).
TEST(GeometrySurface, WrapOverAPoleTurnsHalfAPeriodEveryReflection) {
  const Surface s = Surface::fromFace(makeSphereFace());
  ASSERT_TRUE(s.pole(1, 0) && s.pole(1, 1));
  const double v0 = s.box().v0, L = s.box().extent(1), P = s.period(0), u = s.box().u0 + 1.0;
  auto expectWrap = [&](const Vec2& x, const Vec2& want) {
    const Vec2 w = s.wrap(x);
    EXPECT_NEAR(w.x(), want.x(), 1e-12) << "x = " << x.transpose();
    EXPECT_NEAR(w.y(), want.y(), 1e-12) << "x = " << x.transpose();
    EXPECT_TRUE(s.contains(w)) << "x = " << x.transpose();
  };
  for (double d : {0.1, 0.7 * L}) {
    expectWrap(Vec2(u, v0 - d), Vec2(u + 0.5 * P, v0 + d));                // one reflection
    expectWrap(Vec2(u, v0 + L + d), Vec2(u + 0.5 * P, v0 + L - d));         // past the north pole
    expectWrap(Vec2(u, v0 - L - d), Vec2(u, v0 + L - d));                   // both poles: u back
    expectWrap(Vec2(u, v0 - 4 * L - d), Vec2(u + 0.5 * P, v0 + d));         // five reflections
  }
}

// A clamped rational B-spline of revolution whose first and last pole rows coincide closes on
// itself in u: the Surface is periodic there (the same points as the B-spline), and its apex row
// is a pole, as for an analytic cone.
TEST(GeometrySurface, ClampedBSplineThatClosesOnItselfIsPeriodic) {
  TColgp_Array2OfPnt poles(1, 7, 1, 2);
  TColStd_Array2OfReal weights(1, 7, 1, 2);
  for (int i = 0; i < 7; ++i) {
    const double a = i * M_PI / 3, rho = (i % 2) ? 1.4 : 0.7;
    poles(i + 1, 1) = gp_Pnt(0, 0, 3);
    poles(i + 1, 2) = gp_Pnt(rho * std::cos(a), rho * std::sin(a), 0);
    weights(i + 1, 1) = weights(i + 1, 2) = (i % 2) ? 0.5 : 1.0;
  }
  TColStd_Array1OfReal uk(1, 4), vk(1, 2);
  TColStd_Array1OfInteger um(1, 4), vm(1, 2);
  for (int i = 0; i < 4; ++i) {
    uk(i + 1) = i;
    um(i + 1) = (i == 0 || i == 3) ? 3 : 2;
  }
  vk(1) = 0;
  vk(2) = 1;
  vm(1) = vm(2) = 2;
  Handle(Geom_BSplineSurface) bs = new Geom_BSplineSurface(poles, weights, uk, vk, um, vm, 2, 1);
  ASSERT_FALSE(bs->IsUPeriodic());
  const Surface s = Surface::fromFace(makeFace(bs));
  EXPECT_TRUE(s.periodic(0));
  EXPECT_FALSE(s.periodic(1));
  EXPECT_NEAR(s.period(0), 3, 1e-15);
  EXPECT_TRUE(s.pole(1, 0));
  EXPECT_FALSE(s.pole(1, 1));
  for (int i = 0; i <= 12; ++i)
    for (double v : {0.0, 0.3, 1.0}) {
      const double uu = 3.0 * i / 12;
      EXPECT_TRUE(closeRel(s.point(Vec2(uu, v)), toVec(bs->Value(uu, v)), 1e-14, "point"));
    }
  // Just across the seam: the surface at the other end.
  EXPECT_TRUE(closeRel(s.point(Vec2(3.1, 0.5)), toVec(bs->Value(0.1, 0.5)), 1e-14, "across"));
  // The same circle with unclamped ends (knots -1, 0, 1, 2, 3, 4 of multiplicities 1, 2, 2, 2,
  // 2, 1: FreeCAD's setNotPeriodic leaves it so), bounds [0, 3]: periodic too.
  TColStd_Array1OfReal uk2(1, 6);
  TColStd_Array1OfInteger um2(1, 6);
  for (int i = 0; i < 6; ++i) {
    uk2(i + 1) = i - 1;
    um2(i + 1) = (i == 0 || i == 5) ? 1 : 2;
  }
  Handle(Geom_BSplineSurface) unclamped = new Geom_BSplineSurface(poles, weights, uk2, vk, um2, vm, 2, 1);
  const Surface su = Surface::fromFace(makeFace(unclamped));
  EXPECT_TRUE(su.periodic(0));
  EXPECT_NEAR(su.box().u0, 0, 1e-15);
  EXPECT_NEAR(su.box().u1, 3, 1e-15);
  for (int i = 0; i <= 12; ++i)
    for (double v : {0.0, 0.3, 1.0}) {
      const double uu = 3.0 * i / 12;
      EXPECT_TRUE(closeRel(su.point(Vec2(uu, v)), toVec(unclamped->Value(uu, v)), 1e-14, "unclamped point"));
    }
  // Not closed (the last row moved): stays as it is.
  poles(7, 2) = gp_Pnt(0.7, 0.01, 0);
  Handle(Geom_BSplineSurface) open = new Geom_BSplineSurface(poles, weights, uk, vk, um, vm, 2, 1);
  EXPECT_FALSE(Surface::fromFace(makeFace(open)).periodic(0));
}

// The header promises [lower, lower + period); values just below lower must not land on upper.
TEST(GeometrySurface, WrapOfValueJustBelowLowerIsInsideHalfOpenRange) {
  const Surface torus =
      Surface::fromFace(scenarios::makeTorusFace(kTorusCentre, kTorusAxis, kTorusR, kTorusr));
  for (double tiny : {1e-17, 1e-300}) {
    const Vec2 w = torus.wrap(Vec2(torus.box().u0 - tiny, torus.box().v0 - tiny));
    EXPECT_LT(w.x(), torus.box().u1) << "tiny = " << tiny;
    EXPECT_LT(w.y(), torus.box().v1) << "tiny = " << tiny;
  }
}

TEST(GeometrySurface, DeltaReducesAcrossTheSeam) {
  const Surface torus =
      Surface::fromFace(scenarios::makeTorusFace(kTorusCentre, kTorusAxis, kTorusR, kTorusr));
  const Surface cyl = Surface::fromFace(makeCylinderFace(0.8, 2));
  const ParamBox b = cyl.box();
  // Across the u seam of the cylinder: a short step forward, not almost a full turn back.
  const Vec2 a(b.u1 - 0.1, 0.5), c(b.u0 + 0.2, 1.25);
  const Vec2 d = cyl.delta(a, c);
  EXPECT_NEAR(d.x(), 0.3, 1e-12);
  EXPECT_DOUBLE_EQ(d.y(), 0.75);  // v is not periodic: plain difference
  EXPECT_NEAR(cyl.delta(c, a).x(), -0.3, 1e-12);
  // Non-periodic surface: plain difference, however large.
  const Surface plane = Surface::fromFace(scenarios::makeSquarePlaneFace(2, 0));
  EXPECT_EQ(plane.delta(Vec2(0, 0), Vec2(3.9, -3.9)), Vec2(3.9, -3.9));

  Sampler rng(19);
  for (int k = 0; k < 300; ++k) {
    const Vec2 p(rng.uniform(-15, 15), rng.uniform(-15, 15));
    const Vec2 q(rng.uniform(-15, 15), rng.uniform(-15, 15));
    const Vec2 e = torus.delta(p, q);
    for (int dir = 0; dir < 2; ++dir) {
      const double per = torus.period(dir);
      EXPECT_GT(e[dir], -per / 2);
      EXPECT_LE(e[dir], per / 2);
      const double turns = (q[dir] - p[dir] - e[dir]) / per;
      EXPECT_NEAR(turns, std::round(turns), 1e-12);
    }
    // p + delta is the same surface point as q.
    EXPECT_TRUE(closeRel(torus.point(p + e), torus.point(q), 1e-10, "p + delta"));
  }
}

// delta is documented to reduce into (-period/2, period/2]: exactly half a period is +period/2.
TEST(GeometrySurface, DeltaOfExactlyHalfAPeriodIsPositive) {
  const Surface torus =
      Surface::fromFace(scenarios::makeTorusFace(kTorusCentre, kTorusAxis, kTorusR, kTorusr));
  const double half = torus.period(0) / 2;
  const Vec2 a(torus.box().u0, torus.box().v0);
  const Vec2 d = torus.delta(a, a + Vec2(half, 0));
  EXPECT_DOUBLE_EQ(d.x(), half);
  EXPECT_DOUBLE_EQ(torus.delta(a + Vec2(half, 0), a).x(), half);
}

TEST(GeometrySurface, Contains) {
  const Surface cyl = Surface::fromFace(makeCylinderFace(0.8, 2));  // u periodic, v in [0, 2]
  const Surface plane = Surface::fromFace(scenarios::makeSquarePlaneFace(2, 0));
  const ParamBox c = cyl.box(), p = plane.box();
  EXPECT_TRUE(cyl.contains(Vec2(c.u0 + 0.3, c.v0 + 0.2)));
  EXPECT_TRUE(cyl.contains(Vec2(c.u0 - 100, c.v1)));  // any u: periodic
  EXPECT_TRUE(cyl.contains(Vec2(c.u1 + 7, c.v0)));
  EXPECT_FALSE(cyl.contains(Vec2(c.u0, c.v1 + 1e-9)));
  EXPECT_FALSE(cyl.contains(Vec2(c.u0, c.v0 - 1e-9)));
  EXPECT_TRUE(cyl.contains(Vec2(c.u0, c.v0 - 1e-3), 2e-3));
  EXPECT_FALSE(cyl.contains(Vec2(c.u0, c.v0 - 3e-3), 2e-3));
  EXPECT_TRUE(plane.contains(Vec2(p.u0, p.v1)));
  EXPECT_FALSE(plane.contains(Vec2(p.u0 - 1e-9, p.v0 + 1)));
  EXPECT_FALSE(plane.contains(Vec2(p.u1 + 1e-9, p.v0 + 1)));
  EXPECT_TRUE(plane.contains(Vec2(p.u1 + 0.5, p.v0 - 0.5), 0.5));
  EXPECT_FALSE(plane.contains(Vec2(p.u1 + 0.5, p.v0 - 0.6), 0.5));
}

TEST(GeometrySurface, PlaneScales) {
  // Square [-4,4]^2 at z = 1: an affine parametrisation of unit speed, diameter 8 sqrt 2.
  const Surface s = Surface::fromFace(scenarios::makeSquarePlaneFace(4, 1));
  EXPECT_NEAR(s.speed(0), 1, 1e-12);
  EXPECT_NEAR(s.speed(1), 1, 1e-12);
  EXPECT_NEAR(s.size(), 8 * std::sqrt(2.0), 1e-12);
  // A sphere's sample grid spans at most its bounding cube and at least a diameter.
  const Surface sphere = Surface::fromFace(makeSphereFace(kSphere));
  EXPECT_LE(sphere.size(), 2 * std::sqrt(3.0) * kSphere.R + 1e-9);
  EXPECT_GE(sphere.size(), 2 * kSphere.R - 1e-9);
}

TEST(GeometrySurface, FaceWithLocationIsEvaluatedInPlace) {
  gp_Trsf rot, move;
  rot.SetRotation(gp_Ax1(gp_Pnt(0, 0, 0), gp_Dir(1, 1, 0.5)), 0.7);
  move.SetTranslation(gp_Vec(1, -2, 3));
  const gp_Trsf trsf = move * rot;
  for (const TopoDS_Face& face : {makeCylinderFace(0.8, 2), makeSphereFace(kSphere),
                                  makeFace(makeNurbsRevolution())}) {
    // copy = false: the transformation becomes the shape's location.
    const TopoDS_Shape moved = BRepBuilderAPI_Transform(face, trsf, false).Shape();
    const TopoDS_Face placed = TopoDS::Face(moved);
    ASSERT_FALSE(placed.Location().IsIdentity());
    const Surface a = Surface::fromFace(face), b = Surface::fromFace(placed);
    Sampler rng(20);
    for (int k = 0; k < 50; ++k) {
      const Vec2 x = rng.inBox(a.box());
      const gp_Pnt expected = toPnt(a.point(x)).Transformed(trsf);
      EXPECT_TRUE(closeRel(b.point(x), toVec(expected), 1e-10, "placed point"));
      const gp_Vec du = gp_Vec(a.d1(x).du.x(), a.d1(x).du.y(), a.d1(x).du.z()).Transformed(trsf);
      EXPECT_TRUE(closeRel(b.d1(x).du, toVec(du), 1e-10, "placed du"));
    }
  }
  // And an exact check on the cylinder: pulled back, the points lie on x^2 + y^2 = r^2, 0<=z<=h.
  const TopoDS_Face placed =
      TopoDS::Face(BRepBuilderAPI_Transform(makeCylinderFace(0.8, 2), trsf, false).Shape());
  const Surface s = Surface::fromFace(placed);
  Sampler rng(21);
  for (int k = 0; k < 50; ++k) {
    const Vec3 p = toVec(toPnt(s.point(rng.inBox(s.box()))).Transformed(trsf.Inverted()));
    EXPECT_NEAR(std::hypot(p.x(), p.y()), 0.8, 1e-10);
    EXPECT_GE(p.z(), -1e-10);
    EXPECT_LE(p.z(), 2 + 1e-10);
  }
}

// B-spline faces keep the B-spline's own parametrisation and the face's (sub-)box.
TEST(GeometrySurface, BSplineSubFaceKeepsParametrisationAndBox) {
  const Handle(Geom_BSplineSurface) bs =
      makeRandomBSpline(3, 3, 2, {0, 0.3, 0.6, 1}, {4, 1, 2, 4}, {0, 0.5, 1}, {3, 1, 3}, true);
  const TopoDS_Face face = BRepBuilderAPI_MakeFace(bs, 0.2, 0.7, 0.1, 0.9, Precision::Confusion()).Face();
  const Surface s = Surface::fromFace(face);
  EXPECT_NEAR(s.box().u0, 0.2, 1e-12);
  EXPECT_NEAR(s.box().u1, 0.7, 1e-12);
  EXPECT_NEAR(s.box().v0, 0.1, 1e-12);
  EXPECT_NEAR(s.box().v1, 0.9, 1e-12);
  EXPECT_FALSE(s.periodic(0));
  EXPECT_FALSE(s.periodic(1));
  EXPECT_TRUE(s.contains(Vec2(0.2, 0.9)));
  EXPECT_FALSE(s.contains(Vec2(0.1, 0.5)));
  Sampler rng(22);
  for (int k = 0; k < 100; ++k) {
    const Vec2 x = rng.inBox(s.box());
    gp_Pnt P;
    gp_Vec Du, Dv;
    bs->D1(x.x(), x.y(), P, Du, Dv);
    const SurfaceD1 d = s.d1(x);
    EXPECT_TRUE(closeRel(d.p, toVec(P), 1e-12, "p"));
    EXPECT_TRUE(closeRel(d.du, toVec(Du), 1e-10, "du"));
    EXPECT_TRUE(closeRel(d.dv, toVec(Dv), 1e-10, "dv"));
  }
}

TEST(GeometrySurface, PeriodicBSplineFace) {
  // Bicubic, periodic in u with 6 poles on knots 0..6.
  const Handle(Geom_BSplineSurface) bs = makeRandomBSpline(
      5, 3, 3, {0, 1, 2, 3, 4, 5, 6}, {1, 1, 1, 1, 1, 1, 1}, {0, 1, 2}, {4, 1, 4}, false, true);
  ASSERT_TRUE(bs->IsUPeriodic());
  const Surface full = Surface::fromFace(makeFace(bs));
  EXPECT_TRUE(full.periodic(0));
  EXPECT_FALSE(full.periodic(1));
  EXPECT_NEAR(full.period(0), 6, 1e-12);
  // Half of it is an open face.
  const Surface half =
      Surface::fromFace(BRepBuilderAPI_MakeFace(bs, 0, 3, 0, 2, Precision::Confusion()).Face());
  EXPECT_FALSE(half.periodic(0));
  EXPECT_FALSE(half.periodic(1));
  Sampler rng(23);
  for (int k = 0; k < 50; ++k) {
    const Vec2 x(rng.uniform(-10, 10), rng.uniform(0, 2));
    // OCCT's periodic evaluation wraps by itself.
    EXPECT_TRUE(closeRel(full.point(x), toVec(bs->Value(x.x(), x.y())), 1e-12, "periodic point"));
  }
}

// A face on a periodic B-spline whose u range straddles the B-spline's seam, [4, 8] on a
// surface of period 6 with knots 0..6: the face is legal in OCCT; points at u in (6, 8] are the
// surface at u - 6.
TEST(GeometrySurface, BSplineFaceAcrossThePeriodicSeam) {
  const Handle(Geom_BSplineSurface) bs = makeRandomBSpline(
      5, 3, 3, {0, 1, 2, 3, 4, 5, 6}, {1, 1, 1, 1, 1, 1, 1}, {0, 1, 2}, {4, 1, 4}, false, true);
  BRepBuilderAPI_MakeFace mk(bs, 4, 8, 0, 2, Precision::Confusion());
  ASSERT_TRUE(mk.IsDone());
  const Surface s = Surface::fromFace(mk.Face());
  EXPECT_NEAR(s.box().u0, 4, 1e-12);
  EXPECT_NEAR(s.box().u1, 8, 1e-12);
  for (double u : {4.5, 5.5, 6.5, 7.0, 7.9}) {
    for (double v : {0.3, 1.4}) {
      EXPECT_TRUE(closeRel(s.point(Vec2(u, v)), toVec(bs->Value(u, v)), 1e-10, "point"))
          << "u = " << u << ", v = " << v;
    }
  }
}

// The same periodic B-spline with a face covering one full period shifted off the B-spline's own
// domain, u in [1, 7]: the face is periodic, and u in (6, 7] is the surface at u - 6.
TEST(GeometrySurface, PeriodicBSplineFaceWithShiftedPeriod) {
  const Handle(Geom_BSplineSurface) bs = makeRandomBSpline(
      5, 3, 3, {0, 1, 2, 3, 4, 5, 6}, {1, 1, 1, 1, 1, 1, 1}, {0, 1, 2}, {4, 1, 4}, false, true);
  BRepBuilderAPI_MakeFace mk(bs, 1, 7, 0, 2, Precision::Confusion());
  ASSERT_TRUE(mk.IsDone());
  const Surface s = Surface::fromFace(mk.Face());
  EXPECT_TRUE(s.periodic(0));
  for (double u : {1.5, 5.5, 6.25, 6.75}) {
    for (double v : {0.3, 1.4}) {
      EXPECT_TRUE(closeRel(s.point(Vec2(u, v)), toVec(bs->Value(u, v)), 1e-10, "point"))
          << "u = " << u << ", v = " << v;
    }
  }
}

TEST(GeometrySurface, FromBrepRoundTrip) {
  for (const TopoDS_Face& face : {makeSphereFace(kSphere),
                                  scenarios::makeTorusFace(kTorusCentre, kTorusAxis, kTorusR, kTorusr),
                                  makeFace(makeNurbsRevolution())}) {
    std::ostringstream out;
    BRepTools::Write(face, out);
    const std::string brep = out.str();
    ASSERT_FALSE(brep.empty());
    const Surface a = Surface::fromFace(face), b = Surface::fromBrep(brep);
    EXPECT_NEAR(b.box().u0, a.box().u0, 1e-12);
    EXPECT_NEAR(b.box().u1, a.box().u1, 1e-12);
    EXPECT_NEAR(b.box().v0, a.box().v0, 1e-12);
    EXPECT_NEAR(b.box().v1, a.box().v1, 1e-12);
    EXPECT_EQ(b.periodic(0), a.periodic(0));
    EXPECT_EQ(b.periodic(1), a.periodic(1));
    Sampler rng(24);
    for (int k = 0; k < 50; ++k) {
      const Vec2 x = rng.inBox(a.box());
      // BREP text keeps 17 significant digits.
      EXPECT_TRUE(closeRel(b.point(x), a.point(x), 1e-12, "round trip"));
    }
  }
  // A located face keeps its placement through the string.
  gp_Trsf trsf;
  trsf.SetTranslation(gp_Vec(5, 0, -1));
  const TopoDS_Shape moved = BRepBuilderAPI_Transform(makeSphereFace(kSphere), trsf, false).Shape();
  std::ostringstream out;
  BRepTools::Write(moved, out);
  const Surface m = Surface::fromBrep(out.str());
  Sampler rng(25);
  for (int k = 0; k < 30; ++k) {
    const Vec3 p = m.point(rng.inBox(m.box()));
    EXPECT_NEAR((p - kSphere.centre - Vec3(5, 0, -1)).norm(), kSphere.R, 1e-10);
  }
}

std::string brepOf(const TopoDS_Shape& shape) {
  std::ostringstream out;
  BRepTools::Write(shape, out);
  return out.str();
}

TEST(GeometrySurface, FromBrepErrors) {
  EXPECT_THROW(Surface::fromBrep(""), InvalidInput);
  EXPECT_THROW(Surface::fromBrep(brepOf(BRepBuilderAPI_MakeEdge(gp_Pnt(0, 0, 0), gp_Pnt(1, 0, 0)).Edge())),
               InvalidInput);
  EXPECT_THROW(Surface::fromBrep(brepOf(BRepPrimAPI_MakeBox(1, 2, 3).Shape())), InvalidInput);
  EXPECT_THROW(Surface::fromBrep(brepOf(BRepBuilderAPI_MakeFace(gp_Pln()).Face())), InvalidInput);
  // The message of the two-face case says how many faces there were.
  try {
    Surface::fromBrep(brepOf(BRepPrimAPI_MakeBox(1, 2, 3).Shape()));
    FAIL() << "no exception";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find('6'), std::string::npos) << e.what();
  }
}

TEST(GeometrySurface, FromBrepGarbageIsInvalidInput) {
  EXPECT_THROW(Surface::fromBrep("this is not a BREP file"), InvalidInput);
}

TEST(GeometrySurface, FromFaceErrors) {
  EXPECT_THROW(Surface::fromFace(TopoDS_Face()), InvalidInput);
  EXPECT_THROW(Surface::fromFace(BRepBuilderAPI_MakeFace(gp_Pln()).Face()), InvalidInput);
  // Half-infinite: a plane strip bounded in u only.
  EXPECT_THROW(Surface::fromFace(BRepBuilderAPI_MakeFace(gp_Pln(), 0, 1, -Precision::Infinite(),
                                                         Precision::Infinite())
                                     .Face()),
               InvalidInput);
}

TEST(GeometrySurface, ConstructorErrors) {
  EXPECT_THROW(Surface(Handle(Geom_BSplineSurface)(), ParamBox{}), InvalidInput);
  const Handle(Geom_BSplineSurface) bs =
      makeRandomBSpline(1, 3, 3, {0, 1}, {4, 4}, {0, 1}, {4, 4}, false);
  ParamBox flat{0, 1, 0.5, 0.5};
  EXPECT_THROW(Surface(bs, flat), DegenerateGeometry);
  ParamBox nan{0, std::nan(""), 0, 1};
  EXPECT_THROW(Surface(bs, nan), DegenerateGeometry);
  // All poles in one point: the normal vanishes everywhere.
  TColgp_Array2OfPnt poles(1, 2, 1, 2);
  poles.Init(gp_Pnt(1, 2, 3));
  TColStd_Array1OfReal k(1, 2);
  TColStd_Array1OfInteger m(1, 2);
  k(1) = 0, k(2) = 1, m(1) = m(2) = 2;
  Handle(Geom_BSplineSurface) point = new Geom_BSplineSurface(poles, k, k, m, m, 1, 1);
  EXPECT_THROW(Surface(point, ParamBox{}), DegenerateGeometry);
  // ... also as a face: its pole rows coincide, but it is no surface that closes on itself.
  EXPECT_THROW(Surface::fromFace(makeFace(point)), DegenerateGeometry);
  // A line swept along itself: non-zero speed, zero normal.
  poles(1, 1) = gp_Pnt(0, 0, 0), poles(1, 2) = gp_Pnt(1, 0, 0);
  poles(2, 1) = gp_Pnt(2, 0, 0), poles(2, 2) = gp_Pnt(3, 0, 0);
  Handle(Geom_BSplineSurface) line = new Geom_BSplineSurface(poles, k, k, m, m, 1, 1);
  EXPECT_THROW(Surface(line, ParamBox{}), DegenerateGeometry);
}

}  // namespace
}  // namespace tracer
