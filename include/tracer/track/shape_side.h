// One side of a whole-shape intersection (shape_tracker.h): a shape (solid, shell, compound or
// a compound of loose faces), its faces as deforming surfaces, and the topology that joins the
// faces' curves into wires: which edges bound which faces.
//
// Faces are numbered as TopExp::MapShapes(shape, TopAbs_FACE) numbers them, which is FreeCAD's
// shape.Faces order (face i is shape.Faces[i]); edges likewise (edge i is shape.Edges[i]).
// Edges are compared by TopoDS_Shape::IsSame, so faces share an edge only where the shape's
// topology says so (the faces of one solid, shell or of a compound made of one solid's faces);
// loose faces that merely touch share none.
//
// Geometry is taken at rest (t = 0 of X(s, t) = x(s) + t U(s)): a sample with parameters s on
// a face lies at x(s) at rest wherever it is at time t, so an end point's rest point tells which
// edge it lies on whatever the fields.
#pragma once

#include <Geom_Curve.hxx>
#include <TopoDS_Edge.hxx>
#include <TopoDS_Face.hxx>
#include <TopoDS_Shape.hxx>

#include <memory>
#include <string>
#include <vector>

#include "tracer/geometry/deforming_surface.h"

namespace tracer {

// An axis-aligned box; empty while lo > hi.
struct Box3 {
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  bool empty() const { return (lo.array() > hi.array()).any(); }
  void add(const Vec3& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  void add(const Box3& b) {
    if (b.empty()) return;
    add(b.lo);
    add(b.hi);
  }
  Box3 enlarged(double d) const {
    Box3 b = *this;
    if (!empty()) b.lo.array() -= d, b.hi.array() += d;
    return b;
  }
  bool meets(const Box3& b) const {
    return !empty() && !b.empty() && (lo.array() <= b.hi.array()).all() && (b.lo.array() <= hi.array()).all();
  }
  bool contains(const Vec3& p) const { return (lo.array() <= p.array()).all() && (p.array() <= hi.array()).all(); }
};

// One edge of the shape, at rest.
struct ShapeEdge {
  TopoDS_Edge edge;
  Handle(Geom_Curve) curve;  // its 3D curve, located; null for a degenerate edge (a pole)
  double first = 0, last = 0;
  double tolerance = 0;      // BRep_Tool::Tolerance: how far the faces' pcurves may stray from it
  Box3 box;                  // of the curve on [first, last], enlarged by the tolerance
  std::vector<int> faces;    // the faces it bounds (one: a free edge; two: shared); seams once
  int index = 0;             // shape.Edges[index]
  // Distance from p to the curve on [first, last] (its end points included).
  double distance(const Vec3& p) const;
};

class ShapeSide {
 public:
  // @param[in] shape     any shape holding faces
  // @param[in] surfaces  one deforming surface per face of `shape`, in its face order (each
  //                      made from that face: Surface::fromFace and the side's field)
  // Throws InvalidInput for a shape without faces or a surface count that differs.
  ShapeSide(const TopoDS_Shape& shape, std::vector<std::shared_ptr<const DeformingSurface>> surfaces);

  // The faces of a shape in its face order (shape.Faces).
  static std::vector<TopoDS_Face> facesOf(const TopoDS_Shape& shape);

  const TopoDS_Shape& shape() const { return shape_; }
  int faceCount() const { return static_cast<int>(faces_.size()); }
  const TopoDS_Face& face(int i) const { return faces_[i]; }
  const std::shared_ptr<const DeformingSurface>& surface(int i) const { return surfaces_[i]; }
  const std::vector<ShapeEdge>& edges() const { return edges_; }
  // Indices into edges() of face i's edges (seams and degenerate edges left out).
  const std::vector<int>& faceEdges(int i) const { return faceEdges_[i]; }
  // The edges of face `face` that pass within `slack` (plus the edge's own tolerance) of the
  // rest point p.
  std::vector<int> edgesAt(int face, const Vec3& p, double slack) const;
  // The faces' size: the diagonal of the shape's rest box.
  double size() const { return size_; }

 private:
  TopoDS_Shape shape_;
  std::vector<TopoDS_Face> faces_;
  std::vector<std::shared_ptr<const DeformingSurface>> surfaces_;
  std::vector<ShapeEdge> edges_;
  std::vector<std::vector<int>> faceEdges_;
  double size_ = 0;
};

}  // namespace tracer
