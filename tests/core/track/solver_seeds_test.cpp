// The seeding's backup where OCCT's IntSS fails: the spherical corner face of a filleted box
// (its B-spline has a pole on its boundary), cut by planes. Checked against the exact section:
// every sample on the corner's sphere and on the plane.
#include "tracer/track/solver_seeds.h"

#include <gtest/gtest.h>

#include <BRepFilletAPI_MakeFillet.hxx>
#include <BRepPrimAPI_MakeBox.hxx>
#include <BRep_Tool.hxx>
#include <GeomAdaptor_Surface.hxx>
#include <TopExp.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopoDS.hxx>

#include "scenarios.h"
#include "tracer/track/seed.h"

namespace tracer {
namespace {

TEST(SolverSeeds, FilletCornerIsSeededWhereIntSSFails) {
  BRepPrimAPI_MakeBox box(2, 2, 2);
  BRepFilletAPI_MakeFillet mk(box.Shape());
  TopTools_IndexedMapOfShape boxEdges;
  TopExp::MapShapes(box.Shape(), TopAbs_EDGE, boxEdges);
  for (int i = 1; i <= boxEdges.Extent(); ++i) mk.Add(0.3, TopoDS::Edge(boxEdges(i)));
  TopTools_IndexedMapOfShape faces;
  TopExp::MapShapes(mk.Shape(), TopAbs_FACE, faces);
  // The corner at the origin: the sphere of radius 0.3 about (0.3, 0.3, 0.3).
  TopoDS_Face corner;
  for (int i = 1; i <= faces.Extent(); ++i) {
    const TopoDS_Face f = TopoDS::Face(faces(i));
    GeomAdaptor_Surface s(BRep_Tool::Surface(f));
    if (s.GetType() == GeomAbs_Sphere && s.Sphere().Location().Distance(gp_Pnt(0.3, 0.3, 0.3)) < 1e-9) corner = f;
  }
  ASSERT_FALSE(corner.IsNull());
  const auto a = std::make_shared<DeformingSurface>(Surface::fromFace(corner), makeStaticField());
  // The plane x + y + z = h just past its tangency with the corner (h0 = 0.9 - 0.3 sqrt 3): the
  // circle about the corner's middle point, its centre d = (0.9 - h) / sqrt 3 = 0.271 from the
  // sphere's, of angular radius acos(d / 0.3) = 25.4 degrees, inside the octant (whose edges are
  // 35.3 degrees from its middle): one closed loop.
  const double h = 0.9 - 0.3 * std::sqrt(3.0) + 0.05;
  // A tilted plane face through (h/3)(1, 1, 1) with normal (1, 1, 1).
  const TopoDS_Face flat = scenarios::makeRectPlaneFace(-1, 1, -1, 1, 0);
  gp_Trsf tr;
  tr.SetTransformation(gp_Ax3(gp_Pnt(h / 3, h / 3, h / 3), gp_Dir(1, 1, 1)), gp_Ax3());
  const TopoDS_Face tilted = TopoDS::Face(flat.Moved(TopLoc_Location(tr)));
  const auto b = std::make_shared<DeformingSurface>(Surface::fromFace(tilted), makeStaticField());
  const IntersectionPair pair(a, b);
  MarchOptions march;
  march.spacing.maxSpacing = 0.02;
  march.spacing.minSpacing = 0.002;
  march.tolerance = 1e-8;
  SeedReport rep;
  const std::vector<Loop> loops = seedLoops(pair, 0, march, tracer::SeedOptions(), &rep);
  EXPECT_TRUE(rep.intssFailed);  // what this test is about: IntSS raises on this face
  EXPECT_TRUE(rep.solverBackup);
  EXPECT_TRUE(rep.complete());
  ASSERT_EQ(loops.size(), 1u);
  EXPECT_TRUE(loops[0].closed);
  const Vec3 centre(0.3, 0.3, 0.3), n = Vec3::Ones().normalized();
  for (const Sample& q : loops[0].samples) {
    EXPECT_NEAR((q.p - centre).norm(), 0.3, 1e-7);
    EXPECT_NEAR(q.p.dot(n), h / std::sqrt(3.0), 1e-7);
  }
  EXPECT_FALSE(solverSeeds(pair, 0, 1e-8).empty());
}

}  // namespace
}  // namespace tracer
