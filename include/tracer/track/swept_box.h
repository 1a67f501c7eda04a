// Culling the face pairs of two shapes (shape_tracker.h): bounding boxes of each deforming face
// swept over slabs of time. Two faces whose boxes are disjoint in every slab cannot meet in
// [t0, t1] and cost nothing; a pair whose boxes meet in some slabs is tracked over those slabs
// only (before and after them it has no curves).
//
// The box of X(s, t) = x(s) + t U(s) for t in [ta, tb] is contained in box(x) + [ta, tb] box(U)
// (interval arithmetic), with box(x) the face's own box (OCCT's BRepBndLib, which bounds a
// B-spline by its poles) and box(U): exact for static and translated faces, the poles' box of
// B-spline fields (convex hull property), box(target) - box(base) for a morph. A field of
// another kind, or a face under a rigid motion (rigid_motion.h), gets no box: its face meets
// everything (never culled), which is safe but costs the pairs.
#pragma once

#include <TopoDS_Face.hxx>

#include <vector>

#include "tracer/track/shape_side.h"

namespace tracer {

struct SweptBoxes {
  double t0 = 0, t1 = 1;   // the slabs split [min(t0, t1), max(t0, t1)] evenly
  std::vector<Box3> slabs;  // one box per slab; empty (none) when the face cannot be bounded
  bool bounded() const { return !slabs.empty(); }
};

// The boxes of `surface` (made from `face`) over `slabs` slabs of [t0, t1], each enlarged by
// `margin`.
SweptBoxes sweptBoxes(const TopoDS_Face& face, const DeformingSurface& surface, double t0, double t1,
                      int slabs, double margin);

// The slabs in which two faces' boxes meet: [first, last] (indices); false if none. Faces
// without boxes meet in every slab.
bool overlappingSlabs(const SweptBoxes& a, const SweptBoxes& b, int slabs, int& first, int& last);

}  // namespace tracer
