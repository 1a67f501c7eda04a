#include "tracer/geometry/fit_surface.h"

#include <BSplCLib.hxx>
#include <TColStd_Array1OfInteger.hxx>
#include <TColStd_Array1OfReal.hxx>
#include <TColgp_Array2OfPnt.hxx>
#include <math_Matrix.hxx>

#include <Eigen/LU>
#include <algorithm>
#include <sstream>
#include <vector>

#include "tracer/core/error.h"

namespace tracer {
namespace {

constexpr int kDegree = 3;

// Cubic interpolation on [breaks.front(), breaks.back()]: every break interval gets `cells`
// uniform cells (cells + 1 sites) and its own not-a-knot cubic; the pieces join with triple
// knots at the breaks (C0). Breaks are the base surface's knots, where the fitted function
// (a normal, a rational parametrisation) may itself be only C1; a smooth spline across them
// would converge only quadratically.
struct Interpolation1D {
  std::vector<double> sites;      // parameters, breaks included once
  std::vector<double> knots;      // distinct knots
  std::vector<int> mults;         // their multiplicities
  Eigen::PartialPivLU<Eigen::MatrixXd> lu;

  Interpolation1D(const std::vector<double>& breaks, int cells) {
    const int spans = static_cast<int>(breaks.size()) - 1;
    for (int k = 0; k < spans; ++k) {
      const double a = breaks[k], b = breaks[k + 1];
      std::vector<double> local(cells + 1);
      for (int i = 0; i <= cells; ++i) local[i] = a + (b - a) * i / cells;
      local.back() = b;
      sites.insert(sites.end(), local.begin() + (k == 0 ? 0 : 1), local.end());
      knots.push_back(a);
      mults.push_back(k == 0 ? kDegree + 1 : kDegree);
      for (int i = 2; i <= cells - 2; ++i) {  // not-a-knot: skip the second and last-but-one sites
        knots.push_back(local[i]);
        mults.push_back(1);
      }
    }
    knots.push_back(breaks.back());
    mults.push_back(kDegree + 1);

    const int n = static_cast<int>(sites.size());
    int flatCount = 0;
    for (int m : mults) flatCount += m;
    TColStd_Array1OfReal flat(1, flatCount);
    int k = 1;
    for (size_t i = 0; i < knots.size(); ++i)
      for (int m = 0; m < mults[i]; ++m) flat(k++) = knots[i];
    if (flatCount - kDegree - 1 != n) throw Error("fit: inconsistent interpolation layout");
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
    math_Matrix basis(1, 1, 1, kDegree + 1);
    for (int i = 0; i < n; ++i) {
      int first = 0;
      BSplCLib::EvalBsplineBasis(0, kDegree + 1, flat, sites[i], first, basis);
      for (int j = 0; j <= kDegree; ++j) {
        const int col = first - 1 + j;
        if (col >= 0 && col < n) A(i, col) = basis(1, j + 1);
      }
    }
    lu.compute(A);
  }
};

Handle(Geom_BSplineSurface) interpolate(const std::function<Vec3(const Vec2&)>& f,
                                        const Interpolation1D& iu, const Interpolation1D& iv) {
  const int nu = static_cast<int>(iu.sites.size()), nv = static_cast<int>(iv.sites.size());
  // Values, one column block per coordinate: rows are u sites, columns v sites.
  Eigen::MatrixXd values[3];
  for (auto& m : values) m.resize(nu, nv);
  for (int i = 0; i < nu; ++i) {
    for (int j = 0; j < nv; ++j) {
      const Vec3 y = f(Vec2(iu.sites[i], iv.sites[j]));
      if (!y.allFinite()) throw DegenerateGeometry("fit: the function is not finite on the face");
      for (int c = 0; c < 3; ++c) values[c](i, j) = y[c];
    }
  }
  // Poles: solve along u for every column, then along v for every row.
  TColgp_Array2OfPnt poles(1, nu, 1, nv);
  Eigen::MatrixXd P[3];
  for (int c = 0; c < 3; ++c) {
    const Eigen::MatrixXd alongU = iu.lu.solve(values[c]);                   // nu x nv
    P[c] = iv.lu.solve(alongU.transpose()).transpose();                      // nu x nv
  }
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) poles(i + 1, j + 1) = gp_Pnt(P[0](i, j), P[1](i, j), P[2](i, j));

  auto toArrays = [](const Interpolation1D& in, TColStd_Array1OfReal& k, TColStd_Array1OfInteger& m) {
    for (size_t i = 0; i < in.knots.size(); ++i) {
      k(static_cast<int>(i) + 1) = in.knots[i];
      m(static_cast<int>(i) + 1) = in.mults[i];
    }
  };
  TColStd_Array1OfReal uk(1, static_cast<int>(iu.knots.size())), vk(1, static_cast<int>(iv.knots.size()));
  TColStd_Array1OfInteger um(1, static_cast<int>(iu.mults.size())), vm(1, static_cast<int>(iv.mults.size()));
  toArrays(iu, uk, um);
  toArrays(iv, vk, vm);
  return new Geom_BSplineSurface(poles, uk, vk, um, vm, kDegree, kDegree);
}

}  // namespace

Handle(Geom_BSplineSurface) fitVectorFunction(const std::function<Vec3(const Vec2&)>& f,
                                              const ParamBox& box, const FitOptions& options,
                                              FitReport* report, const std::vector<double>& breaksU,
                                              const std::vector<double>& breaksV) {
  auto clean = [](std::vector<double> b, double lo, double hi) {
    std::vector<double> r{lo};
    std::sort(b.begin(), b.end());
    for (double x : b)
      if (x > r.back() + 1e-9 * (hi - lo) && x < hi - 1e-9 * (hi - lo)) r.push_back(x);
    r.push_back(hi);
    return r;
  };
  const std::vector<double> bu = clean(breaksU, box.u0, box.u1), bv = clean(breaksV, box.v0, box.v1);
  const int spans[2] = {static_cast<int>(bu.size()) - 1, static_cast<int>(bv.size()) - 1};
  // Cells per break interval, per direction: at least 4 (a not-a-knot cubic needs 4 sites),
  // and about initialCells over the whole box. The first grid is always tried; a direction is
  // refined only while its own error (at the midpoints along it) is above the tolerance.
  int cells[2];
  for (int d = 0; d < 2; ++d) cells[d] = std::max(4, options.initialCells / spans[d]);
  auto halfway = [](const std::vector<double>& sites) {
    std::vector<double> r;
    for (size_t i = 0; i < sites.size(); ++i) {
      r.push_back(sites[i]);
      if (i + 1 < sites.size()) r.push_back(0.5 * (sites[i] + sites[i + 1]));
    }
    return r;
  };
  double lastError = 0;
  Handle(Geom_BSplineSurface) last;
  int lastCells[2] = {0, 0};
  for (;;) {
    const Interpolation1D iu(bu, cells[0]), iv(bv, cells[1]);
    Handle(Geom_BSplineSurface) fit = interpolate(f, iu, iv);
    // Check at cell centres and edge midpoints, where interpolation errors peak: midpoints
    // along u (odd i, even j) measure the u direction, along v the v direction.
    const std::vector<double> cu = halfway(iu.sites), cv = halfway(iv.sites);
    double err[3] = {0, 0, 0};  // along u, along v, cell centres
    for (size_t i = 0; i < cu.size(); ++i) {
      for (size_t j = 0; j < cv.size(); ++j) {
        if (i % 2 == 0 && j % 2 == 0) continue;  // interpolation sites are exact
        const gp_Pnt p = fit->Value(cu[i], cv[j]);
        const double e = (Vec3(p.X(), p.Y(), p.Z()) - f(Vec2(cu[i], cv[j]))).norm();
        const int kind = (i % 2 == 1 && j % 2 == 1) ? 2 : (i % 2 == 1 ? 0 : 1);
        err[kind] = std::max(err[kind], e);
      }
    }
    lastError = std::max({err[0], err[1], err[2]});
    last = fit;
    lastCells[0] = static_cast<int>(iu.sites.size()) - 1;
    lastCells[1] = static_cast<int>(iv.sites.size()) - 1;
    if (lastError <= options.tolerance) {
      if (report) *report = {lastError, lastCells[0], lastCells[1], true};
      return fit;
    }
    bool refine[2] = {err[0] > options.tolerance, err[1] > options.tolerance};
    if (!refine[0] && !refine[1]) refine[0] = refine[1] = true;  // only the centres fail
    bool grew = false;
    for (int d = 0; d < 2; ++d) {
      if (refine[d] && 2 * cells[d] * spans[d] <= options.maxCells) {
        cells[d] *= 2;
        grew = true;
      }
    }
    if (!grew) break;
  }
  if (options.bestEffort) {
    if (report) *report = {lastError, lastCells[0], lastCells[1], false};
    return last;
  }
  std::ostringstream msg;
  msg << "fit: the B-spline fit did not reach the tolerance " << options.tolerance << " (error "
      << lastError << " with at most " << options.maxCells << " cells per direction)";
  throw NotConverged(msg.str());
}

std::vector<double> knotBreaks(const Handle(Geom_BSplineSurface)& surface, int dir) {
  const int n = dir == 0 ? surface->NbUKnots() : surface->NbVKnots();
  std::vector<double> r(n);
  for (int i = 1; i <= n; ++i) r[i - 1] = dir == 0 ? surface->UKnot(i) : surface->VKnot(i);
  return r;
}

}  // namespace tracer
