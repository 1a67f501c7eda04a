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

// What loopsToCompound made of the loops.
struct CompoundReport {
  int loops = 0;
  // Loops fitted in pieces: fitLoop failed on the whole loop (at a corner of the curve, where it
  // passes through a cone's apex or a node, no smooth interpolant reaches the tolerance), so the
  // loop is cut at its corners (chords turning by more than 45 degrees) and at its singular spans
  // (no exact point inside); each smooth run is fitted alone with no tangent imposed at a corner,
  // each singular span is a straight segment between its two exact end samples.
  int piecewise = 0;
  // Loops, or runs of a piecewise loop, given as a polyline through their exact samples because
  // no fit reached the tolerance: the vertices are exact, the segments between them are not.
  int polylines = 0;
};

// A compound of one edge per loop, or, for a loop fitLoop cannot fit whole, one wire of its
// pieces (see CompoundReport). Copies of the loops are densified as fitLoop needs. Never throws
// on a loop of at least two samples.
TopoDS_Compound loopsToCompound(const IntersectionPair& pair, double t, const std::vector<Loop>& loops,
                                double tolerance, CompoundReport* report = nullptr);

// Serialises a shape as a BREP string (what FreeCAD's Part.Shape.importBrepFromString reads).
std::string toBrepString(const TopoDS_Shape& shape);

}  // namespace tracer
