// Tensor-product Bernstein polynomials in n variables on the unit box [0,1]^n.
//
// Written by hand: no packaged library here offers multivariate Bernstein arithmetic. The
// coefficient array is row-major over the multi-index (the last variable runs fastest).
// The convex-hull property (the polynomial lies between its smallest and largest coefficient)
// is what the subdivision solver (solver/subdivision.h) builds on.
#pragma once

#include <cstddef>
#include <vector>

namespace tracer {

class Bernstein {
 public:
  Bernstein() = default;
  // All coefficients `value`: the constant polynomial of the given degrees.
  explicit Bernstein(std::vector<int> degrees, double value = 0);

  int vars() const { return static_cast<int>(degrees_.size()); }
  const std::vector<int>& degrees() const { return degrees_; }
  int degree(int k) const { return degrees_[k]; }
  size_t size() const { return coeffs_.size(); }
  std::vector<double>& coeffs() { return coeffs_; }
  const std::vector<double>& coeffs() const { return coeffs_; }
  size_t stride(int k) const { return strides_[k]; }
  // Coefficient at multi-index idx (#vars entries).
  double& at(const std::vector<int>& idx);
  double at(const std::vector<int>& idx) const;

  // Value at x in local coordinates (#vars entries; any real x, de Casteljau).
  double evaluate(const double* x) const;
  // Value and gradient (#vars entries into grad) at x, from the coefficients against the
  // Bernstein basis values and their derivatives, one variable at a time: about twice the
  // work of one contraction of the array, where evaluate() and derivative(k).evaluate() cost
  // (d + 1) / 2 contractions each. The same numbers as those up to rounding (not to the bit).
  double evaluateGradient(const double* x, double* grad) const;
  double minCoeff() const;
  double maxCoeff() const;
  // True if every coefficient is strictly positive or every one strictly negative: the
  // polynomial has no zero on the box.
  bool excludesZero() const;

  // d/dx_k in local coordinates (degree in k drops by one; a degree-0 variable gives zero).
  Bernstein derivative(int k) const;
  // The same polynomial with degrees raised to `to` (each to[k] >= degree(k)).
  Bernstein elevated(const std::vector<int>& to) const;
  // The same polynomial with the degree of variable k raised to `to` (>= degree(k)).
  Bernstein elevatedIn(int k, int to) const;
  // The polynomial on the sub-interval [a, b] of variable k, re-parametrised to [0, 1].
  // a and b may lie slightly outside [0, 1] (extrapolation, for inflated boxes).
  Bernstein restricted(int k, double a, double b) const;
  void restrictTo(int k, double a, double b);  // the same, in place
  // The two halves [0, 1/2] and [1/2, 1] of variable k, re-parametrised to [0, 1], from one
  // de Casteljau pass (the same numbers as restricted(k, 0, 0.5) and restricted(k, 0.5, 1)).
  void halves(int k, Bernstein& left, Bernstein& right) const;
  // [min, max] of the coefficients of derivative(k), without forming it: it encloses
  // d/dx_k over the box ({0, 0} for a variable of degree 0).
  void derivativeRange(int k, double& lo, double& hi) const;

  Bernstein operator*(const Bernstein& o) const;
  Bernstein operator+(const Bernstein& o) const;  // degrees elevated to the larger of each
  Bernstein operator-(const Bernstein& o) const;
  Bernstein operator*(double s) const;
  Bernstein& operator+=(const Bernstein& o);
  Bernstein& axpy(double s, const Bernstein& o);  // *this += s * o (same degrees)
  // *this += s * o, o raised to this polynomial's degrees on the way (each o.degree(k) <=
  // degree(k); no temporary polynomial is kept).
  Bernstein& addElevated(double s, const Bernstein& o);

  // A polynomial in `vars` variables that depends on variable k only: a + (b - a) x_k over
  // the box, i.e. the affine map of local [0,1] onto [a, b].
  static Bernstein affine(int vars, int k, double a, double b);
  // Embeds a polynomial in variables [0, m) as one in `vars` variables starting at `first`.
  Bernstein embedded(int vars, int first) const;

 private:
  void computeStrides();
  // Splits along variable k at tau; keeps the left ([0, tau]) or right ([tau, 1]) part.
  void subdivideInPlace(int k, double tau, bool keepLeft);

  std::vector<int> degrees_;
  std::vector<size_t> strides_;
  std::vector<double> coeffs_;
};

}  // namespace tracer
