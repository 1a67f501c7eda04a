// The boundary of a face's parameter domain, as the tracker sees it: the iso-lines of its
// parameter box that are neither periodic seams nor poles (paper §5.1, FORMULATION §6).
//
// Curve k = 2 dir + end is the iso-line s_dir = lower (end 0) or upper (end 1) bound of the
// box; it runs along the other direction, whose coordinate is the curve parameter w.
// Names: "u0", "u1" (s0 fixed), "v0", "v1" (s1 fixed).
//
// Limit: trimming curves that are not iso-lines of the face's UV box (a plane face with a
// circular hole, a face whose outer wire is not its box) are not boundaries here; such faces
// are tracked on their whole box. Faces of boxes and of edge fillets on boxes are their boxes.
#pragma once

#include <string>
#include <vector>

#include "tracer/geometry/surface.h"

namespace tracer {

struct BoundaryCurve {
  int index = 0;          // 2 dir + end
  int dir = 0;            // the fixed coordinate: s_dir = value
  int end = 0;            // 0: the lower bound, 1: the upper bound
  double value = 0;       // the bound
  double w0 = 0, w1 = 1;  // range of the running coordinate s_{1-dir}
  std::string name;       // "u0", "u1", "v0", "v1"
  int running() const { return 1 - dir; }
  // The point of parameter w: s_dir = value, s_{1-dir} = w.
  Vec2 point(double w) const;
  // dc/dw: the unit vector of the running direction.
  Vec2 tangent() const;
  // Unit normal in the parameter plane pointing into the domain.
  Vec2 inward() const;
};

// The name of boundary curve `index` ("u0", "u1", "v0", "v1").
std::string boundaryName(int index);

// The boundary curves of a surface (none for a closed surface such as a sphere or a torus).
std::vector<BoundaryCurve> boundaryCurves(const Surface& surface);

// A corner of the domain where two boundary curves meet.
struct BoundaryVertex {
  int curves[2] = {-1, -1};  // curve indices: curves[0] fixes s0, curves[1] fixes s1
  Vec2 s = Vec2::Zero();     // the corner in parameters
  // Unit direction (in parameters) from the corner along each curve into the domain's edge.
  Vec2 along[2] = {Vec2::Zero(), Vec2::Zero()};
  std::string name;  // e.g. "u0v1"
};

std::vector<BoundaryVertex> boundaryVertices(const Surface& surface);

}  // namespace tracer
