// Implicit primitives: zero on known surface points, exact gradients and Hessians against
// central differences, bounds, and the user-function wrapper.
#include "tracer/trace/implicit_surface.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tracer/core/error.h"
#include "tracer/trace/section.h"

namespace tracer {
namespace {

void expectDerivatives(const ImplicitSurface& f, const Vec3& x) {
  const double h = 1e-6;
  Vec3 g;
  f.evaluate(x, g);
  const Mat3 H = f.hessian(x);
  for (int k = 0; k < 3; ++k) {
    Vec3 e = Vec3::Zero();
    e[k] = h;
    Vec3 gp, gm;
    const double fp = f.evaluate(x + e, gp), fm = f.evaluate(x - e, gm);
    EXPECT_NEAR(g[k], (fp - fm) / (2 * h), 1e-6 * (1 + g.norm()));
    for (int j = 0; j < 3; ++j)
      EXPECT_NEAR(H(j, k), (gp[j] - gm[j]) / (2 * h), 1e-5 * (1 + H.norm()));
  }
}

TEST(TraceImplicit, PrimitivesVanishOnTheirSurfaces) {
  const Vec3 a = Vec3(1, 2, 2).normalized();
  const Vec3 b = a.unitOrthogonal();
  EXPECT_NEAR(makeImplicitPlane(Vec3(1, 1, 1), 3 * a)->value(Vec3(1, 1, 1) + b), 0, 1e-15);
  EXPECT_NEAR(makeImplicitSphere(Vec3(1, 0, 0), 2)->value(Vec3(1, 0, 0) + 2 * b), 0, 1e-15);
  EXPECT_NEAR(makeImplicitCylinder(Vec3(0, 1, 0), a, 0.5)->value(Vec3(0, 1, 0) + 3 * a + 0.5 * b),
              0, 1e-15);
  const double alpha = 0.4;  // the cone point at height 2 has radius 2 tan(alpha)
  EXPECT_NEAR(makeImplicitCone(Vec3::Zero(), a, alpha)->value(2 * a + 2 * std::tan(alpha) * b), 0,
              1e-14);
  const auto torus = makeImplicitTorus(Vec3(0, 0, 1), a, 2, 0.5);
  EXPECT_NEAR(torus->value(Vec3(0, 0, 1) + 2.5 * b), 0, 1e-14);
  EXPECT_NEAR(torus->value(Vec3(0, 0, 1) + 2 * b + 0.5 * a), 0, 1e-14);
  // Unit gradient on the plane, sphere and cylinder (signed distances to first order).
  Vec3 g;
  makeImplicitSphere(Vec3(1, 0, 0), 2)->evaluate(Vec3(1, 0, 0) + 2 * b, g);
  EXPECT_NEAR(g.norm(), 1, 1e-15);
}

TEST(TraceImplicit, ExactGradientsAndHessians) {
  const Vec3 a = Vec3(1, -2, 2).normalized();
  const Vec3 x(0.3, -0.7, 1.1);
  expectDerivatives(*makeImplicitPlane(Vec3(1, 1, 1), a), x);
  expectDerivatives(*makeImplicitSphere(Vec3(1, 0, 0), 2), x);
  expectDerivatives(*makeImplicitCylinder(Vec3(0, 1, 0), a, 0.5), x);
  expectDerivatives(*makeImplicitCone(Vec3(0.1, 0, 0), a, 0.4), x);
  expectDerivatives(*makeImplicitTorus(Vec3(0, 0, 1), a, 2, 0.5), x);
  const auto fn = makeImplicitFunction([](const Vec3& p, Vec3& g) {
    g = Vec3(2 * p.x(), 4 * p.y(), 6 * p.z());
    return p.x() * p.x() + 2 * p.y() * p.y() + 3 * p.z() * p.z() - 1;
  });
  expectDerivatives(*fn, x);  // the Hessian by differences of the gradient
}

TEST(TraceImplicit, FunctionSurfaceSection) {
  // The ellipsoid x^2 + 2 y^2 + 3 z^2 = 1 cut by z = 0: the ellipse with semi-axes 1, 1/sqrt 2.
  const auto fn = makeImplicitFunction(
      [](const Vec3& p, Vec3& g) {
        g = Vec3(2 * p.x(), 4 * p.y(), 6 * p.z());
        return p.x() * p.x() + 2 * p.y() * p.y() + 3 * p.z() * p.z() - 1;
      },
      1.0, Vec3::Constant(-1.1), Vec3::Constant(1.1));
  const auto curves = planeSection(fn, Vec3::Zero(), Vec3::UnitZ());
  ASSERT_EQ(curves.size(), 1u);
  EXPECT_TRUE(curves[0].closed);
  for (const Vec3& p : curves[0].points) {
    EXPECT_NEAR(p.z(), 0, 1e-12);
    EXPECT_NEAR(p.x() * p.x() + 2 * p.y() * p.y(), 1, 1e-10);
  }
  // NaN from a user function is named.
  const auto bad = makeImplicitFunction([](const Vec3&, Vec3& g) {
    g = Vec3::Zero();
    return std::nan("");
  });
  EXPECT_THROW(bad->value(Vec3::Zero()), InvalidInput);
}

}  // namespace
}  // namespace tracer
