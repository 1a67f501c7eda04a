// Tests of tracer::BezierPatches: evaluation of order 0, 1, 2 against OCCT's own
// Geom_BSplineSurface::D2 / LocalD2 on rational, periodic, low- and high-degree B-splines.
#include <gtest/gtest.h>

#include <algorithm>

#include "geometry_test_support.h"
#include "scenarios.h"
#include "tracer/geometry/bezier_patches.h"

namespace tracer {
namespace {

using namespace geomtest;

struct Reference {
  Vec3 p, du, dv, duu, duv, dvv;
};

Reference occtD2(const Handle(Geom_BSplineSurface)& s, double u, double v) {
  gp_Pnt P;
  gp_Vec Du, Dv, Duu, Dvv, Duv;
  s->D2(u, v, P, Du, Dv, Duu, Dvv, Duv);
  return {toVec(P), toVec(Du), toVec(Dv), toVec(Duu), toVec(Duv), toVec(Dvv)};
}

// One-sided reference: the span [K_i, K_i+1] with K_i <= x < K_i+1 (the last span at the end).
int spanIndex(const Handle(Geom_BSplineSurface)& s, int dir, double x) {
  const int n = dir == 0 ? s->NbUKnots() : s->NbVKnots();
  int i = 1;
  while (i + 1 < n && (dir == 0 ? s->UKnot(i + 1) : s->VKnot(i + 1)) <= x) ++i;
  return i;
}

Reference occtLocalD2(const Handle(Geom_BSplineSurface)& s, double u, double v) {
  const int i = spanIndex(s, 0, u), j = spanIndex(s, 1, v);
  gp_Pnt P;
  gp_Vec Du, Dv, Duu, Dvv, Duv;
  s->LocalD2(u, v, i, i + 1, j, j + 1, P, Du, Dv, Duu, Dvv, Duv);
  return {toVec(P), toVec(Du), toVec(Dv), toVec(Duu), toVec(Duv), toVec(Dvv)};
}

// Compares all three orders of evaluate() with the reference.
void expectMatches(const BezierPatches& bp, double u, double v, const Reference& ref, double tol) {
  SCOPED_TRACE(::testing::Message() << "u = " << u << ", v = " << v);
  PatchJet j0, j1, j2;
  bp.evaluate(u, v, 0, j0);
  bp.evaluate(u, v, 1, j1);
  bp.evaluate(u, v, 2, j2);
  EXPECT_TRUE(closeRel(j0.p, ref.p, tol, "order 0 p"));
  EXPECT_TRUE(closeRel(j1.p, ref.p, tol, "order 1 p"));
  EXPECT_TRUE(closeRel(j1.du, ref.du, tol, "order 1 du"));
  EXPECT_TRUE(closeRel(j1.dv, ref.dv, tol, "order 1 dv"));
  EXPECT_TRUE(closeRel(j2.p, ref.p, tol, "order 2 p"));
  EXPECT_TRUE(closeRel(j2.du, ref.du, tol, "order 2 du"));
  EXPECT_TRUE(closeRel(j2.dv, ref.dv, tol, "order 2 dv"));
  EXPECT_TRUE(closeRel(j2.duu, ref.duu, tol, "duu"));
  EXPECT_TRUE(closeRel(j2.duv, ref.duv, tol, "duv"));
  EXPECT_TRUE(closeRel(j2.dvv, ref.dvv, tol, "dvv"));
}

std::vector<double> knotsOf(const Handle(Geom_BSplineSurface)& s, int dir) {
  std::vector<double> k;
  const int n = dir == 0 ? s->NbUKnots() : s->NbVKnots();
  for (int i = 1; i <= n; ++i) k.push_back(dir == 0 ? s->UKnot(i) : s->VKnot(i));
  return k;
}

// Random points (against D2) and every knot crossing (against the one-sided LocalD2).
void checkSurface(const Handle(Geom_BSplineSurface)& s, unsigned seed, double tol) {
  const BezierPatches bp(s);
  double u0, u1, v0, v1;
  s->Bounds(u0, u1, v0, v1);
  // The patches tile the knot spans exactly.
  const std::vector<double> ku = knotsOf(s, 0), kv = knotsOf(s, 1);
  ASSERT_EQ(bp.countU(), static_cast<int>(ku.size()) - 1);
  ASSERT_EQ(bp.countV(), static_cast<int>(kv.size()) - 1);
  for (int i = 0; i < bp.countU(); ++i) {
    for (int j = 0; j < bp.countV(); ++j) {
      const BezierPatch& p = bp.patch(i, j);
      EXPECT_DOUBLE_EQ(p.u0, ku[i]);
      EXPECT_DOUBLE_EQ(p.u1, ku[i + 1]);
      EXPECT_DOUBLE_EQ(p.v0, kv[j]);
      EXPECT_DOUBLE_EQ(p.v1, kv[j + 1]);
      EXPECT_EQ(p.degreeU, s->UDegree());
      EXPECT_EQ(p.degreeV, s->VDegree());
      EXPECT_EQ(p.poles.size(), static_cast<size_t>((p.degreeU + 1) * (p.degreeV + 1)));
      // Corner poles of a Bezier patch interpolate the surface (homogeneous form w P, w).
      const Vec4& c = p.pole(0, 0);
      EXPECT_TRUE(closeRel(c.head<3>() / c.w(), toVec(s->Value(p.u0, p.v0)), 1e-12, "corner pole"));
      const Vec4& d = p.pole(p.degreeU, p.degreeV);
      EXPECT_TRUE(closeRel(d.head<3>() / d.w(), toVec(s->Value(p.u1, p.v1)), 1e-12, "corner pole"));
    }
  }
  EXPECT_EQ(bp.rational(), s->IsURational() || s->IsVRational());

  Sampler rng(seed);
  for (int k = 0; k < 300; ++k) {
    const double u = rng.uniform(u0, u1), v = rng.uniform(v0, v1);
    expectMatches(bp, u, v, occtD2(s, u, v), tol);
  }
  // Exactly at the knots (and at the ends), crossed with random and knot values.
  std::vector<double> vs = kv;
  for (int k = 0; k < 3; ++k) vs.push_back(rng.uniform(v0, v1));
  std::vector<double> us = ku;
  for (int k = 0; k < 3; ++k) us.push_back(rng.uniform(u0, u1));
  for (double u : ku)
    for (double v : vs) expectMatches(bp, u, v, occtLocalD2(s, u, v), tol);
  for (double u : us)
    for (double v : kv) expectMatches(bp, u, v, occtLocalD2(s, u, v), tol);
}

TEST(GeometryBezierPatches, RationalPeriodicTorus) {
  const Surface torus =
      Surface::fromFace(scenarios::makeTorusFace(Vec3(0.5, 0.2, -0.3), Vec3(0.2, -0.3, 1).normalized(), 2, 0.7));
  const Handle(Geom_BSplineSurface)& s = torus.bspline();
  ASSERT_TRUE(s->IsUPeriodic());
  ASSERT_TRUE(s->IsVPeriodic());
  ASSERT_TRUE(s->IsURational() || s->IsVRational());
  checkSurface(s, 101, 1e-12);
}

TEST(GeometryBezierPatches, RationalSphere) {
  const Surface sphere = Surface::fromFace(makeSphereFace());
  checkSurface(sphere.bspline(), 102, 1e-12);
}

TEST(GeometryBezierPatches, NonRationalBicubicWithSeveralKnots) {
  // Simple and double interior knots, non-uniform spacing, a domain not starting at 0.
  const Handle(Geom_BSplineSurface) s = makeRandomBSpline(
      7, 3, 3, {0, 0.2, 0.45, 0.7, 1}, {4, 1, 1, 1, 4}, {-1, 0, 0.3, 2}, {4, 2, 1, 4}, false);
  ASSERT_FALSE(s->IsURational() || s->IsVRational());
  checkSurface(s, 103, 1e-12);
}

TEST(GeometryBezierPatches, DegreeOne) {
  const Handle(Geom_BSplineSurface) s =
      makeRandomBSpline(8, 1, 1, {0, 1, 2, 3}, {2, 1, 1, 2}, {0, 0.5, 1}, {2, 1, 2}, false);
  checkSurface(s, 104, 1e-12);
}

TEST(GeometryBezierPatches, DegreeOneByTwo) {
  const Handle(Geom_BSplineSurface) s =
      makeRandomBSpline(9, 1, 2, {0, 1, 2}, {2, 1, 2}, {0, 0.5, 1}, {3, 1, 3}, true);
  checkSurface(s, 105, 1e-12);
}

TEST(GeometryBezierPatches, DegreeFiveRational) {
  const Handle(Geom_BSplineSurface) s =
      makeRandomBSpline(10, 5, 2, {0, 0.4, 1}, {6, 2, 6}, {0, 1, 3}, {3, 1, 3}, true);
  ASSERT_EQ(s->UDegree(), 5);
  checkSurface(s, 106, 1e-11);
}

TEST(GeometryBezierPatches, DegreeFiveNonRational) {
  const Handle(Geom_BSplineSurface) s =
      makeRandomBSpline(11, 5, 5, {0, 0.3, 0.5, 1}, {6, 1, 3, 6}, {0, 1}, {6, 6}, false);
  checkSurface(s, 107, 1e-11);
}

TEST(GeometryBezierPatches, PeriodicNonRational) {
  const Handle(Geom_BSplineSurface) s = makeRandomBSpline(
      12, 3, 3, {0, 1, 2, 3.5, 4, 5, 6}, {1, 1, 1, 1, 1, 1, 1}, {0, 1, 2}, {4, 1, 4}, false, true);
  ASSERT_TRUE(s->IsUPeriodic());
  checkSurface(s, 108, 1e-12);
}

TEST(GeometryBezierPatches, EndPatchesExtrapolate) {
  // Outside the domain, the end patches' polynomials continue; OCCT's non-periodic evaluation
  // does the same.
  const Handle(Geom_BSplineSurface) s = makeRandomBSpline(
      13, 3, 2, {0, 0.5, 1}, {4, 1, 4}, {0, 0.4, 1}, {3, 1, 3}, true);
  const BezierPatches bp(s);
  for (double u : {-0.2, -0.01, 1.01, 1.3})
    for (double v : {-0.1, 0.7, 1.2}) expectMatches(bp, u, v, occtD2(s, u, v), 1e-10);
}

TEST(GeometryBezierPatches, DerivativesOfHighDegreeMatchFiniteDifferences) {
  // Independent of OCCT's derivatives: central differences of order-0 evaluations.
  const Handle(Geom_BSplineSurface) s =
      makeRandomBSpline(14, 5, 4, {0, 0.4, 1}, {6, 1, 6}, {0, 1}, {5, 5}, true);
  const BezierPatches bp(s);
  auto P = [&](const Vec2& x) {
    PatchJet j;
    bp.evaluate(x.x(), x.y(), 0, j);
    return j.p;
  };
  auto Du = [&](const Vec2& x) {
    PatchJet j;
    bp.evaluate(x.x(), x.y(), 1, j);
    return j.du;
  };
  auto Dv = [&](const Vec2& x) {
    PatchJet j;
    bp.evaluate(x.x(), x.y(), 1, j);
    return j.dv;
  };
  Sampler rng(109);
  constexpr double h = 1e-5;
  for (int k = 0; k < 50; ++k) {
    Vec2 x(rng.uniform(0, 1), rng.uniform(0, 1));
    if (std::abs(x.x() - 0.4) < 1e-3) continue;
    PatchJet j;
    bp.evaluate(x.x(), x.y(), 2, j);
    EXPECT_TRUE(closeRel(j.du, centralDiff(P, x, 0, h), 1e-6, "du"));
    EXPECT_TRUE(closeRel(j.dv, centralDiff(P, x, 1, h), 1e-6, "dv"));
    EXPECT_TRUE(closeRel(j.duu, centralDiff(Du, x, 0, h), 1e-5, "duu"));
    EXPECT_TRUE(closeRel(j.duv, centralDiff(Du, x, 1, h), 1e-5, "duv"));
    EXPECT_TRUE(closeRel(j.dvv, centralDiff(Dv, x, 1, h), 1e-5, "dvv"));
  }
}

}  // namespace
}  // namespace tracer
