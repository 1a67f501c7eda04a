// The Bernstein forms of a surface's cells (surface_cells.h) against the surface itself: points,
// tangents and normals at random local points of every cell, the pole rows divided out, the
// direction cones, and the boundary iso-lines and corners.
#include "tracer/trace/surface_cells.h"

#include <gtest/gtest.h>

#include <random>
#include <set>

#include "trace_test_faces.h"

namespace tracer {
namespace {

double eval(const Bernstein& p, double u, double v) {
  const double x[2] = {u, v};
  return p.evaluate(x);
}

Vec3 eval3(const Form3& f, double u, double v) { return Vec3(eval(f[0], u, v), eval(f[1], u, v), eval(f[2], u, v)); }

TEST(TraceSurfaceCells, FormsAreTheSurface) {
  const Surface sphere = tracetest::sphereFace(Vec3(0.1, 0.2, 0.3), 1.5);  // rational, two poles
  const Surface torus = tracetest::torusFace(2.0, 0.7);
  const Surface paraboloid = tracetest::paraboloidFace();  // polynomial
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> unit(0.02, 0.98);
  for (const Surface* s : {&sphere, &torus, &paraboloid}) {
    const SurfaceForms f(*s);
    ASSERT_FALSE(f.cells().empty());
    for (size_t i = 0; i < f.cells().size(); ++i) {
      const SurfaceCell& c = f.cells()[i];
      for (int k = 0; k < 10; ++k) {
        const double u = unit(rng), v = unit(rng);
        const SurfaceD1 d = s->d1(c.parameters(Vec2(u, v)));
        const double w = eval(c.w, u, v);
        ASSERT_GT(w, 0);
        const Vec3 x(eval(c.P[0], u, v) / w, eval(c.P[1], u, v) / w, eval(c.P[2], u, v) / w);
        EXPECT_LT((x - d.p).norm(), 1e-12 * s->size());
        EXPECT_TRUE((x.array() >= c.lo.array() - 1e-12).all() && (x.array() <= c.hi.array() + 1e-12).all());
        // Local derivatives: the surface's times the cell's extent.
        const Vec3 xu = d.du * c.box.extent(0), xv = d.dv * c.box.extent(1);
        const Vec3 tu = eval3(f.tangent(0, i), u, v) / (w * w), tv = eval3(f.tangent(1, i), u, v) / (w * w);
        const Vec3 n = eval3(f.normal(i), u, v) / (w * w * w);
        // Rows that vanish were divided out: compare directions where that happened.
        EXPECT_LT((tu.normalized() - xu.normalized()).norm(), 1e-9);
        EXPECT_LT((tv.normalized() - xv.normalized()).norm(), 1e-9);
        EXPECT_LT((n.normalized() - xu.cross(xv).normalized()).norm(), 1e-9);
        if (!c.pole[0][0] && !c.pole[0][1] && !c.pole[1][0] && !c.pole[1][1]) {
          EXPECT_LT((tu - xu).norm(), 1e-10 * xu.norm());
          EXPECT_LT((n - xu.cross(xv)).norm(), 1e-10 * xu.cross(xv).norm());
        }
        // The normal lies in its cone.
        if (f.normalCone(i).halfAngle < M_PI)
          EXPECT_LE(std::acos(std::min(1.0, n.normalized().dot(f.normalCone(i).axis))), f.normalCone(i).halfAngle + 1e-9);
      }
    }
  }
  // At the sphere's poles the divided normal form is the pole's normal (not zero).
  const SurfaceForms f(sphere);
  int poleSides = 0;
  for (size_t i = 0; i < f.cells().size(); ++i)
    for (int end = 0; end < 2; ++end) {
      if (!f.cells()[i].pole[1][end]) continue;
      ++poleSides;
      const Vec3 n = eval3(f.normal(i), 0.5, end);
      ASSERT_GT(n.norm(), 0);
      EXPECT_NEAR(std::abs(n.normalized().z()), 1, 1e-9);
    }
  EXPECT_GT(poleSides, 0);
}

TEST(TraceSurfaceCells, EdgesAndCorners) {
  const Surface plane = tracetest::planeFace(2.0, 0.3);  // a square: 4 edges, 4 corners
  const SurfaceForms p(plane);
  EXPECT_EQ(p.corners().size(), 4u);
  std::set<std::string> names;
  for (const CellEdge& e : p.edges()) {
    names.insert(e.name);
    EXPECT_FALSE(e.seam);
    for (double t : {0.0, 0.3, 1.0}) {
      const double x[1] = {t};
      const Vec3 q(e.P[0].evaluate(x), e.P[1].evaluate(x), e.P[2].evaluate(x));
      EXPECT_LT((q / e.w.evaluate(x) - plane.point(e.parameters(t))).norm(), 1e-12);
    }
  }
  EXPECT_EQ(names, (std::set<std::string>{"u0", "u1", "v0", "v1"}));
  // A sphere: no edge but its seam, no corner but its two poles.
  const Surface sphere = tracetest::sphereFace(Vec3::Zero(), 1.0);
  const SurfaceForms s(sphere);
  for (const CellEdge& e : s.edges()) EXPECT_TRUE(e.seam);
  EXPECT_FALSE(s.edges().empty());
  ASSERT_EQ(s.corners().size(), 2u);
  for (const SurfaceCorner& k : s.corners()) {
    EXPECT_TRUE(k.pole);
    EXPECT_NEAR(std::abs(k.point.z()), 1, 1e-12);
  }
}

}  // namespace
}  // namespace tracer
