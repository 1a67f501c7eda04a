// Tensor-product cubic B-spline interpolation of a vector-valued function on a parameter box.
//
// Used where a deformation must become a B-spline: the normal offset field d*n(s) (not
// rational, so it has no exact B-spline form) and snapshots X(., t) of a deforming surface.
// The function is sampled on a grid that is uniform inside each break interval (breaks: the
// base surface's knots), interpolated with not-a-knot cubic B-splines joined C0 at the breaks
// (the collocation matrix is built with OCCT's BSplCLib and solved with Eigen), checked at the
// cell centres and edge midpoints, and the grid is refined until the check passes.
//
// Limits: a periodic direction is interpolated as a clamped one whose end values agree; the
// seam, like every break, is then C0 with a derivative jump of the order of the fit error.
#pragma once

#include <Geom_BSplineSurface.hxx>

#include <functional>
#include <vector>

#include "tracer/core/types.h"

namespace tracer {

struct FitOptions {
  double tolerance = 1e-7;  // maximal deviation at the check points, in model units
  int initialCells = 8;     // grid cells per direction to start with
  int maxCells = 512;       // give up (NotConverged) beyond this many cells per direction
  // Where maxCells does not reach the tolerance: false throws NotConverged; true returns the
  // finest fit made, with FitReport::reached false and its error in FitReport::maxError (for
  // callers that only need an approximation, such as the seeds' snapshots, and count it).
  bool bestEffort = false;
};

struct FitReport {
  double maxError = 0;  // largest deviation seen at the check points
  int cellsU = 0, cellsV = 0;
  bool reached = true;  // maxError <= tolerance (false only with FitOptions::bestEffort)
};

// @param[in] f       function to fit, f(s) for s in box
// @param[in] box     parameter box; the result is parametrised on it exactly (S(s) ~ f(s))
// @param[in] breaksU, breaksV  parameters where f may be only C1 (knots); box ends implied
// @return a non-rational bicubic B-spline whose "points" are the values of f
// Throws NotConverged if maxCells does not reach the tolerance (unless options.bestEffort).
Handle(Geom_BSplineSurface) fitVectorFunction(const std::function<Vec3(const Vec2&)>& f,
                                              const ParamBox& box, const FitOptions& options = {},
                                              FitReport* report = nullptr,
                                              const std::vector<double>& breaksU = {},
                                              const std::vector<double>& breaksV = {});

// The distinct knots of a surface in direction dir (0: u, 1: v), for use as breaks.
std::vector<double> knotBreaks(const Handle(Geom_BSplineSurface)& surface, int dir);

}  // namespace tracer
