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

namespace {

// B_{d,i}(t) for i = 0..d into b, and their derivatives d (B_{d-1,i-1} - B_{d-1,i}) into db
// (the triangle of de Casteljau on the unit vectors, O(d^2)).
void basisValues(int d, double t, double* b, double* db) {
  const double s = 1 - t;
  b[0] = 1;
  for (int r = 1; r <= d; ++r) {
    if (r == d) {
      // b holds the basis of degree d - 1: the derivatives of degree d from it.
      for (int i = 0; i <= d; ++i) db[i] = d * ((i > 0 ? b[i - 1] : 0.0) - (i < d ? b[i] : 0.0));
    }
    b[r] = t * b[r - 1];
    for (int i = r - 1; i > 0; --i) b[i] = s * b[i] + t * b[i - 1];
    b[0] = s * b[0];
  }
  if (d == 0) db[0] = 0;
}

}  // namespace

double Bernstein::evaluateGradient(const double* x, double* grad) const {
  const int n = vars();
  if (n == 0) return coeffs_[0];
  // Contract from the last variable (contiguous) to the first. `value` holds the array
  // contracted with the basis of the variables done; part[j] the same with variable j's basis
  // replaced by its derivatives.
  thread_local std::vector<double> value, next, basis, dbasis;
  thread_local std::vector<std::vector<double>> part;
  if (part.size() < static_cast<size_t>(n)) part.resize(n);
  size_t count = coeffs_.size();
  const double* src = coeffs_.data();
  for (int k = n - 1; k >= 0; --k) {
    const int d = degrees_[k];
    basis.resize(d + 1);
    dbasis.resize(d + 1);
    basisValues(d, x[k], basis.data(), dbasis.data());
    const size_t blocks = count / (d + 1);
    next.resize(blocks);
    std::vector<double>& mine = part[k];
    mine.resize(blocks);
    for (size_t b = 0; b < blocks; ++b) {
      const double* c = src + b * (d + 1);
      double v = 0, dv = 0;
      for (int i = 0; i <= d; ++i) {
        v += basis[i] * c[i];
        dv += dbasis[i] * c[i];
      }
      next[b] = v;
      mine[b] = dv;
    }
    // The parts of the variables done before: contracted with this variable's basis.
    for (int j = n - 1; j > k; --j) {
      std::vector<double>& pj = part[j];
      for (size_t b = 0; b < blocks; ++b) {
        const double* c = pj.data() + b * (d + 1);
        double v = 0;
        for (int i = 0; i <= d; ++i) v += basis[i] * c[i];
        pj[b] = v;
      }
      pj.resize(blocks);
    }
    value.swap(next);
    src = value.data();
    count = blocks;
  }
  for (int k = 0; k < n; ++k) grad[k] = part[k][0];
  return value[0];
}

double Bernstein::minCoeff() const { return *std::min_element(coeffs_.begin(), coeffs_.end()); }
double Bernstein::maxCoeff() const { return *std::max_element(coeffs_.begin(), coeffs_.end()); }

bool Bernstein::excludesZero() const {
  // The sign of the first coefficient must hold for all (stop at the first that breaks it).
  const double* c = coeffs_.data();
  const size_t m = coeffs_.size();
  if (c[0] > 0) {
    for (size_t i = 1; i < m; ++i)
      if (!(c[i] > 0)) return false;
    return true;
  }
  if (c[0] < 0) {
    for (size_t i = 1; i < m; ++i)
      if (!(c[i] < 0)) return false;
    return true;
  }
  return false;
}

Bernstein Bernstein::derivative(int k) const {
  std::vector<int> deg = degrees_;
  const int d = degrees_[k];
  if (d == 0) return Bernstein(deg, 0.0);
  deg[k] = d - 1;
  Bernstein r(deg);
  // Along k: r_j = d (c_{j+1} - c_j), the layers below k contiguous rows of the stride.
  const size_t sk = strides_[k], outer = coeffs_.size() / (sk * (d + 1));
  for (size_t o = 0; o < outer; ++o) {
    const double* c = coeffs_.data() + o * sk * (d + 1);
    double* q = r.coeffs_.data() + o * sk * d;
    for (int j = 0; j < d; ++j)
      for (size_t i = 0; i < sk; ++i) q[j * sk + i] = d * (c[(j + 1) * sk + i] - c[j * sk + i]);
  }
  return r;
}

Bernstein Bernstein::elevated(const std::vector<int>& to) const {
  Bernstein r = *this;
  for (int k = 0; k < vars(); ++k) {
    if (to[k] < r.degrees_[k]) throw std::invalid_argument("Bernstein::elevated: lower degree");
    if (to[k] != r.degrees_[k]) r = r.elevatedIn(k, to[k]);
  }
  return r;
}

namespace {

// Raises the degree of variable k from degrees[k] to `target` (src to dst, row-major over
// `degrees`; dst has room for the raised form): c'_j = sum_i C(from, i) C(target - from, j - i)
// / C(target, j) c_i along k, the layers below k being contiguous rows of the stride.
void elevateAlong(const double* src, const std::vector<int>& degrees, int k, int target, double* dst) {
  const int from = degrees[k];
  size_t sk = 1, size = 1;
  for (int v = static_cast<int>(degrees.size()) - 1; v >= 0; --v) {
    if (v > k) sk *= degrees[v] + 1;
    size *= degrees[v] + 1;
  }
  const size_t outer = size / (sk * (from + 1));
  thread_local std::vector<double> w, denom;
  w.assign((target + 1) * (from + 1), 0.0);
  denom.resize(target + 1);
  for (int j = 0; j <= target; ++j) {
    denom[j] = binomial(target, j);
    for (int i = std::max(0, j - (target - from)); i <= std::min(from, j); ++i)
      w[j * (from + 1) + i] = binomial(from, i) * binomial(target - from, j - i);
  }
  for (size_t o = 0; o < outer; ++o) {
    const double* s = src + o * sk * (from + 1);
    double* d = dst + o * sk * (target + 1);
    for (int j = 0; j <= target; ++j) {
      const int i0 = std::max(0, j - (target - from)), i1 = std::min(from, j);
      double* row = d + j * sk;
      if (sk == 1) {
        double sum = 0;
        for (int i = i0; i <= i1; ++i) sum += w[j * (from + 1) + i] * s[i];
        row[0] = sum / denom[j];
        continue;
      }
      // Whole rows at a time (contiguous, so the compiler vectorises them): each coefficient
      // is still the sum over i in increasing order, then divided, as one at a time would be.
      std::fill(row, row + sk, 0.0);
      for (int i = i0; i <= i1; ++i) {
        const double c = w[j * (from + 1) + i];
        const double* si = s + i * sk;
        for (size_t inner = 0; inner < sk; ++inner) row[inner] += c * si[inner];
      }
      for (size_t inner = 0; inner < sk; ++inner) row[inner] /= denom[j];
    }
  }
}

}  // namespace

Bernstein Bernstein::elevatedIn(int k, int target) const {
  const int from = degrees_[k];
  if (target < from) throw std::invalid_argument("Bernstein::elevatedIn: lower degree");
  if (target == from) return *this;
  std::vector<int> deg = degrees_;
  deg[k] = target;
  Bernstein e(deg);
  elevateAlong(coeffs_.data(), degrees_, k, target, e.coeffs_.data());
  return e;
}

Bernstein& Bernstein::addElevated(double s, const Bernstein& p) {
  if (p.vars() != vars()) throw std::invalid_argument("Bernstein::addElevated: different arities");
  for (int k = 0; k < vars(); ++k)
    if (p.degree(k) > degree(k)) throw std::invalid_argument("Bernstein::addElevated: higher degree");
  // The variables that grow least first: the intermediate forms stay small (raising a
  // degree-0 variable multiplies the size most, so it comes last). Two reused buffers.
  std::vector<int> order(vars());
  for (int k = 0; k < vars(); ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return double(degree(a) + 1) / (p.degree(a) + 1) < double(degree(b) + 1) / (p.degree(b) + 1);
  });
  thread_local std::vector<double> bufA, bufB;
  const double* cur = p.coeffs_.data();
  std::vector<int> deg = p.degrees_;
  std::vector<double>* out = &bufA;
  for (int k : order) {
    if (deg[k] == degree(k)) continue;
    size_t size = coeffs_.size() / (degree(k) + 1) * (degree(k) + 1);  // bound: the full size
    out->resize(size);
    elevateAlong(cur, deg, k, degree(k), out->data());
    deg[k] = degree(k);
    cur = out->data();
    out = out == &bufA ? &bufB : &bufA;
  }
  for (size_t i = 0; i < coeffs_.size(); ++i) coeffs_[i] += s * cur[i];
  return *this;
}

void Bernstein::subdivideInPlace(int k, double tau, bool keepLeft) {
  const int d = degrees_[k];
  if (d == 0) return;
  // The left part at 1 and the right part at 0 are the polynomial itself (exactly: every level
  // of de Casteljau then copies its input).
  if ((keepLeft && tau == 1) || (!keepLeft && tau == 0)) return;
  // Block by block (the d + 1 layers of variable k, each a contiguous row of the stride), de
  // Casteljau on whole rows, in place: level r overwrites the rows it no longer needs, from the
  // far end, so that the rows left behind are the first (left part) or last (right part) row of
  // every level. Each coefficient is the same s a + tau b of the same two values as level by
  // level in a separate array.
  const size_t sk = strides_[k], block = sk * (d + 1);
  const double s = 1 - tau;
  for (size_t o = 0; o < coeffs_.size(); o += block) {
    double* base = coeffs_.data() + o;
    if (keepLeft) {
      for (int r = 1; r <= d; ++r)
        for (int j = d; j >= r; --j) {
          double* a = base + j * sk;
          const double* b = a - sk;
          for (size_t m = 0; m < sk; ++m) a[m] = s * b[m] + tau * a[m];
        }
    } else {
      for (int r = 1; r <= d; ++r)
        for (int j = 0; j <= d - r; ++j) {
          double* a = base + j * sk;
          const double* b = a + sk;
          for (size_t m = 0; m < sk; ++m) a[m] = s * a[m] + tau * b[m];
        }
    }
  }
}

Bernstein Bernstein::restricted(int k, double a, double b) const {
  Bernstein r = *this;
  r.restrictTo(k, a, b);
  return r;
}

void Bernstein::restrictTo(int k, double a, double b) {
  Bernstein& r = *this;
  if (a == 0 && b == 1) return;
  // [a, b] = right part at a, then left part of that at (b - a) / (1 - a). Near a = 1 the
  // second parameter is ill-conditioned, so take the left part at b first there.
  if (a <= 1 - b) {
    r.subdivideInPlace(k, a, false);
    if (b != 1) r.subdivideInPlace(k, (b - a) / (1 - a), true);
  } else {
    r.subdivideInPlace(k, b, true);
    if (a != 0) r.subdivideInPlace(k, a / b, false);
  }
}

void Bernstein::halves(int k, Bernstein& left, Bernstein& right) const {
  left = *this;
  right = *this;
  const int d = degrees_[k];
  if (d == 0) return;
  // As subdivideInPlace at 1/2, row by row: the left half collects the first row of every
  // level, the right half the last one.
  const size_t sk = strides_[k], block = sk * (d + 1);
  thread_local std::vector<double> work;
  work.resize(block);
  double* c = work.data();
  for (size_t o = 0; o < coeffs_.size(); o += block) {
    std::copy(coeffs_.data() + o, coeffs_.data() + o + block, c);
    double* l = left.coeffs_.data() + o;
    double* r = right.coeffs_.data() + o;
    for (int lev = 1; lev <= d; ++lev) {
      for (int i = 0; i <= d - lev; ++i) {
        double* a = c + i * sk;
        const double* b = a + sk;
        for (size_t m = 0; m < sk; ++m) a[m] = 0.5 * a[m] + 0.5 * b[m];
      }
      std::copy(c, c + sk, l + lev * sk);
      std::copy(c + (d - lev) * sk, c + (d - lev + 1) * sk, r + (d - lev) * sk);
    }
  }
}

void Bernstein::derivativeRange(int k, double& lo, double& hi) const {
  const int d = degrees_[k];
  if (d == 0) {
    lo = hi = 0;
    return;
  }
  const size_t sk = strides_[k], block = sk * (d + 1);
  const double* c = coeffs_.data();
  double mn = c[sk] - c[0], mx = mn;
  for (size_t o = 0; o < coeffs_.size(); o += block)
    for (int j = 0; j < d; ++j) {
      const double* a = c + o + j * sk;
      for (size_t i = 0; i < sk; ++i) {
        const double v = a[i + sk] - a[i];
        mn = std::min(mn, v);
        mx = std::max(mx, v);
      }
    }
  // d > 0: scaling is monotone, so these are the extreme coefficients of derivative(k).
  lo = d * mn;
  hi = d * mx;
}

Bernstein Bernstein::operator*(const Bernstein& o) const {
  if (o.vars() != vars()) throw std::invalid_argument("Bernstein: product of different arities");
  std::vector<int> deg(vars());
  for (int k = 0; k < vars(); ++k) deg[k] = degrees_[k] + o.degrees_[k];
  Bernstein r(deg, 0.0);
  // Product in the scaled basis C(d,i) B_i: coefficients multiply by the binomials (from
  // tables of binomial(), the same numbers as computed term by term).
  auto tables = [](const std::vector<int>& degrees) {
    std::vector<std::vector<double>> t(degrees.size());
    for (size_t k = 0; k < degrees.size(); ++k)
      for (int i = 0; i <= degrees[k]; ++i) t[k].push_back(binomial(degrees[k], i));
    return t;
  };
  const std::vector<std::vector<double>> ta = tables(degrees_), tb = tables(o.degrees_), tr = tables(deg);
  std::vector<double> a(coeffs_.size()), b(o.coeffs_.size());
  std::vector<int> idx(vars(), 0);
  size_t f = 0;
  do {
    double w = 1;
    for (int k = 0; k < vars(); ++k) w *= ta[k][idx[k]];
    a[f] = coeffs_[f] * w;
    ++f;
  } while (next(idx, degrees_));
  std::fill(idx.begin(), idx.end(), 0);
  f = 0;
  do {
    double w = 1;
    for (int k = 0; k < vars(); ++k) w *= tb[k][idx[k]];
    b[f] = o.coeffs_[f] * w;
    ++f;
  } while (next(idx, o.degrees_));
  // o's coefficients in runs along the last variable (contiguous in both o and r): each run's
  // offset in r relative to a term of this polynomial. The sums into each coefficient of r are
  // made in the same order as term by term (by this polynomial's terms), so the result is the
  // same to the bit.
  const int n = vars();
  const size_t run = n > 0 ? static_cast<size_t>(o.degrees_[n - 1]) + 1 : 1;
  std::vector<size_t> runOffset;
  {
    std::vector<int> ib(vars(), 0);
    for (size_t fb = 0; fb < b.size(); fb += run) {
      size_t off = 0;
      for (int k = 0; k + 1 < n; ++k) off += ib[k] * r.strides_[k];
      runOffset.push_back(off);
      int k = n - 2;
      for (; k >= 0; --k) {
        if (++ib[k] <= o.degrees_[k]) break;
        ib[k] = 0;
      }
    }
  }
  std::vector<int> ia(vars(), 0);
  size_t fa = 0;
  do {
    const double av = a[fa];
    if (av != 0) {
      size_t base = 0;
      for (int k = 0; k < n; ++k) base += ia[k] * r.strides_[k];
      const double* src = b.data();
      for (size_t q = 0; q < runOffset.size(); ++q, src += run) {
        double* dst = r.coeffs_.data() + base + runOffset[q];
        for (size_t j = 0; j < run; ++j) dst[j] += av * src[j];
      }
    }
    ++fa;
  } while (next(ia, degrees_));
  // Back from the scaled basis.
  std::fill(idx.begin(), idx.end(), 0);
  f = 0;
  do {
    double w = 1;
    for (int k = 0; k < vars(); ++k) w *= tr[k][idx[k]];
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
