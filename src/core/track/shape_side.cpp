#include "tracer/track/shape_side.h"

#include <BRepBndLib.hxx>
#include <BRep_Tool.hxx>
#include <Bnd_Box.hxx>
#include <GeomAPI_ProjectPointOnCurve.hxx>
#include <TopExp.hxx>
#include <TopTools_IndexedDataMapOfShapeListOfShape.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopTools_ListOfShape.hxx>
#include <TopoDS.hxx>
#include <gp_Pnt.hxx>

#include <algorithm>
#include <cmath>

#include "tracer/core/error.h"

namespace tracer {
double ShapeEdge::distance(const Vec3& p) const {
  if (curve.IsNull()) return 1e300;
  const gp_Pnt P(p.x(), p.y(), p.z());
  double d = std::min(P.Distance(curve->Value(first)), P.Distance(curve->Value(last)));
  GeomAPI_ProjectPointOnCurve proj(P, curve, first, last);
  if (proj.NbPoints() > 0) d = std::min(d, proj.LowerDistance());
  return d;
}

std::vector<TopoDS_Face> ShapeSide::facesOf(const TopoDS_Shape& shape) {
  TopTools_IndexedMapOfShape map;
  if (!shape.IsNull()) TopExp::MapShapes(shape, TopAbs_FACE, map);
  std::vector<TopoDS_Face> out;
  for (int i = 1; i <= map.Extent(); ++i) out.push_back(TopoDS::Face(map(i)));
  return out;
}

ShapeSide::ShapeSide(const TopoDS_Shape& shape, std::vector<std::shared_ptr<const DeformingSurface>> surfaces)
    : shape_(shape), faces_(facesOf(shape)), surfaces_(std::move(surfaces)) {
  if (faces_.empty()) throw InvalidInput("shape: it holds no face");
  if (surfaces_.size() != faces_.size())
    throw InvalidInput("shape: " + std::to_string(surfaces_.size()) + " surfaces given for " +
                       std::to_string(faces_.size()) + " faces");
  for (const auto& s : surfaces_)
    if (!s) throw InvalidInput("shape: a face's surface is null");

  TopTools_IndexedMapOfShape faceMap, edgeMap;
  TopExp::MapShapes(shape_, TopAbs_FACE, faceMap);
  TopExp::MapShapes(shape_, TopAbs_EDGE, edgeMap);
  TopTools_IndexedDataMapOfShapeListOfShape ancestors;
  TopExp::MapShapesAndAncestors(shape_, TopAbs_EDGE, TopAbs_FACE, ancestors);
  faceEdges_.resize(faces_.size());
  Box3 all;
  for (int i = 1; i <= edgeMap.Extent(); ++i) {
    ShapeEdge e;
    e.edge = TopoDS::Edge(edgeMap(i));
    e.index = i - 1;
    e.tolerance = BRep_Tool::Tolerance(e.edge);
    if (!BRep_Tool::Degenerated(e.edge)) e.curve = BRep_Tool::Curve(e.edge, e.first, e.last);
    if (!e.curve.IsNull()) {
      Bnd_Box b;
      BRepBndLib::Add(e.edge, b, false);
      if (!b.IsVoid()) {
        double x0, y0, z0, x1, y1, z1;
        b.Get(x0, y0, z0, x1, y1, z1);
        e.box.add(Vec3(x0, y0, z0));
        e.box.add(Vec3(x1, y1, z1));
        e.box = e.box.enlarged(e.tolerance);
        all.add(e.box);
      }
    }
    if (ancestors.Contains(e.edge)) {
      for (TopTools_ListOfShape::Iterator it(ancestors.FindFromKey(e.edge)); it.More(); it.Next()) {
        const int f = faceMap.FindIndex(it.Value()) - 1;
        if (f < 0 || std::find(e.faces.begin(), e.faces.end(), f) != e.faces.end()) continue;
        // A seam (the edge closes the face on itself) or a pole bounds nothing.
        if (e.curve.IsNull() || BRep_Tool::IsClosed(e.edge, faces_[f])) continue;
        e.faces.push_back(f);
        faceEdges_[f].push_back(e.index);
      }
    }
    edges_.push_back(std::move(e));
  }
  for (const auto& s : surfaces_) size_ = std::max(size_, s->base().size());
  if (!all.empty()) size_ = std::max(size_, (all.hi - all.lo).norm());
  if (!(size_ > 0)) size_ = 1;
}

std::vector<int> ShapeSide::edgesAt(int face, const Vec3& p, double slack) const {
  std::vector<int> out;
  for (int k : faceEdges_[face]) {
    const ShapeEdge& e = edges_[k];
    if (!e.box.enlarged(slack).contains(p)) continue;
    if (e.distance(p) <= slack + e.tolerance) out.push_back(k);
  }
  return out;
}

}  // namespace tracer
