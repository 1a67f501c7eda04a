#include "tracer/geometry/piecewise_fit.h"

#include <Eigen/Dense>
#include <cmath>

#include "tracer/core/error.h"

namespace tracer {
namespace {

// Bernstein basis values of degree d at x in [0, 1].
Eigen::RowVectorXd basis(int d, double x) {
  Eigen::RowVectorXd r(d + 1);
  double binom = 1;
  for (int j = 0; j <= d; ++j) {
    r(j) = binom * std::pow(x, j) * std::pow(1 - x, d - j);
    binom = binom * (d - j) / (j + 1);
  }
  return r;
}

void fitInterval(const std::function<Eigen::VectorXd(double)>& f, double a, double b,
                 const Eigen::VectorXd& tol, const PiecewiseFitOptions& o, int depth,
                 std::vector<BezierPiece>& out) {
  const int d = o.degree, m = 2 * d + 1;
  const Eigen::VectorXd fa = f(a), fb = f(b);
  const int dim = static_cast<int>(fa.size());
  // Least squares for the interior poles, the end poles fixed to the end values.
  Eigen::MatrixXd A(m, d - 1), R(m, dim);
  for (int i = 0; i < m; ++i) {
    const double x = 0.5 - 0.5 * std::cos(M_PI * (i + 1) / (m + 1));  // interior Chebyshev points
    const Eigen::RowVectorXd B = basis(d, x);
    A.row(i) = B.segment(1, d - 1);
    R.row(i) = f(a + (b - a) * x).transpose() - B(0) * fa.transpose() - B(d) * fb.transpose();
  }
  BezierPiece p;
  p.a = a;
  p.b = b;
  p.poles.resize(d + 1, dim);
  p.poles.row(0) = fa.transpose();
  p.poles.row(d) = fb.transpose();
  p.poles.middleRows(1, d - 1) = A.colPivHouseholderQr().solve(R);
  bool ok = p.poles.allFinite();
  for (int i = 0; i < 4 * d && ok; ++i) {
    const double x = (i + 0.5) / (4 * d);
    const Eigen::VectorXd e = (basis(d, x) * p.poles).transpose() - f(a + (b - a) * x);
    ok = (e.array().abs() <= tol.array()).all();
  }
  if (ok) {
    out.push_back(std::move(p));
    return;
  }
  if (depth >= o.maxDepth)
    throw NotConverged("piecewise fit: no polynomial piece reaches the tolerance (a discontinuity?)");
  const double mid = 0.5 * (a + b);
  fitInterval(f, a, mid, tol, o, depth + 1, out);
  fitInterval(f, mid, b, tol, o, depth + 1, out);
}

}  // namespace

std::vector<BezierPiece> fitPiecewise(const std::function<Eigen::VectorXd(double)>& f, double a,
                                      double b, const Eigen::VectorXd& tolerance,
                                      const PiecewiseFitOptions& options) {
  std::vector<BezierPiece> out;
  fitInterval(f, a, b, tolerance, options, 0, out);
  return out;
}

}  // namespace tracer
