// Tests of the boundary model (boundary.h): which iso-lines of a face's box are boundaries
// (not seams, not poles), the corners, and faces trimmed inside their box.
#include "tracer/geometry/boundary.h"

#include <gtest/gtest.h>

#include <BRepBuilderAPI_MakeEdge.hxx>
#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepBuilderAPI_MakeWire.hxx>
#include <BRepPrimAPI_MakeBox.hxx>
#include <Geom_CylindricalSurface.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <cmath>
#include <gp_Circ.hxx>
#include <gp_Pln.hxx>

#include "scenarios.h"

namespace tracer {
namespace {

std::vector<std::string> names(const Surface& s) {
  std::vector<std::string> r;
  for (const BoundaryCurve& c : boundaryCurves(s)) r.push_back(c.name);
  return r;
}

TEST(GeometryBoundary, ClosedFacesHaveNone) {
  const Surface sphere = Surface::fromFace(scenarios::makeSphereFace(Vec3::Zero(), 1));
  EXPECT_TRUE(boundaryCurves(sphere).empty());  // a seam and two poles
  EXPECT_TRUE(boundaryVertices(sphere).empty());
  const Surface torus =
      Surface::fromFace(scenarios::makeTorusFace(Vec3::Zero(), Vec3(0, 0, 1), 2, 0.5));
  EXPECT_TRUE(boundaryCurves(torus).empty());
}

TEST(GeometryBoundary, PatchesHaveTheirBoxEdges) {
  Handle(Geom_CylindricalSurface) cyl =
      new Geom_CylindricalSurface(gp_Ax3(gp::Origin(), gp::DZ(), gp::DX()), 1.0);
  // A full cylinder: the seam is no boundary, the two rims are.
  const Surface full =
      Surface::fromFace(BRepBuilderAPI_MakeFace(cyl, 0, 2 * M_PI, 0, 1, 1e-9).Face());
  EXPECT_EQ(names(full), (std::vector<std::string>{"v0", "v1"}));
  EXPECT_TRUE(boundaryVertices(full).empty());
  // A patch: four edges and four corners; inward normals point into the box.
  const Surface patch = Surface::fromFace(BRepBuilderAPI_MakeFace(cyl, 0, 1, 0, 1, 1e-9).Face());
  EXPECT_EQ(names(patch), (std::vector<std::string>{"u0", "u1", "v0", "v1"}));
  const ParamBox& b = patch.box();
  const Vec2 mid(0.5 * (b.u0 + b.u1), 0.5 * (b.v0 + b.v1));
  for (const BoundaryCurve& c : boundaryCurves(patch)) {
    const Vec2 on = c.point(0.5 * (c.w0 + c.w1));
    EXPECT_GT((mid - on).dot(c.inward(0.5 * (c.w0 + c.w1))), 0) << c.name;
    EXPECT_EQ(on[c.dir], c.value);
    EXPECT_TRUE(patch.contains(on));
  }
  const std::vector<BoundaryVertex> vs = boundaryVertices(patch);
  ASSERT_EQ(vs.size(), 4u);
  for (const BoundaryVertex& v : vs) {
    for (int i = 0; i < 2; ++i) {
      EXPECT_TRUE(patch.contains(v.s + 1e-3 * v.along[i])) << v.name;
      EXPECT_FALSE(patch.contains(v.s - 1e-3 * v.along[i])) << v.name;
    }
  }
}

TEST(GeometryBoundary, FacesTrimmedInsideTheirBoxAreFlagged) {
  BRepPrimAPI_MakeBox box(2, 2, 2);
  for (TopExp_Explorer it(box.Shape(), TopAbs_FACE); it.More(); it.Next())
    EXPECT_FALSE(Surface::fromFace(TopoDS::Face(it.Current())).trimmedInside());
  // A square, and the same square with a circular hole.
  const TopoDS_Face square = scenarios::makeSquarePlaneFace(1, 0);
  const TopoDS_Face holed = scenarios::makeHoledSquareFace(1, 0.3);
  EXPECT_FALSE(Surface::fromFace(square).trimmedInside());
  EXPECT_TRUE(Surface::fromFace(holed).trimmedInside());
}

}  // namespace
}  // namespace tracer
