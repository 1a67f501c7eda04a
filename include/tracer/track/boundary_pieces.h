// A boundary curve of a deforming surface as polynomial pieces in (w, t), the input of the
// boundary event systems (boundary_transition.h).
//
// On a piece, X(c(w), t) = N(w, t) / D(w) with N, D Bernstein forms in the local coordinates
// of [w0, w1] x [t0, t1]:
//  - an iso-line of the box is exact: the cells' forms restricted to the line;
//  - a trimming edge (trimmed_domain.h) is a composition X(c(w), t) that is no polynomial in
//    general (a circle on a plane is rational, on a bicubic of degree 18): its position x(c(w))
//    and field U(c(w)) are approximated within `tolerance` by polynomial pieces in w
//    (geometry/piecewise_fit.h), N = x + t U and D = 1 (then moved by a rigid motion's exact
//    forms, motion_forms.h). Roots found on such pieces are polished by Newton on the exact
//    composition.
#pragma once

#include <vector>

#include "tracer/geometry/boundary.h"
#include "tracer/geometry/deforming_surface.h"
#include "tracer/solver/bernstein.h"
#include "tracer/track/transition_system.h"

namespace tracer {

struct EdgePiece {
  double w0 = 0, w1 = 1;  // range of the curve parameter
  Bernstein N[3], D;      // 2 variables: w, t (D has t-degree 0)
  Vec3 lo, hi;            // bounding box of X over the piece and the time interval
  bool exact = true;      // false: approximated, roots need polishing
};

// The pieces of boundary curve `c` of `s` over [t0, t1]; `cells` are s's deformed cells over
// the same interval (iso-lines are cut from them). `tolerance`: largest 3D error of an
// approximated piece.
std::vector<EdgePiece> edgePieces(const DeformingSurface& s, const BoundaryCurve& c,
                                  const std::vector<DeformedCell>& cells, double t0, double t1,
                                  double tolerance);

}  // namespace tracer
