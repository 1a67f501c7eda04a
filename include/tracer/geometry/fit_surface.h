// Tensor-product cubic B-spline interpolation of a vector-valued function on a parameter box.
//
// Used where a deformation must become a B-spline: the normal offset field d*n(s) (not
// rational, so it has no exact B-spline form) and snapshots X(., t) of a deforming surface.
// The function is sampled on a uniform grid, interpolated with not-a-knot cubic B-splines
// (the collocation matrix is built with OCCT's BSplCLib and solved with Eigen), checked at
// the cell centres and edge midpoints, and the grid is doubled until the check passes.
//
// Limits: a periodic direction is interpolated as a clamped one whose end values agree; the
// seam is then C0 and its derivative jump is of the order of the interpolation error.
#pragma once

#include <Geom_BSplineSurface.hxx>

#include <functional>

#include "tracer/core/types.h"

namespace tracer {

struct FitOptions {
  double tolerance = 1e-7;  // maximal deviation at the check points, in model units
  int initialCells = 8;     // grid cells per direction to start with
  int maxCells = 256;       // give up (NotConverged) beyond this many cells per direction
};

struct FitReport {
  double maxError = 0;  // largest deviation seen at the check points
  int cellsU = 0, cellsV = 0;
};

// @param[in] f    function to fit, f(s) for s in box
// @param[in] box  parameter box; the result is parametrised on it exactly (S(s) ~ f(s))
// @return a non-rational bicubic B-spline whose "points" are the values of f
// Throws NotConverged if maxCells does not reach the tolerance.
Handle(Geom_BSplineSurface) fitVectorFunction(const std::function<Vec3(const Vec2&)>& f,
                                              const ParamBox& box, const FitOptions& options = {},
                                              FitReport* report = nullptr);

}  // namespace tracer
