// The wires of a whole-shape frame (shape_tracker.h) as OCCT wires: each piece fitted within the
// tolerance (curve_fit.h), consecutive pieces sharing one vertex at their join, so that a closed
// wire of the intersection is a closed TopoDS_Wire.
#pragma once

#include <TopoDS_Compound.hxx>

#include "tracer/track/shape_tracker.h"

namespace tracer {

// A compound of one TopoDS_Wire per wire of frame `frame`. The vertex at a join is the mean of
// the two pieces' end points, with a tolerance covering both (they are within the join
// distance). Where OCCT cannot make a piece's edge into the wire, the wire's edges go into the
// compound loose (`loose` counts them). Where a piece cannot be fitted within the tolerance
// (fitLoop raises), it is its exact samples joined by straight spans, a degree-1 B-spline
// (`polylines` counts them), as loopsToCompound does for a loop; never an exception for that.
TopoDS_Compound wiresToCompound(const ShapeTrackResult& result, size_t frame, double tolerance, int* loose = nullptr,
                                int* polylines = nullptr);

}  // namespace tracer
