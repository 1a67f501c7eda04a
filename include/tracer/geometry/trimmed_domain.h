// The domain of a face trimmed inside its UV box: the region of the parameter plane bounded by
// the face's wires (their pcurves), as opposed to the whole box (paper §5.1, FORMULATION §6).
//
// Every edge of the face that is neither a seam nor degenerate (a pole) is a boundary edge:
// a curve s = c(w), w in [w0, w1], in the parameters of the face's B-spline (Surface). For
// B-spline and plane faces that is the face's own pcurve; for other analytic faces, whose
// B-spline parametrisation differs from the face's (surface.h), it is the pcurve carried over
// point by point and fitted again (piecewise_fit.h) within 1e-11 of the box's size.
//
// Inside test: the parity of crossings of a ray with the wires' polygons (seam edges included,
// so that a periodic face's wire is a closed polygon), and, within a band of the boundary
// around the polygons' chord error, the exact side of the nearest boundary edge.
//
// Limit: an end point that reaches the end of an edge at a vertex shared with a seam edge
// (a boundary edge that runs on across the seam) is not carried over to the next edge.
#pragma once

#include <Geom2d_Curve.hxx>
#include <TopoDS_Face.hxx>

#include <string>
#include <vector>

#include "tracer/core/types.h"

namespace tracer {

class Surface;

// One boundary edge: s = c(w) in the B-spline's parameters.
struct TrimEdge {
  Handle(Geom2d_Curve) curve;  // defined on [w0, w1]
  double w0 = 0, w1 = 1;
  bool closed = false;    // the edge alone closes its wire (a circle): w wraps with period w1 - w0
  double side = 1;        // +1: the domain lies to the left of dc/dw, -1: to its right
  std::string name;       // "edge3": the face's third edge (FreeCAD's face.Edges[2])
  std::vector<Vec2> polygon;   // c at polygonW, dense enough for chord errors below the band
  std::vector<double> polygonW;
  Vec2 boxLo = Vec2::Zero(), boxHi = Vec2::Zero();  // the polygon's bounding box
  // Bounding boxes of runs of kChunk consecutive polygon sides (run j: sides j kChunk ...), so
  // that the nearest-side search skips the runs no nearer than the best side so far.
  static constexpr size_t kChunk = 16;
  std::vector<Vec2> chunkLo, chunkHi;

  double wrapParameter(double w) const;
  Vec2 point(double w) const;
  Vec2 tangent(double w) const;  // dc/dw
  Vec2 second(double w) const;   // d2c/dw2
  // Unit normal in the parameter plane pointing into the domain.
  Vec2 inward(double w) const;
  // The parameter of the point of the edge nearest to s (Newton from the nearest polygon
  // vertex), clamped to [w0, w1] unless the edge is closed.
  double project(const Vec2& s) const;
  // The same by Newton from the parameter w.
  double projectFrom(const Vec2& s, double w) const;
};

// A vertex between two consecutive boundary edges of a wire.
struct TrimVertex {
  int edges[2] = {-1, -1};  // the edge ending here (edges[0]) and the one starting here
  double w[2] = {0, 0};     // the vertex's parameter on each edge
  Vec2 s = Vec2::Zero();
};

class TrimmedDomain {
 public:
  // The domain of `face` on `surface` (the face converted by Surface::fromFace).
  TrimmedDomain(const TopoDS_Face& face, const Surface& surface);

  const std::vector<TrimEdge>& edges() const { return edges_; }
  const std::vector<TrimVertex>& vertices() const { return vertices_; }

  // True if s (wrapped into the box) lies in the domain, or within `slack` (in parameters)
  // of it. Points within 1e-12 of the box's diagonal from an edge are on it, so inside: end
  // points solved onto an edge are.
  bool contains(const Vec2& s, double slack = 0) const;
  // The boundary edge nearest to s and the parameter of its nearest point; -1 if none.
  int nearestEdge(const Vec2& s, double& w, double& distance) const;

  // Where the parameter chord from a to b first crosses each boundary edge's polygon: the
  // fraction along the chord and the edge parameter there, nearest first.
  struct ChordCrossing {
    int edge = -1;
    double fraction = 0, w = 0;
  };
  std::vector<ChordCrossing> chordCrossings(const Vec2& a, const Vec2& b) const;

 private:
  bool parityInside(const Vec2& s) const;
  // The boundary edge whose polygon is nearest to s, the polygon's distance and the edge
  // parameter there (interpolated); -1 if none.
  int nearestPolygon(const Vec2& s, double& w, double& distance) const;

  std::vector<TrimEdge> edges_;            // boundary edges only
  std::vector<std::vector<Vec2>> rings_;   // every edge's polygon, seams included (parity)
  // The sides of rings_ by bands of the second parameter: band b holds every side whose range
  // of it meets the band (as pairs of end points). The parity test reads one band only: the
  // sides a horizontal ray can cross (the crossings' count, hence the answer, is the same).
  void buildBands();
  std::vector<std::vector<std::pair<Vec2, Vec2>>> bands_;
  double bandLo_ = 0, bandStep_ = 1;
  int bandOf(double y) const;
  std::vector<TrimVertex> vertices_;
  double band_ = 0;                        // below this distance the exact side decides
  double onEdge_ = 0;                      // points this close to an edge are on it (inside)
  double periods_[2] = {0, 0};             // 0: not periodic
  double lower_[2] = {0, 0};
};

}  // namespace tracer
