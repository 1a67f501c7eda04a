#include "tracer/solver/bernstein.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace tracer {
namespace {

double binomial(int n, int k) {
  if (k < 0 || k > n) return 0;
  double r = 1;
  for (int i = 1; i <= k; ++i) r = r * (n - k + i) / i;
  return r;
}

// Advances a multi-index over the box of the given degrees; false when done.
bool next(std::vector<int>& idx, const std::vector<int>& degrees) {
  for (int k = static_cast<int>(idx.size()) - 1; k >= 0; --k) {
    if (++idx[k] <= degrees[k]) return true;
    idx[k] = 0;
  }
  return false;
}

}  // namespace

Bernstein::Bernstein(std::vector<int> degrees, double value) : degrees_(std::move(degrees)) {
  for (int d : degrees_)
    if (d < 0) throw std::invalid_argument("Bernstein: negative degree");
  computeStrides();
  coeffs_.assign(degrees_.empty() ? 1 : strides_[0] * (degrees_[0] + 1), value);
}

void Bernstein::computeStrides() {
  strides_.assign(degrees_.size(), 1);
  for (int k = vars() - 2; k >= 0; --k) strides_[k] = strides_[k + 1] * (degrees_[k + 1] + 1);
}

double& Bernstein::at(const std::vector<int>& idx) {
  size_t f = 0;
  for (int k = 0; k < vars(); ++k) f += idx[k] * strides_[k];
  return coeffs_[f];
}

double Bernstein::at(const std::vector<int>& idx) const { return const_cast<Bernstein*>(this)->at(idx); }

double Bernstein::evaluate(const double* x) const {
  // Contract one variable at a time, from the last (contiguous) to the first.
  thread_local std::vector<double> work;
  work.assign(coeffs_.begin(), coeffs_.end());
  size_t count = work.size();
  for (int k = vars() - 1; k >= 0; --k) {
    const int d = degrees_[k];
    const size_t blocks = count / (d + 1);
    const double t = x[k], s = 1 - t;
    for (size_t b = 0; b < blocks; ++b) {
      double* c = work.data() + b * (d + 1);
      for (int r = 1; r <= d; ++r)
        for (int i = 0; i <= d - r; ++i) c[i] = s * c[i] + t * c[i + 1];
      work[b] = c[0];
    }
    count = blocks;
  }
  return work[0];
}

double Bernstein::minCoeff() const { return *std::min_element(coeffs_.begin(), coeffs_.end()); }
double Bernstein::maxCoeff() const { return *std::max_element(coeffs_.begin(), coeffs_.end()); }

bool Bernstein::excludesZero() const {
  const auto [lo, hi] = std::minmax_element(coeffs_.begin(), coeffs_.end());
  return *lo > 0 || *hi < 0;
}

Bernstein Bernstein::derivative(int k) const {
  std::vector<int> deg = degrees_;
  const int d = degrees_[k];
  if (d == 0) return Bernstein(deg, 0.0);
  deg[k] = d - 1;
  Bernstein r(deg);
  std::vector<int> idx(vars(), 0);
  do {
    std::vector<int> hi = idx;
    ++hi[k];
    r.at(idx) = d * (at(hi) - at(idx));
  } while (next(idx, deg));
  return r;
}

Bernstein Bernstein::elevated(const std::vector<int>& to) const {
  Bernstein r = *this;
  for (int k = 0; k < vars(); ++k) {
    const int from = r.degrees_[k], target = to[k];
    if (target < from) throw std::invalid_argument("Bernstein::elevated: lower degree");
    if (target == from) continue;
    std::vector<int> deg = r.degrees_;
    deg[k] = target;
    Bernstein e(deg);
    // c'_j = sum_i C(from, i) C(target - from, j - i) / C(target, j) c_i, along k.
    std::vector<int> idx(vars(), 0);
    do {
      const int j = idx[k];
      double sum = 0;
      std::vector<int> src = idx;
      for (int i = std::max(0, j - (target - from)); i <= std::min(from, j); ++i) {
        src[k] = i;
        sum += binomial(from, i) * binomial(target - from, j - i) * r.at(src);
      }
      e.at(idx) = sum / binomial(target, j);
    } while (next(idx, deg));
    r = std::move(e);
  }
  return r;
}

void Bernstein::subdivideInPlace(int k, double tau, bool keepLeft) {
  const int d = degrees_[k];
  if (d == 0) return;
  const size_t sk = strides_[k];
  const size_t outer = coeffs_.size() / (sk * (d + 1));
  std::vector<double> c(d + 1);
  const double s = 1 - tau;
  for (size_t o = 0; o < outer; ++o) {
    for (size_t inner = 0; inner < sk; ++inner) {
      double* base = coeffs_.data() + o * sk * (d + 1) + inner;
      for (int i = 0; i <= d; ++i) c[i] = base[i * sk];
      // de Casteljau: the left part collects the first entry of every level, the right part
      // the last entry.
      if (keepLeft) {
        base[0] = c[0];
        for (int r = 1; r <= d; ++r) {
          for (int i = 0; i <= d - r; ++i) c[i] = s * c[i] + tau * c[i + 1];
          base[r * sk] = c[0];
        }
      } else {
        base[d * sk] = c[d];
        for (int r = 1; r <= d; ++r) {
          for (int i = 0; i <= d - r; ++i) c[i] = s * c[i] + tau * c[i + 1];
          base[(d - r) * sk] = c[d - r];
        }
      }
    }
  }
}

Bernstein Bernstein::restricted(int k, double a, double b) const {
  Bernstein r = *this;
  if (a == 0 && b == 1) return r;
  // [a, b] = right part at a, then left part of that at (b - a) / (1 - a). Near a = 1 the
  // second parameter is ill-conditioned, so take the left part at b first there.
  if (a <= 1 - b) {
    r.subdivideInPlace(k, a, false);
    if (b != 1) r.subdivideInPlace(k, (b - a) / (1 - a), true);
  } else {
    r.subdivideInPlace(k, b, true);
    if (a != 0) r.subdivideInPlace(k, a / b, false);
  }
  return r;
}

Bernstein Bernstein::operator*(const Bernstein& o) const {
  if (o.vars() != vars()) throw std::invalid_argument("Bernstein: product of different arities");
  std::vector<int> deg(vars());
  for (int k = 0; k < vars(); ++k) deg[k] = degrees_[k] + o.degrees_[k];
  Bernstein r(deg, 0.0);
  // Product in the scaled basis C(d,i) B_i: coefficients multiply by the binomials.
  std::vector<double> a(coeffs_.size()), b(o.coeffs_.size());
  std::vector<int> idx(vars(), 0);
  size_t f = 0;
  do {
    double w = 1;
    for (int k = 0; k < vars(); ++k) w *= binomial(degrees_[k], idx[k]);
    a[f] = coeffs_[f] * w;
    ++f;
  } while (next(idx, degrees_));
  std::fill(idx.begin(), idx.end(), 0);
  f = 0;
  do {
    double w = 1;
    for (int k = 0; k < vars(); ++k) w *= binomial(o.degrees_[k], idx[k]);
    b[f] = o.coeffs_[f] * w;
    ++f;
  } while (next(idx, o.degrees_));
  std::vector<int> ia(vars(), 0);
  size_t fa = 0;
  do {
    if (a[fa] != 0) {
      size_t base = 0;
      for (int k = 0; k < vars(); ++k) base += ia[k] * r.strides_[k];
      std::vector<int> ib(vars(), 0);
      size_t fb = 0;
      do {
        size_t off = base;
        for (int k = 0; k < vars(); ++k) off += ib[k] * r.strides_[k];
        r.coeffs_[off] += a[fa] * b[fb];
        ++fb;
      } while (next(ib, o.degrees_));
    }
    ++fa;
  } while (next(ia, degrees_));
  // Back from the scaled basis.
  std::fill(idx.begin(), idx.end(), 0);
  f = 0;
  do {
    double w = 1;
    for (int k = 0; k < vars(); ++k) w *= binomial(deg[k], idx[k]);
    r.coeffs_[f++] /= w;
  } while (next(idx, deg));
  return r;
}

Bernstein Bernstein::operator+(const Bernstein& o) const {
  std::vector<int> deg(vars());
  for (int k = 0; k < vars(); ++k) deg[k] = std::max(degrees_[k], o.degrees_[k]);
  Bernstein r = elevated(deg);
  r.axpy(1.0, o.elevated(deg));
  return r;
}

Bernstein Bernstein::operator-(const Bernstein& o) const { return *this + o * -1.0; }

Bernstein Bernstein::operator*(double s) const {
  Bernstein r = *this;
  for (double& c : r.coeffs_) c *= s;
  return r;
}

Bernstein& Bernstein::operator+=(const Bernstein& o) { return *this = *this + o; }

Bernstein& Bernstein::axpy(double s, const Bernstein& o) {
  if (o.degrees_ != degrees_) throw std::invalid_argument("Bernstein::axpy: degrees differ");
  for (size_t i = 0; i < coeffs_.size(); ++i) coeffs_[i] += s * o.coeffs_[i];
  return *this;
}

Bernstein Bernstein::affine(int vars, int k, double a, double b) {
  std::vector<int> deg(vars, 0);
  deg[k] = 1;
  Bernstein r(deg);
  r.coeffs_[0] = a;
  r.coeffs_[1] = b;  // degree 1 in k only: the two coefficients are contiguous
  return r;
}

Bernstein Bernstein::embedded(int nvars, int first) const {
  std::vector<int> deg(nvars, 0);
  for (int k = 0; k < vars(); ++k) deg[first + k] = degrees_[k];
  Bernstein r(deg);
  // The coefficient layout is the same: the added variables have degree 0.
  r.coeffs_ = coeffs_;
  return r;
}

}  // namespace tracer
