// Faces for the static intersection and contact tests, each with its answer known exactly:
// polynomial graphs z = f(x, y) as exact Bezier patches, plane squares in any position, and a
// sheet of separate B-spline bumps.
#pragma once

#include <BRepBuilderAPI_MakeFace.hxx>
#include <Eigen/Dense>
#include <Geom_BSplineSurface.hxx>
#include <Geom_Plane.hxx>
#include <TColStd_Array1OfInteger.hxx>
#include <TColStd_Array1OfReal.hxx>
#include <TColgp_Array2OfPnt.hxx>
#include <functional>
#include <vector>

#include "tracer/geometry/surface.h"

namespace tracer::contacttest {

// The graph z = f(x, y) over [x0, x1] x [y0, y1] of a polynomial f of degree at most du in x and
// dv in y, as one Bezier patch (a B-spline without interior knots): x and y are affine in the
// patch's parameters, and f's Bernstein coefficients are read off by interpolation at the
// uniform nodes (exact up to rounding). The parameters are (s, t) in [0, 1]^2.
inline TopoDS_Face graphFace(int du, int dv, double x0, double x1, double y0, double y1,
                             const std::function<double(double, double)>& f) {
  auto basis = [](int n) {
    Eigen::MatrixXd B(n + 1, n + 1);
    for (int i = 0; i <= n; ++i) {
      const double s = n == 0 ? 0.0 : double(i) / n;
      for (int j = 0; j <= n; ++j) {
        double binom = 1;
        for (int k = 1; k <= j; ++k) binom = binom * (n - j + k) / k;
        B(i, j) = binom * std::pow(s, j) * std::pow(1 - s, n - j);
      }
    }
    return B;
  };
  const Eigen::MatrixXd Bu = basis(du), Bv = basis(dv);
  Eigen::MatrixXd F(du + 1, dv + 1);
  for (int i = 0; i <= du; ++i)
    for (int j = 0; j <= dv; ++j)
      F(i, j) = f(x0 + (x1 - x0) * i / std::max(du, 1), y0 + (y1 - y0) * j / std::max(dv, 1));
  // F = Bu C Bv^T.
  const Eigen::MatrixXd C = Bu.fullPivLu().solve(Bv.fullPivLu().solve(F.transpose()).transpose());
  TColgp_Array2OfPnt poles(1, du + 1, 1, dv + 1);
  for (int i = 0; i <= du; ++i)
    for (int j = 0; j <= dv; ++j)
      poles(i + 1, j + 1) = gp_Pnt(x0 + (x1 - x0) * i / std::max(du, 1), y0 + (y1 - y0) * j / std::max(dv, 1), C(i, j));
  TColStd_Array1OfReal knots(1, 2);
  TColStd_Array1OfInteger mu(1, 2), mv(1, 2);
  knots(1) = 0, knots(2) = 1;
  mu(1) = mu(2) = du + 1;
  mv(1) = mv(2) = dv + 1;
  Handle(Geom_BSplineSurface) s = new Geom_BSplineSurface(poles, knots, knots, mu, mv, du, dv);
  return BRepBuilderAPI_MakeFace(s, 1e-7).Face();
}

// The square of half side `half` centred at c in the plane with normal n.
inline TopoDS_Face planeSquare(const Vec3& c, const Vec3& n, double half) {
  Handle(Geom_Plane) p = new Geom_Plane(gp_Pnt(c.x(), c.y(), c.z()), gp_Dir(n.x(), n.y(), n.z()));
  return BRepBuilderAPI_MakeFace(p, -half, half, -half, half, 1e-7).Face();
}

// The uniform cubic B-spline basis function centred at 0 with knots -2..2 (unit spacing):
// its largest value is 2/3, at 0.
inline double cubicBump(double t) {
  t = std::abs(t);
  if (t >= 2) return 0;
  if (t >= 1) return std::pow(2 - t, 3) / 6;
  return 2.0 / 3 - t * t + 0.5 * t * t * t;
}

// A bicubic B-spline graph over [0, n - 3]^2 with n x n poles on uniform knots 0..n-3 (clamped
// at the ends), x = u and y = v exactly (poles at the Greville abscissae), and zero height but
// for the poles (i, j) given: each of height h gives the bump z = h B(x - i + 1) B(y - j + 1)
// (B = cubicBump; its peak h 4/9 at (i - 1, j - 1)) on its own support of 4 x 4 spans, when the
// bumps' indices are 4 or more apart and 3 or more from the sheet's ends.
struct Bump {
  int i, j;
  double height;
};
inline TopoDS_Face bumpSheetFace(int n, const std::vector<Bump>& bumps) {
  const int spans = n - 3;
  TColStd_Array1OfReal knots(1, spans + 1);
  TColStd_Array1OfInteger mults(1, spans + 1);
  for (int k = 0; k <= spans; ++k) {
    knots(k + 1) = k;
    mults(k + 1) = (k == 0 || k == spans) ? 4 : 1;
  }
  // Greville abscissae: the mean of three consecutive knots of the full knot vector.
  std::vector<double> flat;
  for (int k = 0; k <= spans; ++k)
    for (int m = 0; m < mults(k + 1); ++m) flat.push_back(k);
  std::vector<double> greville(n);
  for (int i = 0; i < n; ++i) greville[i] = (flat[i + 1] + flat[i + 2] + flat[i + 3]) / 3;
  TColgp_Array2OfPnt poles(1, n, 1, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) poles(i + 1, j + 1) = gp_Pnt(greville[i], greville[j], 0);
  for (const Bump& b : bumps) poles(b.i + 1, b.j + 1).SetZ(b.height);
  Handle(Geom_BSplineSurface) s = new Geom_BSplineSurface(poles, knots, knots, mults, mults, 3, 3);
  return BRepBuilderAPI_MakeFace(s, 1e-7).Face();
}

}  // namespace tracer::contacttest
