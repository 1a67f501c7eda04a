// The boundary of a face's parameter domain, as the tracker sees it: the iso-lines of its
// parameter box that are neither periodic seams nor poles (paper §5.1, FORMULATION §6).
//
// Curve k = 2 dir + end is the iso-line s_dir = lower (end 0) or upper (end 1) bound of the
// box; it runs along the other direction, whose coordinate is the curve parameter w.
// Names: "u0", "u1" (s0 fixed), "v0", "v1" (s1 fixed).
//
// A face trimmed inside its box (Surface::trimmed(): a plane with a hole, a face whose outer
// wire is not its box) has its boundary edges instead: curve k = 4 + i is edge i of the
// trimmed domain, a pcurve s = c(w), named after the face's edge ("edge3": face.Edges[2]).
// Faces of boxes and of edge fillets on boxes are their boxes.
#pragma once

#include <string>
#include <vector>

#include "tracer/geometry/surface.h"

namespace tracer {

struct BoundaryCurve {
  int index = 0;          // 2 dir + end for an iso-line; 4 + edge for a trimming edge
  // Iso-lines only: s_dir = value is fixed, s_{1-dir} = w runs.
  int dir = 0;
  int end = 0;            // 0: the lower bound, 1: the upper bound
  double value = 0;       // the bound
  const TrimEdge* trim = nullptr;  // a trimming edge (owned by the surface's domain), or null
  double w0 = 0, w1 = 1;  // range of the curve parameter w
  bool periodic = false;  // w wraps (an iso-line across a periodic direction, a circular edge)
  std::string name;       // "u0", "u1", "v0", "v1", or "edge3"
  bool iso() const { return trim == nullptr; }
  int running() const { return 1 - dir; }  // iso-lines only
  // The point c(w) in the surface's parameters.
  Vec2 point(double w) const;
  // dc/dw (iso-lines: the unit vector of the running direction) and d2c/dw2.
  Vec2 tangent(double w) const;
  Vec2 second(double w) const;
  // Unit normal in the parameter plane at c(w) pointing into the domain.
  Vec2 inward(double w) const;
  // The parameter of the curve's point nearest to s (for a point on the curve: its w).
  double parameterOf(const Vec2& s) const;
  // True if w lies on the curve: in [w0, w1], or anywhere for a periodic curve.
  bool covers(double w, double slack = 0) const;
};

// The name of boundary curve `index` of `surface` ("u0", "u1", "v0", "v1", "edge3").
std::string boundaryName(const Surface& surface, int index);

// The boundary curves of a surface (none for a closed surface such as a sphere or a torus).
std::vector<BoundaryCurve> boundaryCurves(const Surface& surface);

// A corner of the domain where two boundary curves meet.
struct BoundaryVertex {
  int curves[2] = {-1, -1};  // curve indices (a box corner: curves[0] fixes s0, curves[1] s1)
  double w[2] = {0, 0};      // the corner's parameter on each curve
  Vec2 s = Vec2::Zero();     // the corner in parameters
  // Unit direction (in parameters) from the corner along each curve into the domain's edge.
  Vec2 along[2] = {Vec2::Zero(), Vec2::Zero()};
  std::string name;  // e.g. "u0v1", or "edge2/edge3"
};

std::vector<BoundaryVertex> boundaryVertices(const Surface& surface);

}  // namespace tracer
