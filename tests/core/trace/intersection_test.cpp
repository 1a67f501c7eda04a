// Surface-surface intersections by ODE in every representation pairing: cylinder/sphere and
// sphere/plane, each against the exact equations and against the other pairings.
#include "tracer/trace/intersection.h"

#include <gtest/gtest.h>

#include <cmath>

#include "static_faces.h"
#include "trace_test_faces.h"
#include "tracer/core/error.h"
#include "tracer/trace/initial_points.h"

namespace tracer {
namespace {

// Cylinder x^2 + y^2 = 1 (z in [-2, 2]) and the sphere about (0.5, 0, 0) of radius 1.2: one
// closed curve, z^2 = 0.19 + cos(theta).
const Vec3 kCentre(0.5, 0, 0);
constexpr double kRadius = 1.2;

void expectOnCylinderAndSphere(const std::vector<TracedCurve>& curves) {
  ASSERT_EQ(curves.size(), 1u);
  EXPECT_TRUE(curves[0].closed);
  for (const Vec3& p : curves[0].points) {
    EXPECT_NEAR(std::hypot(p.x(), p.y()), 1.0, 1e-9);
    EXPECT_NEAR((p - kCentre).norm(), kRadius, 1e-9);
  }
}

TEST(TraceIntersection, CylinderSphereInEveryPairing) {
  const Surface cyl = tracetest::cylinderFace(1.0, -2, 2);
  const Surface sph = tracetest::sphereFace(kCentre, kRadius);
  const auto icyl = makeImplicitCylinder(Vec3::Zero(), Vec3::UnitZ(), 1.0);
  const auto isph = makeImplicitSphere(kCentre, kRadius);
  const std::vector<std::vector<TracedCurve>> all = {intersect(icyl, isph), intersect(cyl, isph),
                                                     intersect(sph, icyl), intersect(cyl, sph),
                                                     intersect(sph, cyl)};
  for (const auto& curves : all) expectOnCylinderAndSphere(curves);
  // The same curve: the same length in every pairing, and every point of one on the others.
  const double length = all[0][0].length;
  for (const auto& curves : all) EXPECT_NEAR(curves[0].length, length, 1e-7 * length);
  // Exact length by quadrature of z^2 = 0.19 + cos t over the half |t| < acos(-0.19), in
  // the regular parameter z: a point (cos t, sin t, z) with cos t = z^2 - 0.19 moves by
  // sqrt(1 + (dt/dz)^2) dz, dt/dz = 2z / sin t.
  double exact = 0;
  const int n = 200000;
  const double zmax = std::sqrt(1.19);
  for (int i = 0; i < n; ++i) {
    // Midpoint rule in z = zmax sin(w) to soften the end where sin t -> 0 is regular anyway.
    const double w0 = -M_PI / 2 + M_PI * i / n, w1 = -M_PI / 2 + M_PI * (i + 1) / n;
    const double w = 0.5 * (w0 + w1), z = zmax * std::sin(w), dz = zmax * std::cos(w) * (w1 - w0);
    const double c = z * z - 0.19, s = std::sqrt(std::max(0.0, 1 - c * c));
    exact += std::sqrt(1 + std::pow(2 * z / s, 2)) * dz;
  }
  exact *= 2;  // both halves t > 0 and t < 0
  EXPECT_NEAR(length, exact, 1e-6 * exact);
}

TEST(TraceIntersection, SpherePlaneInEveryPairing) {
  const Surface sph = tracetest::sphereFace(Vec3::Zero(), 1.0);
  const Surface pln = tracetest::planeFace(2.0, 0.3);
  const auto isph = makeImplicitSphere(Vec3::Zero(), 1.0);
  const auto ipln = makeImplicitPlane(Vec3(0, 0, 0.3), Vec3::UnitZ());
  const double radius = std::sqrt(1 - 0.09);
  for (const auto& curves : {intersect(isph, ipln), intersect(sph, ipln), intersect(pln, isph),
                             intersect(sph, pln), intersect(pln, sph)}) {
    ASSERT_EQ(curves.size(), 1u);
    EXPECT_TRUE(curves[0].closed);
    for (const Vec3& p : curves[0].points) {
      EXPECT_NEAR(p.z(), 0.3, 1e-9);
      EXPECT_NEAR(p.norm(), 1.0, 1e-9);
    }
    EXPECT_NEAR(curves[0].length, 2 * M_PI * radius, 1e-7 * radius);
  }
}

TEST(TraceIntersection, FromStartsByGradientFlow) {
  const Surface cyl = tracetest::cylinderFace(1.0, -2, 2);
  const Surface sph = tracetest::sphereFace(kCentre, kRadius);
  const auto icyl = makeImplicitCylinder(Vec3::Zero(), Vec3::UnitZ(), 1.0);
  const auto isph = makeImplicitSphere(kCentre, kRadius);
  IntersectionStart start;
  start.point = Vec3(1.3, 0.4, 0.9);  // near the curve, on neither surface
  expectOnCylinderAndSphere(intersect(icyl, isph, {}, start));
  expectOnCylinderAndSphere(intersect(cyl, isph, {}, start));
  expectOnCylinderAndSphere(intersect(cyl, sph, {}, start));
  // The initial points themselves.
  const Vec3 p = implicitInitialPoint(*icyl, *isph, Vec3(1.3, 0.4, 0.9));
  EXPECT_NEAR(std::hypot(p.x(), p.y()), 1.0, 1e-10);
  EXPECT_NEAR((p - kCentre).norm(), kRadius, 1e-10);
  VecX x(4);
  x << cyl.box().u0 + 0.1, 0.5, sph.box().u0 + 0.2, 0.3;
  const VecX y = pairInitialPoint(cyl, sph, x);
  EXPECT_LT((cyl.point(y.head<2>()) - sph.point(y.tail<2>())).norm(), 1e-10);
  EXPECT_NEAR((cyl.point(y.head<2>()) - kCentre).norm(), kRadius, 1e-10);
}

// The loop where the sphere |x - c| = R cuts the cone of height h and base radius r about the
// z axis (apex at z = h when apexTop, else at the origin), independent of the tracer: the cone
// is unrolled onto its development (an isometry: L the slant distance from the apex, psi =
// phi sin(alpha)), where the loop is star-shaped about the image of the cone point nearest to c.
// On each of n rays from there the one zero of F = |C - c|^2 - R^2 (one sign change, checked)
// is found by bisection to rounding; the polygon lengths of n, 2n and 4n such points (whose
// error is a series in 1/n^2) are extrapolated twice (Richardson). `change` is the size of the
// last correction, an error bound for `length`.
struct ConeSphereLoop {
  double length, change;
  std::vector<Vec3> points;  // on the loop, n of them
};
ConeSphereLoop coneSphereLoop(double h, double r, bool apexTop, const Vec3& c, double R, int n) {
  const double slant = std::hypot(h, r), sinA = r / slant, cosA = h / slant;
  auto cone = [&](double L, double psi) {
    const double phi = psi / sinA, rho = L * sinA;
    return Vec3(rho * std::cos(phi), rho * std::sin(phi), apexTop ? h - L * cosA : L * cosA);
  };
  // The nearest point of the generatrix at phi_c to c, in the half-plane (rho, z).
  const double phic = std::atan2(c.y(), c.x()), rhoc = std::hypot(c.x(), c.y());
  const double along = rhoc * sinA + (apexTop ? h - c.z() : c.z()) * cosA;  // projection on the generatrix
  const double Xc = along * std::cos(phic * sinA), Yc = along * std::sin(phic * sinA);
  auto point = [&](double rho, double theta) {
    const double X = Xc + rho * std::cos(theta), Y = Yc + rho * std::sin(theta);
    return cone(std::hypot(X, Y), std::atan2(Y, X));
  };
  auto F = [&](double rho, double theta) { return (point(rho, theta) - c).squaredNorm() - R * R; };
  auto polygon = [&](int m, std::vector<Vec3>* pts) {
    std::vector<Vec3> q;
    for (int i = 0; i < m; ++i) {
      const double theta = 2 * M_PI * i / m;
      // The first sign change outward (steps of R / 200), then no other one before the ray
      // turns half way round the cone (where it would come back to the loop from behind).
      EXPECT_LT(F(0, theta), 0);
      const double step = R / 200;
      double a = 0, b = step;
      while (F(b, theta) < 0 && b < 4 * R) a = b, b += step;
      EXPECT_GT(F(b, theta), 0) << "theta " << theta;
      auto phiOf = [&](double rho) {
        return std::atan2(Yc + rho * std::sin(theta), Xc + rho * std::cos(theta)) / sinA;
      };
      for (double x = b; x < 4 * R && std::abs(phiOf(x) - phic) < M_PI - 0.1; x += step)
        EXPECT_GT(F(x, theta), 0) << "not star-shaped at theta " << theta;
      for (int k = 0; k < 200 && b - a > 1e-17; ++k) {
        const double mid = 0.5 * (a + b);
        (F(mid, theta) < 0 ? a : b) = mid;
      }
      q.push_back(point(0.5 * (a + b), theta));
    }
    double sum = 0;
    for (int i = 0; i < m; ++i) sum += (q[(i + 1) % m] - q[i]).norm();
    if (pts) *pts = q;
    return sum;
  };
  ConeSphereLoop out;
  const double l1 = polygon(n, &out.points), l2 = polygon(2 * n, nullptr), l4 = polygon(4 * n, nullptr);
  const double r1 = (4 * l2 - l1) / 3, r2 = (4 * l4 - l2) / 3;
  out.length = (16 * r2 - r1) / 15;
  out.change = std::abs(out.length - r2);
  return out;
}

// Issue 16, defect 1: the cone (apex included, a clamped rational B-spline of revolution whose
// u closes on itself) against a sphere: one closed loop, not an open arc with a piece missing.
// Both orientations (apex at the top: the loop of length about 4.11 of the issue; apex at the
// origin), and the sphere turned so that one of its poles (either) lies on the loop, at four
// places.
TEST(TraceIntersection, ConeSphereLoopIsWholeOnAClampedClosedBSpline) {
  const Vec3 c(0.35, 0.65, 1.3);
  const double R = 0.8, h = 3, r = 0.7;
  for (bool apexTop : {true, false}) {
    const ConeSphereLoop truth = coneSphereLoop(h, r, apexTop, c, R, 1024);
    ASSERT_LT(truth.change, 1e-10 * truth.length);
    if (apexTop) EXPECT_NEAR(truth.length, 4.11, 0.01);
    const Surface cone = Surface::fromFace(tracetest::clampedConeFace(h, r, apexTop));
    std::vector<Vec3> axes = {Vec3::UnitZ()};
    for (int k = 0; k < 4; ++k) {
      const Vec3 onLoop = truth.points[(37 + k * truth.points.size() / 4) % truth.points.size()];
      axes.push_back(onLoop - c);  // the north pole on the loop
      axes.push_back(c - onLoop);  // the south pole
    }
    for (const Vec3& axis : axes) {
      const Surface sphere = tracetest::sphereFace(c, R, axis);
      for (int order = 0; order < 2; ++order) {
        const auto curves = order == 0 ? intersect(cone, sphere) : intersect(sphere, cone);
        ASSERT_EQ(curves.size(), 1u) << "apexTop " << apexTop << ", axis " << axis.transpose();
        EXPECT_TRUE(curves[0].closed);
        EXPECT_NEAR(curves[0].length, truth.length, 1e-6 * truth.length)
            << "apexTop " << apexTop << ", axis " << axis.transpose() << ", order " << order;
        for (const Vec3& p : curves[0].points) EXPECT_NEAR((p - c).norm(), R, 1e-9);
      }
    }
  }
}

// Issue 16, defect 2: faces that only touch give their contact points (exact to 1e-9), the
// curves where they also cross (of exact length), and nothing else.
TEST(TraceIntersection, TouchingFacesGiveTheirContactPointsAndNoSpuriousCurve) {
  using contacttest::graphFace;
  using contacttest::planeSquare;
  struct Case {
    std::string name;
    Surface a, b;
    std::vector<Vec3> points;
    int curves;
    double length;  // of all curves together
  };
  const Vec3 c(0.2, -0.1, 0.4), d = Vec3(0.3, -0.5, 0.8).normalized();
  const double R = 1.3;
  std::vector<Case> cases;
  cases.push_back({"sphere and tangent plane", tracetest::sphereFace(c, R),
                   Surface::fromFace(planeSquare(c + R * d, d, 0.6)), {c + R * d}, 0, 0});
  cases.push_back({"sphere and the plane tangent at its pole", tracetest::sphereFace(c, R),
                   Surface::fromFace(planeSquare(c + R * Vec3::UnitZ(), Vec3::UnitZ(), 0.6)),
                   {c + R * Vec3::UnitZ()}, 0, 0});
  cases.push_back({"paraboloid and tangent plane", tracetest::paraboloidFace(),
                   Surface::fromFace(planeSquare(Vec3::Zero(), Vec3::UnitZ(), 0.7)), {Vec3::Zero()}, 0, 0});
  cases.push_back({"edge touching a plane",
                   Surface::fromFace(graphFace(2, 2, 0, 1, -1, 1, [](double x, double y) { return x * x + y * y + x; })),
                   Surface::fromFace(planeSquare(Vec3::Zero(), Vec3::UnitZ(), 2)), {Vec3::Zero()}, 0, 0});
  cases.push_back({"patches meeting at two corners",
                   Surface::fromFace(graphFace(1, 1, 0, 1, 0, 1, [](double x, double y) { return x + y - 2 * x * y; })),
                   Surface::fromFace(graphFace(1, 1, 0, 1, 0, 1, [](double, double) { return 0.0; })),
                   {Vec3(0, 0, 0), Vec3(1, 1, 0)}, 0, 0});
  // Ruled: A z = xy, B z = xy + (x - 0.5)(x + y - 1.4) on [0, 0.8] x [-0.5, 0.6]: the segment
  // x = 0.5 (length 1.1 sqrt(1.25)) and B's corner (0.8, 0.6).
  cases.push_back({"ruled patches: a line and a corner",
                   Surface::fromFace(graphFace(1, 1, -1, 1, -1, 1, [](double x, double y) { return x * y; })),
                   Surface::fromFace(graphFace(2, 1, 0, 0.8, -0.5, 0.6, [](double x, double y) {
                     return x * y + (x - 0.5) * (x + y - 1.4);
                   })),
                   {Vec3(0.8, 0.6, 0.48)}, 1, 1.1 * std::sqrt(1.25)});
  // Tangent on curves, no isolated point: the saddle z = x^2 - y^2 on its tangent plane (the
  // diagonals of the plane square, crossing at the origin), and the circle x^2 + y^2 = x inside
  // z = x^2 + y^2 - x, touching the edges x = 0 and x = 1.
  cases.push_back({"saddle on its tangent plane",
                   Surface::fromFace(graphFace(2, 2, -1, 1, -1, 1, [](double x, double y) { return x * x - y * y; })),
                   Surface::fromFace(planeSquare(Vec3::Zero(), Vec3::UnitZ(), 0.7)), {}, 2, 4 * 0.7 * std::sqrt(2.0)});
  cases.push_back({"circle touching two edges",
                   Surface::fromFace(graphFace(2, 2, 0, 1, -1, 1, [](double x, double y) { return x * x + y * y - x; })),
                   Surface::fromFace(planeSquare(Vec3::Zero(), Vec3::UnitZ(), 2)), {}, 1, M_PI});
  for (const Case& k : cases) {
    SCOPED_TRACE(k.name);
    for (int order = 0; order < 2; ++order) {
      const StaticIntersection r = order == 0 ? intersectFaces(k.a, k.b) : intersectFaces(k.b, k.a);
      EXPECT_EQ(static_cast<int>(r.curves.size()), k.curves) << "order " << order;
      double length = 0;
      for (const TracedCurve& cv : r.curves) length += cv.length;
      EXPECT_NEAR(length, k.length, 1e-7 * std::max(1.0, k.length)) << "order " << order;
      ASSERT_EQ(r.points.size(), k.points.size()) << "order " << order;
      for (const Vec3& exact : k.points) {
        const ContactPoint* p = &r.points[0];
        for (const ContactPoint& q : r.points)
          if ((q.point - exact).norm() < (p->point - exact).norm()) p = &q;
        const Surface& first = order == 0 ? k.a : k.b;
        const Surface& second = order == 0 ? k.b : k.a;
        EXPECT_LT((p->point - exact).norm(), 1e-9) << exact.transpose() << ", order " << order;
        EXPECT_LT((first.point(p->uvA) - exact).norm(), 1e-9);
        EXPECT_LT((second.point(p->uvB) - exact).norm(), 1e-9);
        EXPECT_TRUE(p->isolated);
      }
      EXPECT_EQ(r.contacts.overBudget, 0);
    }
  }
}

TEST(TraceIntersection, NoSolution) {
  const auto a = makeImplicitSphere(Vec3::Zero(), 1.0);
  const auto b = makeImplicitSphere(Vec3(5, 0, 0), 1.0);
  EXPECT_TRUE(intersect(a, b).empty());
  IntersectionStart start;
  start.point = Vec3(2.5, 0, 0);
  EXPECT_THROW(intersect(a, b, {}, start), NotConverged);
  const Surface sa = tracetest::sphereFace(Vec3::Zero(), 1.0);
  const Surface sb = tracetest::sphereFace(Vec3(5, 0, 0), 1.0);
  EXPECT_TRUE(intersect(sa, sb).empty());
  EXPECT_THROW(intersect(sa, sb, {}, start), NotConverged);
  EXPECT_THROW(intersect(makeImplicitPlane(Vec3::Zero(), Vec3::UnitZ()),
                         makeImplicitPlane(Vec3::Zero(), Vec3::UnitX())),
               InvalidInput);  // unbounded, no box
}

}  // namespace
}  // namespace tracer
