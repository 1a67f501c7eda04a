// The domain of a face trimmed inside its UV box: inside tests against the analytic region,
// boundary edges, their inward normals and the vertices between them.
#include <gtest/gtest.h>
#include <BRepTopAdaptor_FClass2d.hxx>
#include <BRepTools.hxx>
#include <BRep_Builder.hxx>
#include <BRep_Tool.hxx>
#include <GeomAPI_ProjectPointOnSurf.hxx>
#include <TopExp_Explorer.hxx>
#include <optional>
#include <random>
#include <string>

#include <BRepBuilderAPI_MakeEdge.hxx>
#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepBuilderAPI_MakeWire.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Wire.hxx>
#include <cmath>
#include <gp_Circ.hxx>
#include <gp_Pln.hxx>

#include "scenarios.h"
#include "tracer/geometry/boundary.h"
#include "tracer/geometry/surface.h"

namespace tracer {
namespace {

TopoDS_Face holedSquare() { return scenarios::makeHoledSquareFace(1, 0.3); }

TEST(GeometryTrimmedDomain, HoledSquareInsideTestMatchesTheRegion) {
  const Surface s = Surface::fromFace(holedSquare());
  ASSERT_NE(s.trimmed(), nullptr);
  // Plane parameters are the plane's coordinates.
  auto exact = [](const Vec2& p) {
    return std::abs(p.x()) <= 1 && std::abs(p.y()) <= 1 && p.norm() >= 0.3;
  };
  int checked = 0;
  for (int i = -60; i <= 60; ++i) {
    for (int j = -60; j <= 60; ++j) {
      const Vec2 p(i / 55.0, j / 55.0 + 0.0031);
      if (std::abs(p.norm() - 0.3) < 1e-9) continue;
      EXPECT_EQ(s.contains(p), exact(p)) << p.transpose();
      ++checked;
    }
  }
  EXPECT_GT(checked, 14000);
  // Right at the hole's edge, far below the polygons' chord error: the exact side decides.
  for (int k = 0; k < 16; ++k) {
    const double a = 0.37 + k * 2 * M_PI / 16;
    const Vec2 e(std::cos(a), std::sin(a));
    EXPECT_TRUE(s.contains((0.3 + 1e-10) * e)) << k;
    EXPECT_FALSE(s.contains((0.3 - 1e-10) * e)) << k;
    EXPECT_TRUE(s.contains((0.3 - 1e-10) * e, 1e-9)) << k;  // within the slack
  }
}

TEST(GeometryTrimmedDomain, EdgesNormalsAndVertices) {
  const Surface s = Surface::fromFace(holedSquare());
  const std::vector<BoundaryCurve> curves = boundaryCurves(s);
  ASSERT_EQ(curves.size(), 5u);  // four sides and the hole
  int closed = 0;
  for (const BoundaryCurve& c : curves) {
    EXPECT_FALSE(c.iso());
    EXPECT_EQ(c.name.rfind("edge", 0), 0u) << c.name;
    closed += c.periodic ? 1 : 0;
    for (int k = 1; k < 8; ++k) {
      const double w = c.w0 + (c.w1 - c.w0) * k / 8;
      const Vec2 p = c.point(w), n = c.inward(w);
      EXPECT_NEAR(n.norm(), 1, 1e-12);
      EXPECT_NEAR(n.dot(c.tangent(w)), 0, 1e-12);
      EXPECT_TRUE(s.contains(p + 1e-4 * n)) << c.name;
      EXPECT_FALSE(s.contains(p - 1e-4 * n)) << c.name;
      EXPECT_NEAR(c.parameterOf(p + 1e-3 * n), w, 1e-9) << c.name;
      // c'' against a central difference of c'.
      const double h = 1e-5 * (c.w1 - c.w0);
      const Vec2 fd = (c.tangent(w + h) - c.tangent(w - h)) / (2 * h);
      EXPECT_NEAR((fd - c.second(w)).norm(), 0, 1e-6 * (1 + c.second(w).norm()));
    }
  }
  EXPECT_EQ(closed, 1);  // the hole's circle wraps
  // The square's four corners, each between two sides; along[] runs into both sides.
  const std::vector<BoundaryVertex> vs = boundaryVertices(s);
  ASSERT_EQ(vs.size(), 4u);
  for (const BoundaryVertex& v : vs) {
    EXPECT_NEAR(std::abs(v.s.x()), 1, 1e-12);
    EXPECT_NEAR(std::abs(v.s.y()), 1, 1e-12);
    for (int i = 0; i < 2; ++i) {
      const BoundaryCurve& c = curves[v.curves[i] - 4];
      EXPECT_NEAR((c.point(v.w[i]) - v.s).norm(), 0, 1e-12) << v.name;
      EXPECT_TRUE(s.contains(v.s + 1e-3 * v.along[i], 1e-12)) << v.name;
      // along[i] is the unit tangent of the side, pointing away from the corner.
      EXPECT_NEAR(std::abs(v.along[i].dot(c.tangent(v.w[i]).normalized())), 1, 1e-12);
      EXPECT_TRUE(c.covers(c.parameterOf(v.s + 1e-3 * v.along[i]))) << v.name;
    }
  }
}

// A face of a boolean body (the fuzz harness's body_face seed 3): a sphere cut so that a
// trimming edge runs along a meridian from the pole. On the sphere's B-spline the pole row's
// angle is arbitrary, and the edge's located parameters jumped there: the face could not be
// built. Its inside test now agrees with OCCT's classifier of the face itself.
TEST(GeometryTrimmedDomain, EdgeFromASpherePoleOfABooleanBody) {
  TopoDS_Shape shape;
  BRep_Builder builder;
  ASSERT_TRUE(BRepTools::Read(shape, (std::string(TRACER_TEST_DATA) + "/body_face_pole_edge.brep").c_str(), builder));
  TopExp_Explorer it(shape, TopAbs_FACE);
  ASSERT_TRUE(it.More());
  const TopoDS_Face face = TopoDS::Face(it.Current());
  std::optional<Surface> built;
  ASSERT_NO_THROW(built.emplace(Surface::fromFace(face)));
  const Surface& s = *built;
  const Handle(Geom_Surface) own = BRep_Tool::Surface(face);
  GeomAPI_ProjectPointOnSurf project;
  double u0, u1, v0, v1;
  own->Bounds(u0, u1, v0, v1);
  project.Init(own, u0, u1, v0, v1);
  BRepTopAdaptor_FClass2d classify(face, 1e-9);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> f(0, 1);
  int compared = 0, mismatched = 0;
  for (int k = 0; k < 600; ++k) {
    const Vec2 uv(s.box().u0 + f(rng) * s.box().extent(0), s.box().v0 + f(rng) * s.box().extent(1));
    const Vec3 p = s.point(uv);
    project.Perform(gp_Pnt(p.x(), p.y(), p.z()));
    ASSERT_TRUE(project.IsDone() && project.NbPoints() > 0);
    double a, b;
    project.LowerDistanceParameters(a, b);
    const TopAbs_State state = classify.Perform(gp_Pnt2d(a, b));
    if (state == TopAbs_ON) continue;
    // Away from the boundary only (a classifier's tolerance band is not the question here).
    if (s.contains(uv, 1e-6) != s.contains(uv, -1e-6)) continue;
    ++compared;
    mismatched += s.contains(uv) != (state == TopAbs_IN);
  }
  EXPECT_GT(compared, 400);
  EXPECT_EQ(mismatched, 0);
}

}  // namespace
}  // namespace tracer
