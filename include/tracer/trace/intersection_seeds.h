// Points on every component of the intersection of two static parametric surfaces, found by the
// subdivision solver on exact Bernstein forms (surface_cells.h), to seed the traced curves
// (intersection.h) so that none is missed: a grid of samples misses loops smaller than its
// cells, and loops closer to each other than a cell.
//
// Systems, on every pair of cells (or boundary piece and cell) whose bounding boxes meet:
//  - the intersection's crossings of each face's boundary iso-lines and of the seam of each
//    periodic direction: (w, s^) with x(c(w)) = x^(s^), three equations (the roles swapped for
//    B's); every open component ends on a boundary, and a closed one that winds round a
//    periodic direction crosses its seam;
//  - the points where A's u, and A's v, is critical along the intersection: (s, s^) with
//    x = x^ and x_v . n^ = 0 (the curve's tangent along x_v: du = 0), or x_u . n^ = 0. A closed
//    component that crosses no seam of A has a largest u (and v), where it is tangent to A's
//    iso-line, unless that point is a singular point of the intersection (a tangency:
//    contact_points.h seeds the curves through it) or a pole of A (where v has its extreme
//    instead, away from the pole, unless the loop runs through both poles).
// Limits: a root set of positive dimension (an iso-line of A lying on B, along which u is
// constant) exceeds the box budget and is skipped; the component still has its boundary and
// seam crossings and v's critical points. Trimming edges of faces trimmed inside their box are
// not searched (the grid seeds of intersection.cpp remain for them).
#pragma once

#include <vector>

#include "tracer/geometry/surface.h"
#include "tracer/solver/subdivision.h"
#include "tracer/trace/integrator.h"

namespace tracer {

struct SeedOptions {
  // Solver boxes per system; past it the system is skipped (a root set: an iso-line of A on B,
  // as a plane x = c cuts a graph over x, y; its curve has boundary seeds).
  long budget = 2000;
  // The subdivision solver's tolerances; seeds are projected onto the curve anyway, so boxes
  // with a singular Jacobian (at a tangency, where every system here is singular) stop at 1e-4
  // of their cell instead of 1e-6.
  SolverOptions solver = [] {
    SolverOptions o;
    o.stallWidth = 1e-4;
    return o;
  }();
};

struct SeedStats {
  long systems = 0, roots = 0, overBudget = 0, boxes = 0;
  double cpuSeconds = 0;
};

// States (uA, vA, uB, vB) on the intersection, inside both faces' domains (not merged: copies
// of one point found from neighbouring cells are left to the caller).
std::vector<VecX> intersectionSeeds(const Surface& a, const Surface& b, const SeedOptions& options = {},
                                    SeedStats* stats = nullptr);
class SurfaceForms;
// The same on the surfaces' forms (surface_cells.h).
std::vector<VecX> intersectionSeeds(const SurfaceForms& a, const SurfaceForms& b, const SeedOptions& options = {},
                                    SeedStats* stats = nullptr);

}  // namespace tracer
