// The triple-point systems of three deforming surfaces as Bernstein forms on cell triples, and
// the subdivision solve over all cell triples (FORMULATION §7).
//
// Cells are the track module's DeformedCell (X = N / D on a parameter rectangle of one surface
// over a time interval, D > 0). With variables (s0, s1, s^0, s^1, s~0, s~1[, t]) in the local
// coordinates of the cell triple's box, the equations are
//     N^ D - N D^ = 0,  N~ D - N D~ = 0          (6: X^ = X, X~ = X; the positive D's cancel)
//     [n n^ n~] = 0                              (the event system only)
// where n = D (N_0 x N_1) - D_1 (N_0 x N) - D_0 (N x N_1) = D^3 (X_0 x X_1) is the normal
// numerator divided by the common factor D (two degrees lower per variable than the plain
// cross product of the tangent numerators), so the sign of [n n^ n~] is that of [N N^ N~].
#pragma once

#include <Eigen/Core>
#include <vector>

#include "tracer/solver/bernstein.h"
#include "tracer/solver/subdivision.h"
#include "tracer/track/transition_system.h"
#include "tracer/triple/triple_point.h"

namespace tracer {

// The six equations X^ = X, X~ = X on a cell triple built at a single time (cells from
// deformedCells(s, t, t)): 6 variables (s, s^, s~).
std::vector<Bernstein> tripleSystemAtTime(const DeformedCell& a, const DeformedCell& b,
                                          const DeformedCell& c);

// The seven equations of pair events on a cell triple over the cells' time interval:
// 7 variables (s, s^, s~, t).
std::vector<Bernstein> tripleEventSystem(const DeformedCell& a, const DeformedCell& b,
                                         const DeformedCell& c);

// The normal numerator n (3 polynomials in the cell's local u, v, t; see above), with its
// degree in t lowered where exact (a translated surface's normal does not depend on t).
std::vector<Bernstein> normalNumerator(const DeformedCell& c);

// p with its degree in variable k lowered as far as it is exactly representable (relative
// tolerance `tolerance` on the coefficients). Reverses degree elevation: lowering from d to
// d - 1 is exact iff the elevation of the lowered coefficients reproduces p.
Bernstein lowerDegree(const Bernstein& p, int k, double tolerance = 1e-12);

struct TripleSolveStats {
  long cellTriples = 0;   // triples of cells considered
  long triplesSolved = 0; // triples whose bounding boxes meet
  long triplesEvent = 0;  // ... and (events) that the curve of triple points may cross: solved 7x7
  long roots = 0;         // solver roots before merging across cells
  SolverStats solver;     // summed over the triples solved
};

// All roots of the triple system over every cell triple of s whose bounding boxes meet:
// at the single time t0 (withTime false; roots are 6-vectors completed with t0) or over
// [min(t0,t1), max(t0,t1)] with the event equation (withTime true). Each cell triple's box is
// grown by a sliver so that a root on a cell boundary is found, and shrunk away from pole rows
// (where the equations hold along the whole row: a root set of positive dimension, no point).
// Roots are returned as TripleVectors in the surfaces' parameters, wrapped, not merged.
std::vector<TripleVector> solveTripleSystems(const TripleSurfaces& s, double t0, double t1,
                                             bool withTime, const SolverOptions& options,
                                             TripleSolveStats* stats = nullptr);

}  // namespace tracer
