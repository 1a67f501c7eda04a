// Adaptive piecewise-polynomial fit of a vector function of one variable, as Bezier pieces.
//
// Each interval gets one polynomial of the given degree, by least squares through samples at
// Chebyshev points with both end values interpolated (so the pieces join continuously); an
// interval whose error at check points between the samples exceeds the tolerance is halved.
// Kinks (a pcurve's or a surface's knots, where only a few derivatives are continuous) are thus
// isolated in short pieces instead of spoiling one global fit.
//
// Written by hand: OCCT's GeomAPI_PointsToBSpline chooses its own knots per coordinate set and
// imposes one continuity everywhere; the boundary systems need position and field on the same
// pieces, each within its own tolerance.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <vector>

namespace tracer {

struct BezierPiece {
  double a = 0, b = 1;    // the interval
  Eigen::MatrixXd poles;  // (degree + 1) x dim Bernstein coefficients on [a, b]
};

struct PiecewiseFitOptions {
  int degree = 7;        // of every piece
  int maxDepth = 24;     // halvings of the whole interval before giving up on an interval
};

// Pieces covering [a, b] in order, each within tolerance(k) of f's component k at the check
// points. @param[in] f  w -> #dim values. Throws NotConverged if an interval at maxDepth is still
// out of tolerance (f not continuous).
std::vector<BezierPiece> fitPiecewise(const std::function<Eigen::VectorXd(double)>& f, double a,
                                      double b, const Eigen::VectorXd& tolerance,
                                      const PiecewiseFitOptions& options = {});

}  // namespace tracer
