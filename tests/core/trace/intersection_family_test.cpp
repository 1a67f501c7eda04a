// A static family (issue 16): random pairs with known answers, intersected whole
// (intersectFaces): every curve found (0 missed components), every isolated contact found
// (0 missed points), no spurious curve or point.
//  - sheets of separate B-spline bumps cut by a plane just below their peaks: one small loop per
//    bump (some far smaller than any sampling grid's cell), each of known length;
//  - strictly convex graphs and their tangent planes at random points (inside, on an edge, at a
//    corner), and spheres touching spheres from outside and inside: one isolated point each;
//  - planes crossing a sphere near its pole (around it, or just missing it) and a cone near its
//    apex: one loop each, of known length.
#include <gtest/gtest.h>

#include <BRepTools.hxx>
#include <BRep_Builder.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>

#include <cmath>
#include <random>
#include <string>

#include "static_faces.h"
#include "trace_test_faces.h"
#include "tracer/trace/intersection.h"

namespace tracer {
namespace {

using contacttest::Bump;
using contacttest::bumpSheetFace;
using contacttest::cubicBump;
using contacttest::graphFace;
using contacttest::planeSquare;

// The length of the loop B(s) B(t) = lambda (B = cubicBump, lambda in (0, 4/9)) in the plane:
// star-shaped about 0 (the product is log-concave), its radius on each of n rays by bisection,
// polygons of n, 2n, 4n points extrapolated twice (Richardson). Independent of the tracer.
double bumpLoopLength(double lambda, int n) {
  auto radius = [&](double theta) {
    double a = 0, b = 2;
    for (int k = 0; k < 200 && b - a > 1e-17; ++k) {
      const double m = 0.5 * (a + b);
      (cubicBump(m * std::cos(theta)) * cubicBump(m * std::sin(theta)) > lambda ? a : b) = m;
    }
    return 0.5 * (a + b);
  };
  auto polygon = [&](int m) {
    double sum = 0;
    Vec2 first, last;
    for (int i = 0; i <= m; ++i) {
      const double theta = 2 * M_PI * i / m, r = radius(theta);
      const Vec2 q(r * std::cos(theta), r * std::sin(theta));
      if (i > 0) sum += (q - last).norm();
      last = q;
    }
    return sum;
  };
  const double l1 = polygon(n), l2 = polygon(2 * n), l4 = polygon(4 * n);
  const double r1 = (4 * l2 - l1) / 3, r2 = (4 * l4 - l2) / 3;
  return (16 * r2 - r1) / 15;
}

TEST(TraceIntersectionFamily, SmallLoopsOfBumpSheets) {
  std::mt19937 rng(16);
  std::uniform_real_distribution<double> logEps(std::log(1e-5), std::log(0.5));
  // 100 x 100 bicubic cells, bumps 12 spans apart: a bump (4 spans wide) is about one cell of
  // the default 32 x 32 seed grid, and its loop down to 1/300 of a span.
  const int n = 103;
  const double c = 1;  // the plane's height
  long missed = 0, spurious = 0;
  for (int sheet = 0; sheet < 3; ++sheet) {
    std::vector<Bump> bumps;
    std::vector<double> eps;
    for (int i = 5; i < 100; i += 12)
      for (int j = 5; j < 100; j += 12) {
        if (rng() % 4) continue;
        eps.push_back(std::exp(logEps(rng)));
        bumps.push_back({i, j, c / (4.0 / 9 * (1 - eps.back()))});  // peak c / (1 - eps)
      }
    const Surface s = Surface::fromFace(bumpSheetFace(n, bumps));
    const Surface plane = Surface::fromFace(planeSquare(Vec3(50, 50, c), Vec3::UnitZ(), 51));
    for (int order = 0; order < (sheet == 0 ? 2 : 1); ++order) {
      SCOPED_TRACE("sheet " + std::to_string(sheet) + ", order " + std::to_string(order));
      const StaticIntersection r = order == 0 ? intersectFaces(s, plane) : intersectFaces(plane, s);
      EXPECT_EQ(r.points.size(), 0u);
      EXPECT_EQ(r.curves.size(), bumps.size());
      std::vector<int> hits(bumps.size(), 0);
      for (const TracedCurve& curve : r.curves) {
        EXPECT_TRUE(curve.closed);
        Vec3 mean = Vec3::Zero();
        for (const Vec3& p : curve.points) mean += p / double(curve.points.size());
        int k = -1;
        for (size_t b = 0; b < bumps.size(); ++b)
          if (std::hypot(mean.x() - (bumps[b].i - 1), mean.y() - (bumps[b].j - 1)) < 1) k = static_cast<int>(b);
        if (k < 0) {
          ++spurious;
          continue;
        }
        ++hits[k];
        const double lambda = c / bumps[k].height, truth = bumpLoopLength(lambda, 512);
        EXPECT_NEAR(curve.length, truth, 1e-6 * truth) << "eps " << eps[k];
        for (const Vec3& p : curve.points) EXPECT_NEAR(p.z(), c, 1e-9);
      }
      for (size_t b = 0; b < bumps.size(); ++b) {
        missed += hits[b] == 0;
        spurious += std::max(0, hits[b] - 1);
      }
    }
  }
  EXPECT_EQ(missed, 0);
  EXPECT_EQ(spurious, 0);
}

TEST(TraceIntersectionFamily, TangentAtAKnownPoint) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(-1, 1);
  long missed = 0, spurious = 0;
  double worst = 0;
  auto check = [&](const StaticIntersection& r, const Vec3& exact, const char* what) {
    spurious += static_cast<long>(r.curves.size());
    bool found = false;
    for (const ContactPoint& p : r.points) {
      if ((p.point - exact).norm() < 1e-6) {
        found = true;
        worst = std::max(worst, (p.point - exact).norm());
        EXPECT_TRUE(p.isolated) << what;
      } else {
        ++spurious;
      }
    }
    missed += !found;
    EXPECT_TRUE(found) << what << " at " << exact.transpose();
  };
  // Strictly convex cubic graphs (Hessian positive definite on [-1, 1]^2) and the tangent plane
  // at a point inside, on the edge x = 1, at the corner (-1, -1).
  for (int k = 0; k < 8; ++k) {
    const double a = 1 + 0.5 * u(rng), b = 0.3 * u(rng), cc = 1 + 0.5 * u(rng), d = 0.05 * u(rng), e = 0.05 * u(rng);
    auto f = [=](double x, double y) { return a * x * x + b * x * y + cc * y * y + d * x * x * x + e * y * y * y; };
    const Surface graph = Surface::fromFace(graphFace(3, 3, -1, 1, -1, 1, f));
    double x0 = 0.8 * u(rng), y0 = 0.8 * u(rng);
    if (k == 6) x0 = 1;
    if (k == 7) x0 = y0 = -1;
    const Vec3 p(x0, y0, f(x0, y0));
    const Vec3 n(-(2 * a * x0 + b * y0 + 3 * d * x0 * x0), -(b * x0 + 2 * cc * y0 + 3 * e * y0 * y0), 1);
    const Surface plane = Surface::fromFace(planeSquare(p, n.normalized(), 0.5));
    check(intersectFaces(graph, plane), p, "graph/plane");
    if (k % 2) check(intersectFaces(plane, graph), p, "plane/graph");
  }
  // Spheres touching spheres, from outside and from inside.
  for (int k = 0; k < 6; ++k) {
    const Vec3 ca(u(rng), u(rng), u(rng)), d = Vec3(u(rng), u(rng), u(rng)).normalized();
    const double ra = 1 + 0.5 * u(rng), rb = 0.3 + 0.2 * (u(rng) + 1);
    const Vec3 cb = ca + (k % 2 ? ra - rb : ra + rb) * d;
    check(intersectFaces(tracetest::sphereFace(ca, ra), tracetest::sphereFace(cb, rb)), ca + ra * d, "spheres");
  }
  // Small spheres touching a curved B-spline sheet at random points, from above and below (the
  // harness's static family found seeds near such a contact tracing tiny curves that stay
  // within the tolerance disk around it, hiding the point). The bump's curvature is below 1.5;
  // a sphere of radius 0.2 bends away faster and touches at p only.
  const Surface sheet = Surface::fromFace(bumpSheetFace(10, {{4, 4, 1.5}}));
  for (int k = 0; k < 6; ++k) {
    const Vec2 uv(3 + 1.5 * u(rng), 3 + 1.5 * u(rng));
    const SurfaceD1 d = sheet.d1(uv);
    const Vec3 n = d.normal().normalized();
    const double r = 0.2, side = k % 2 ? -1.0 : 1.0;
    check(intersectFaces(sheet, tracetest::sphereFace(d.p + side * r * n, r)), d.p, "sheet/sphere");
  }
  EXPECT_EQ(missed, 0);
  EXPECT_EQ(spurious, 0);
  EXPECT_LT(worst, 1e-9);
  std::cout << "tangent family: worst point error " << worst << "\n";
}

// Two cases of the harness's static family (tests/fuzz/static_pairs.py, seeds 9 and 37): a small
// sphere tangent to a random bumpy periodic B-spline torus at a known point. Seeds near the
// contact traced tiny curves inside the tolerance disk around it (stopping as singular, or
// dithering until their step budget ran out), and those hid the contact point.
TEST(TraceIntersectionFamily, SphereTangentToABumpyTorusGivesOnlyItsPoint) {
  struct Case {
    const char* file;
    Vec3 centre;
    double radius;
    Vec3 contact;
  };
  const Case cases[] = {
      {"static_tangent_seed9.brep", Vec3(-2.48996387777031, -1.1540874513925796, -2.5966738520749146),
       0.23828267118190605, Vec3(-2.3430387416578395, -1.2657736646521662, -2.7473981883038414)},
      {"static_tangent_seed37.brep", Vec3(-0.9179966161171403, -1.0974270507381114, -1.3030010692354772),
       0.20089343684082397, Vec3(-1.0249574725991768, -0.9859934666236958, -1.1745483367703295)}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.file);
    TopoDS_Shape shape;
    BRep_Builder builder;
    ASSERT_TRUE(BRepTools::Read(shape, (std::string(TRACER_TEST_DATA) + "/" + c.file).c_str(), builder));
    TopExp_Explorer it(shape, TopAbs_FACE);
    ASSERT_TRUE(it.More());
    const Surface torus = Surface::fromFace(TopoDS::Face(it.Current()));
    const StaticIntersection r = intersectFaces(torus, tracetest::sphereFace(c.centre, c.radius));
    EXPECT_TRUE(r.curves.empty()) << r.curves.size() << " curves";
    ASSERT_EQ(r.points.size(), 1u);
    EXPECT_LT((r.points[0].point - c.contact).norm(), 1e-9);
  }
}

TEST(TraceIntersectionFamily, CrossingNearAPoleOrAnApex) {
  const Vec3 c(0.1, 0.2, -0.3);
  const double R = 1.2;
  const Surface sphere = tracetest::sphereFace(c, R);
  long missed = 0, spurious = 0;
  auto check = [&](const std::vector<TracedCurve>& curves, double truth, const std::string& what) {
    if (curves.empty()) ++missed;
    spurious += std::max<long>(0, static_cast<long>(curves.size()) - 1);
    if (curves.size() != 1) {
      ADD_FAILURE() << what << ": " << curves.size() << " curves";
      return;
    }
    EXPECT_TRUE(curves[0].closed) << what;
    EXPECT_NEAR(curves[0].length, truth, 1e-6 * truth) << what;
  };
  // Around the north pole: z = c_z + R - eps, a circle of radius sqrt(2 R eps - eps^2).
  for (double eps : {1e-2, 1e-4, 1e-6}) {
    const Surface plane = Surface::fromFace(planeSquare(c + Vec3(0, 0, R - eps), Vec3::UnitZ(), 0.5));
    const double r = std::sqrt(2 * R * eps - eps * eps);
    check(intersectFaces(sphere, plane).curves, 2 * M_PI * r, "around the pole, eps " + std::to_string(eps));
    check(intersectFaces(plane, sphere).curves, 2 * M_PI * r, "around the pole (plane first), eps " + std::to_string(eps));
  }
  // Just missing the south pole: a cap of angular radius rho about a direction delta + rho from
  // the pole.
  for (double delta : {1e-2, 1e-4}) {
    const double rho = 0.3, theta = rho + delta;
    const Vec3 n(std::sin(theta), 0, -std::cos(theta));
    const Surface plane = Surface::fromFace(planeSquare(c + R * std::cos(rho) * n, n, 1));
    check(intersectFaces(sphere, plane).curves, 2 * M_PI * R * std::sin(rho), "by the pole, delta " + std::to_string(delta));
  }
  // Near a cone's apex (apex at the origin, z up, radius 0.7 at z = 3): the plane through (0, 0,
  // delta) with normal (sin phi, 0, cos phi) cuts an ellipse round the axis; its length by the
  // trapezoidal rule on z(azimuth) (spectrally accurate for the smooth periodic integrand).
  const Surface cone = Surface::fromFace(tracetest::clampedConeFace(3, 0.7, false));
  const double k = 0.7 / 3;
  for (double delta : {1e-2, 1e-3})
    for (double phi : {0.0, 0.4}) {
      auto point = [&](double a) {
        const double z = delta * std::cos(phi) / (k * std::sin(phi) * std::cos(a) + std::cos(phi));
        return Vec3(k * z * std::cos(a), k * z * std::sin(a), z);
      };
      double truth = 0;
      const int m = 20000;
      for (int i = 0; i < m; ++i) truth += (point(2 * M_PI * (i + 1) / m) - point(2 * M_PI * i / m)).norm();
      const Vec3 n(std::sin(phi), 0, std::cos(phi));
      const Surface plane = Surface::fromFace(planeSquare(Vec3(0, 0, delta), n, 0.5));
      check(intersectFaces(cone, plane).curves, truth,
            "near the apex, delta " + std::to_string(delta) + ", phi " + std::to_string(phi));
    }
  EXPECT_EQ(missed, 0);
  EXPECT_EQ(spurious, 0);
}

}  // namespace
}  // namespace tracer
