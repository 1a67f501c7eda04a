#include "tracer/geometry/fit_surface.h"

#include <BSplCLib.hxx>
#include <TColStd_Array1OfInteger.hxx>
#include <TColStd_Array1OfReal.hxx>
#include <TColgp_Array2OfPnt.hxx>
#include <math_Matrix.hxx>

#include <Eigen/LU>
#include <algorithm>
#include <vector>

#include "tracer/core/error.h"

namespace tracer {
namespace {

constexpr int kDegree = 3;

// Not-a-knot cubic interpolation at n >= 4 uniform sites on [a, b].
struct Interpolation1D {
  std::vector<double> sites;      // n parameters
  std::vector<double> knots;      // distinct knots
  std::vector<int> mults;         // their multiplicities
  Eigen::PartialPivLU<Eigen::MatrixXd> lu;

  Interpolation1D(double a, double b, int n) {
    sites.resize(n);
    for (int i = 0; i < n; ++i) sites[i] = a + (b - a) * i / (n - 1);
    sites.back() = b;
    // Knots: a (x4), sites[2..n-3], b (x4): n basis functions.
    knots.push_back(a);
    mults.push_back(kDegree + 1);
    for (int i = 2; i <= n - 3; ++i) {
      knots.push_back(sites[i]);
      mults.push_back(1);
    }
    knots.push_back(b);
    mults.push_back(kDegree + 1);

    TColStd_Array1OfReal flat(1, n + kDegree + 1);
    int k = 1;
    for (size_t i = 0; i < knots.size(); ++i)
      for (int m = 0; m < mults[i]; ++m) flat(k++) = knots[i];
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
                                              FitReport* report) {
  int cells = std::max(options.initialCells, kDegree + 1);
  double lastError = 0;
  while (cells <= options.maxCells) {
    const Interpolation1D iu(box.u0, box.u1, cells + 1), iv(box.v0, box.v1, cells + 1);
    Handle(Geom_BSplineSurface) fit = interpolate(f, iu, iv);
    // Check at cell centres and edge midpoints, where interpolation errors peak.
    double err = 0;
    for (int i = 0; i <= 2 * cells && err <= options.tolerance; ++i) {
      for (int j = 0; j <= 2 * cells; ++j) {
        if (i % 2 == 0 && j % 2 == 0) continue;  // grid sites are exact
        const Vec2 s(box.u0 + box.extent(0) * i / (2.0 * cells),
                     box.v0 + box.extent(1) * j / (2.0 * cells));
        const gp_Pnt p = fit->Value(s.x(), s.y());
        err = std::max(err, (Vec3(p.X(), p.Y(), p.Z()) - f(s)).norm());
      }
    }
    lastError = err;
    if (err <= options.tolerance) {
      if (report) *report = {err, cells, cells};
      return fit;
    }
    cells *= 2;
  }
  throw NotConverged("fit: the B-spline fit did not reach the tolerance " +
                     std::to_string(options.tolerance) + " (error " + std::to_string(lastError) +
                     " with " + std::to_string(options.maxCells) + " cells per direction)");
}

}  // namespace tracer
