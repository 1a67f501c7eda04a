// The evolution velocity and refinement of intersection points, checked by finite differences
// and by the defining properties of each evolution field.
#include "tracer/track/intersection_pair.h"

#include <gtest/gtest.h>

#include <BRepPrimAPI_MakeSphere.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>

#include "scenarios.h"
#include "tracer/track/tracker.h"

namespace tracer {
namespace {

TopoDS_Face sphereFace(const Vec3& c, double r) {
  BRepPrimAPI_MakeSphere mk(gp_Pnt(c.x(), c.y(), c.z()), r);
  TopExp_Explorer it(mk.Shape(), TopAbs_FACE);
  return TopoDS::Face(it.Current());
}

// A torus moving obliquely against a translating sphere: the three fields differ here.
struct ObliquePair {
  std::shared_ptr<IntersectionPair> pair;
  Sample q;
  double t = 0.3;
  ObliquePair() {
    auto torus = std::make_shared<DeformingSurface>(
        Surface::fromFace(scenarios::makeTorusFace(Vec3(0, 0, 0), Vec3(0.2, -0.3, 1).normalized(), 2, 0.7)),
        makeTranslationField(Vec3(0.5, 0.2, -1)));
    auto sphere = std::make_shared<DeformingSurface>(Surface::fromFace(sphereFace(Vec3(2.3, 0.1, 0.2), 1.0)),
                                                     makeTranslationField(Vec3(-0.3, 0.4, 0.6)));
    pair = std::make_shared<IntersectionPair>(torus, sphere);
    // A seed: march-free, by refining a guess found by sampling.
    MarchOptions march;
    march.spacing = {0.1, 0.01, 0.2, 8};
    auto loops = seedLoops(*pair, t, march);
    EXPECT_FALSE(loops.empty());
    q = loops.at(0).samples.at(3);
  }
};

TEST(TrackIntersectionPair, VelocityKeepsResidualZeroToFirstOrder) {
  ObliquePair op;
  for (EvolutionField f : {EvolutionField::Zeta, EvolutionField::Eta, EvolutionField::Chi}) {
    Velocity v;
    ASSERT_TRUE(op.pair->velocity(op.q, op.t, f, v));
    double previous = 0;
    for (double dt : {1e-3, 1e-4}) {
      Sample r = op.q;
      r.s += dt * v.ds;
      r.sh += dt * v.dsh;
      const double d = op.pair->residual(r, op.t + dt).norm();
      if (previous > 0) {
        // Second order: ten times smaller dt gives a hundred times smaller residual.
        EXPECT_NEAR(previous / d, 100.0, 10.0) << "field " << int(f);
      }
      previous = d;
    }
    // A wrong velocity would leave a first-order residual: |d| ~ dt |error|.
    EXPECT_LT(previous, 1e-6);
  }
}

TEST(TrackIntersectionPair, VelocityMatchesFiniteDifferenceOfBothSurfaces) {
  ObliquePair op;
  const DeformedD1 x = op.pair->a().d1(op.q.s, op.t), y = op.pair->b().d1(op.q.sh, op.t);
  for (EvolutionField f : {EvolutionField::Zeta, EvolutionField::Eta, EvolutionField::Chi}) {
    Velocity v;
    ASSERT_TRUE(op.pair->velocity(op.q, op.t, f, v));
    // The 3D velocity is dX/dt along the parameter path, seen from either surface.
    const double h = 1e-6;
    const Vec3 fromA = (op.pair->a().point(op.q.s + h * v.ds, op.t + h) -
                        op.pair->a().point(op.q.s - h * v.ds, op.t - h)) / (2 * h);
    const Vec3 fromB = (op.pair->b().point(op.q.sh + h * v.dsh, op.t + h) -
                        op.pair->b().point(op.q.sh - h * v.dsh, op.t - h)) / (2 * h);
    EXPECT_LT((fromA - v.dp).norm(), 1e-6 * (1 + v.dp.norm()));
    EXPECT_LT((fromB - v.dp).norm(), 1e-6 * (1 + v.dp.norm()));
    const Vec3 T = x.normal().cross(y.normal()).normalized();
    if (f == EvolutionField::Chi) {
      EXPECT_NEAR(v.dp.dot(T), 0.0, 1e-9 * v.dp.norm());  // front propagation: no tangential part
    }
    if (f == EvolutionField::Zeta) {
      // zeta = U^ - c Nb with Nb normal to the curve: its tangential part is that of U^.
      EXPECT_NEAR(v.dp.dot(T), y.U.dot(T), 1e-9 * (1 + v.dp.norm()));
    }
    if (f == EvolutionField::Eta) {
      EXPECT_NEAR(v.dp.dot(T), x.U.dot(T), 1e-9 * (1 + v.dp.norm()));
    }
  }
}

TEST(TrackIntersectionPair, RefineConvergesQuadraticallyOntoBothSurfaces) {
  ObliquePair op;
  Sample r = op.q;
  r.s += Vec2(0.01, -0.02);
  r.sh += Vec2(-0.015, 0.01);
  std::vector<double> residuals;
  for (int it = 0; it < 4; ++it) {
    residuals.push_back(op.pair->residual(r, op.t).norm());
    op.pair->refine(r, op.t, 0, 1);  // exactly one Gauss-Newton step
  }
  // Quadratic: e_{k+1} <= C e_k^2 with a moderate C, until round-off.
  EXPECT_LT(residuals[1], 20 * residuals[0] * residuals[0]);
  EXPECT_LT(residuals[2], 20 * residuals[1] * residuals[1]);
  Sample s = op.q;
  s.s += Vec2(0.01, -0.02);
  const RefineResult res = op.pair->refine(s, op.t, 1e-12, 10);
  ASSERT_TRUE(res.converged);
  EXPECT_LT((op.pair->a().point(s.s, op.t) - op.pair->b().point(s.sh, op.t)).norm(), 1e-12);
  EXPECT_LT((s.p - op.pair->a().point(s.s, op.t)).norm(), 1e-12);
}

TEST(TrackIntersectionPair, RefineOnPlaneLandsOnThePlane) {
  ObliquePair op;
  const Vec3 n = op.q.tangent;
  const Vec3 c = op.q.p + 0.05 * n;
  Sample r = op.q;
  ASSERT_TRUE(op.pair->refineOnPlane(r, op.t, c, n, 1e-12, 20).converged);
  EXPECT_NEAR((r.p - c).dot(n), 0.0, 1e-11);
  EXPECT_LT(op.pair->residual(r, op.t).norm(), 1e-11);
}

TEST(TrackIntersectionPair, VelocityRefusesCoincidentTangentPlanes) {
  // Two parallel planes one above the other never meet: force a "sample" and check that the
  // velocity reports the singular system instead of returning garbage.
  auto a = std::make_shared<DeformingSurface>(Surface::fromFace(scenarios::makeSquarePlaneFace(1, 0)),
                                              makeTranslationField(Vec3(0, 0, 1)));
  auto b = std::make_shared<DeformingSurface>(Surface::fromFace(scenarios::makeSquarePlaneFace(1, 0)),
                                              makeStaticField());
  IntersectionPair pair(a, b);
  Sample q;
  q.s = Vec2(1, 1);
  q.sh = Vec2(1, 1);
  Velocity v;
  for (EvolutionField f : {EvolutionField::Zeta, EvolutionField::Eta, EvolutionField::Chi})
    EXPECT_FALSE(pair.velocity(q, 0.0, f, v));
}

}  // namespace
}  // namespace tracer
