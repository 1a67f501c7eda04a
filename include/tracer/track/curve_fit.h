// B-spline curves through the samples of a loop, within tolerance of the exact intersection,
// and their export as OCCT shapes (BREP strings cross the Python boundary).
#pragma once

#include <Geom_BSplineCurve.hxx>
#include <TopoDS_Compound.hxx>

#include <string>
#include <vector>

#include "tracer/track/loop.h"

namespace tracer {

struct CurveFit {
  Handle(Geom_BSplineCurve) curve;  // periodic for closed loops
  double maxDeviation = 0;          // at the check points, from the exact intersection
  int samplesAdded = 0;             // samples inserted to meet the tolerance
};

// Interpolates the loop's points and exact unit tangents (chord-length parameters, OCCT's
// GeomAPI_Interpolate) and checks every span at 1/4, 1/2 and 3/4 against the exact
// intersection point on the normal plane there; where the worst is off by more than 0.8
// tolerance, that exact point joins the samples and the curve is fitted again. `loop`
// receives the added samples. Limits: the check is by sampling, not a bound.
// Throws NotConverged if 12 rounds do not reach the tolerance.
CurveFit fitLoop(const IntersectionPair& pair, double t, Loop& loop, double tolerance);

// A compound of one edge per loop (copies of the loops are densified as fitLoop needs).
TopoDS_Compound loopsToCompound(const IntersectionPair& pair, double t, const std::vector<Loop>& loops,
                                double tolerance);

// Serialises a shape as a BREP string (what FreeCAD's Part.Shape.importBrepFromString reads).
std::string toBrepString(const TopoDS_Shape& shape);

}  // namespace tracer
