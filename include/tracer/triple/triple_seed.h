// All triple points of three deforming surfaces at one time, by subdivision on the Bernstein
// forms of X^ = X, X~ = X over every cell triple (6 equations, 6 unknowns), then Newton.
//
// Why subdivision rather than refining the pairwise intersection curves onto the third
// surface: it needs no pairwise curves, so it cannot inherit a pairwise seed that missed a
// loop (FORMULATION §9), and the solver certifies each root unique in its box (Krawczyk), so
// no triple point is missed or counted twice. Its cost grows with the number of cell triples
// whose bounding boxes meet.
#pragma once

#include <vector>

#include "tracer/solver/subdivision.h"
#include "tracer/triple/triple_point.h"
#include "tracer/triple/triple_system.h"

namespace tracer {

struct TripleSeedOptions {
  SolverOptions solver;          // the subdivision solver's options
  double tolerance = 1e-13;      // Newton residual |X^ - X|, |X~ - X|, relative to size()
  double mergeDistance = 1e-8;   // roots this close in 3D (relative to size()) are one point
};

// Every triple point at time t, in no particular order, with id -1. A double root (t is the
// time of a pair event) is reported once, as the solver's uncertified candidate.
std::vector<TriplePoint> findTriplePoints(const TripleSurfaces& s, double t,
                                          const TripleSeedOptions& options = {},
                                          TripleSolveStats* stats = nullptr);

}  // namespace tracer
