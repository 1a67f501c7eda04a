// Shared helpers for the geometry tests: face builders with known analytic answers, random
// parameter sampling away from patch boundaries, and finite-difference references.
#pragma once

#include <BRepBuilderAPI_MakeEdge.hxx>
#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepPrimAPI_MakeCone.hxx>
#include <BRepPrimAPI_MakeCylinder.hxx>
#include <BRepPrimAPI_MakePrism.hxx>
#include <BRepPrimAPI_MakeRevol.hxx>
#include <BRepPrimAPI_MakeSphere.hxx>
#include <BRep_Tool.hxx>
#include <Geom_BSplineSurface.hxx>
#include <Geom_BezierCurve.hxx>
#include <Geom_ConicalSurface.hxx>
#include <Geom_CylindricalSurface.hxx>
#include <Geom_Surface.hxx>
#include <Precision.hxx>
#include <TColStd_Array1OfInteger.hxx>
#include <TColStd_Array1OfReal.hxx>
#include <TColStd_Array2OfReal.hxx>
#include <TColgp_Array1OfPnt.hxx>
#include <TColgp_Array2OfPnt.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Face.hxx>
#include <TopoDS_Shape.hxx>
#include <gp_Ax1.hxx>
#include <gp_Ax2.hxx>
#include <gp_Pnt.hxx>
#include <gp_Vec.hxx>

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "tracer/core/types.h"
#include "tracer/geometry/surface.h"

namespace tracer::geomtest {

inline Vec3 toVec(const gp_Pnt& p) { return {p.X(), p.Y(), p.Z()}; }
inline Vec3 toVec(const gp_Vec& v) { return {v.X(), v.Y(), v.Z()}; }
inline gp_Pnt toPnt(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

// The first face of `shape` whose underlying surface is of type T (nullptr type: any face).
template <class T>
TopoDS_Face faceOfType(const TopoDS_Shape& shape) {
  for (TopExp_Explorer it(shape, TopAbs_FACE); it.More(); it.Next()) {
    const TopoDS_Face f = TopoDS::Face(it.Current());
    TopLoc_Location loc;
    if (BRep_Tool::Surface(f, loc)->IsKind(STANDARD_TYPE(T))) return f;
  }
  return TopoDS_Face();
}

inline TopoDS_Face firstFace(const TopoDS_Shape& shape) {
  TopExp_Explorer it(shape, TopAbs_FACE);
  return it.More() ? TopoDS::Face(it.Current()) : TopoDS_Face();
}

// ---- Analytic faces ------------------------------------------------------------------------

struct SphereSpec {
  Vec3 centre{0.3, -0.2, 0.5};
  double R = 1.5;
};
inline TopoDS_Face makeSphereFace(const SphereSpec& s = {}) {
  return firstFace(BRepPrimAPI_MakeSphere(toPnt(s.centre), s.R).Shape());
}

// Cylinder about the z axis through the origin, radius r, z in [0, h], angle in [0, angle].
inline TopoDS_Face makeCylinderFace(double r, double h, double angle = 2 * M_PI) {
  const TopoDS_Shape solid = angle >= 2 * M_PI ? BRepPrimAPI_MakeCylinder(r, h).Shape()
                                               : BRepPrimAPI_MakeCylinder(r, h, angle).Shape();
  return faceOfType<Geom_CylindricalSurface>(solid);
}

// Cone about z: radius R1 at z = 0, R2 at z = H.
inline TopoDS_Face makeConeFace(double R1, double R2, double H) {
  return faceOfType<Geom_ConicalSurface>(BRepPrimAPI_MakeCone(R1, R2, H).Shape());
}

// Surface of revolution about z of the parabola rho = 1 + z^2/4, z in [0, 2] (a quadratic
// Bezier profile in the xz plane: poles (1,0,0), (1,0,1), (2,0,2)).
inline double revolutionRho(double z) { return 1 + z * z / 4; }
inline TopoDS_Face makeRevolutionFace() {
  TColgp_Array1OfPnt poles(1, 3);
  poles(1) = gp_Pnt(1, 0, 0);
  poles(2) = gp_Pnt(1, 0, 1);
  poles(3) = gp_Pnt(2, 0, 2);
  Handle(Geom_BezierCurve) c = new Geom_BezierCurve(poles);
  const TopoDS_Edge e = BRepBuilderAPI_MakeEdge(c).Edge();
  return firstFace(BRepPrimAPI_MakeRevol(e, gp_Ax1(gp_Pnt(0, 0, 0), gp_Dir(0, 0, 1))).Shape());
}

// Extrusion of the parabola y = 2x - x^2, x in [0, 2], z = 0 (Bezier poles (0,0,0), (1,2,0),
// (2,0,0)) along the vector kPrismDir.
inline const Vec3 kPrismDir(0.3, 0.2, 2.0);
inline TopoDS_Face makePrismFace() {
  TColgp_Array1OfPnt poles(1, 3);
  poles(1) = gp_Pnt(0, 0, 0);
  poles(2) = gp_Pnt(1, 2, 0);
  poles(3) = gp_Pnt(2, 0, 0);
  Handle(Geom_BezierCurve) c = new Geom_BezierCurve(poles);
  const TopoDS_Edge e = BRepBuilderAPI_MakeEdge(c).Edge();
  return firstFace(
      BRepPrimAPI_MakePrism(e, gp_Vec(kPrismDir.x(), kPrismDir.y(), kPrismDir.z())).Shape());
}
// Residual of the prism's implicit equation (zero on the surface).
inline double prismResidual(const Vec3& p) {
  const double s = p.z() / kPrismDir.z();
  const double x0 = p.x() - s * kPrismDir.x(), y0 = p.y() - s * kPrismDir.y();
  return y0 - (2 * x0 - x0 * x0);
}

// A rational B-spline surface of revolution: the 9-pole NURBS unit circle (knots 0, 1/4, 1/2,
// 3/4, 1 with multiplicities 3,2,2,2,3) in u times the quadratic profile (rho, z) with poles
// (1, 0), (1.5, 1), (1, 2) in v, so rho = 1 + v(1-v), z = 2v, i.e. rho = 1 + z/2 (1 - z/2).
inline double nurbsRho(double z) { return 1 + z / 2 * (1 - z / 2); }
inline Handle(Geom_BSplineSurface) makeNurbsRevolution() {
  const double cx[9] = {1, 1, 0, -1, -1, -1, 0, 1, 1};
  const double cy[9] = {0, 1, 1, 1, 0, -1, -1, -1, 0};
  const double h = std::sqrt(0.5);
  const double cw[9] = {1, h, 1, h, 1, h, 1, h, 1};
  const double rj[3] = {1, 1.5, 1}, zj[3] = {0, 1, 2};
  TColgp_Array2OfPnt poles(1, 9, 1, 3);
  TColStd_Array2OfReal weights(1, 9, 1, 3);
  for (int i = 0; i < 9; ++i) {
    for (int j = 0; j < 3; ++j) {
      poles(i + 1, j + 1) = gp_Pnt(rj[j] * cx[i], rj[j] * cy[i], zj[j]);
      weights(i + 1, j + 1) = cw[i];
    }
  }
  TColStd_Array1OfReal uk(1, 5), vk(1, 2);
  TColStd_Array1OfInteger um(1, 5), vm(1, 2);
  const double uks[5] = {0, 0.25, 0.5, 0.75, 1};
  const int ums[5] = {3, 2, 2, 2, 3};
  for (int i = 0; i < 5; ++i) uk(i + 1) = uks[i], um(i + 1) = ums[i];
  vk(1) = 0, vk(2) = 1, vm(1) = vm(2) = 3;
  return new Geom_BSplineSurface(poles, weights, uk, vk, um, vm, 2, 2);
}

// A B-spline surface with pseudo-random poles (and weights when `rational`) on the given knots.
inline Handle(Geom_BSplineSurface) makeRandomBSpline(unsigned seed, int du, int dv,
                                                     const std::vector<double>& uKnots,
                                                     const std::vector<int>& uMults,
                                                     const std::vector<double>& vKnots,
                                                     const std::vector<int>& vMults,
                                                     bool rational, bool uPeriodic = false) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.3, 0.3), weight(0.5, 2.0);
  auto count = [](const std::vector<int>& m, int degree, bool periodic) {
    int sum = 0;
    for (int x : m) sum += x;
    return periodic ? sum - m.back() : sum - degree - 1;
  };
  const int nu = count(uMults, du, uPeriodic), nv = count(vMults, dv, false);
  TColgp_Array2OfPnt poles(1, nu, 1, nv);
  TColStd_Array2OfReal weights(1, nu, 1, nv);
  for (int i = 1; i <= nu; ++i) {
    for (int j = 1; j <= nv; ++j) {
      const double a = 2 * M_PI * (i - 1) / nu;
      // A wavy sheet (or, periodic in u, a wavy tube) so that the normal never vanishes.
      const Vec3 base = uPeriodic ? Vec3(std::cos(a), std::sin(a), 0.5 * (j - 1))
                                  : Vec3(0.5 * (i - 1), 0.5 * (j - 1), 0);
      poles(i, j) = gp_Pnt(base.x() + 0.3 * jitter(rng), base.y() + 0.3 * jitter(rng),
                           base.z() + jitter(rng));
      weights(i, j) = rational ? weight(rng) : 1.0;
    }
  }
  TColStd_Array1OfReal uk(1, static_cast<int>(uKnots.size())), vk(1, static_cast<int>(vKnots.size()));
  TColStd_Array1OfInteger um(1, static_cast<int>(uMults.size())), vm(1, static_cast<int>(vMults.size()));
  for (size_t i = 0; i < uKnots.size(); ++i) uk(static_cast<int>(i) + 1) = uKnots[i], um(static_cast<int>(i) + 1) = uMults[i];
  for (size_t i = 0; i < vKnots.size(); ++i) vk(static_cast<int>(i) + 1) = vKnots[i], vm(static_cast<int>(i) + 1) = vMults[i];
  if (rational) return new Geom_BSplineSurface(poles, weights, uk, vk, um, vm, du, dv, uPeriodic, false);
  return new Geom_BSplineSurface(poles, uk, vk, um, vm, du, dv, uPeriodic, false);
}

inline TopoDS_Face makeFace(const Handle(Geom_Surface)& s) {
  return BRepBuilderAPI_MakeFace(s, Precision::Confusion()).Face();
}

// ---- Sampling ------------------------------------------------------------------------------

// Patch boundaries (distinct knots) of a surface in direction dir.
inline std::vector<double> patchKnots(const Surface& s, int dir) {
  std::vector<double> k;
  const BezierPatches& p = s.patches();
  const int n = dir == 0 ? p.countU() : p.countV();
  for (int i = 0; i < n; ++i) {
    const BezierPatch& b = dir == 0 ? p.patch(i, 0) : p.patch(0, i);
    if (i == 0) k.push_back(dir == 0 ? b.u0 : b.v0);
    k.push_back(dir == 0 ? b.u1 : b.v1);
  }
  return k;
}

inline bool near(const std::vector<double>& knots, double x, double dist) {
  for (double k : knots)
    if (std::abs(x - k) < dist) return true;
  return false;
}

class Sampler {
 public:
  explicit Sampler(unsigned seed) : rng_(seed) {}
  double uniform(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng_); }
  // A point of the box, `margin` (a fraction of the extent) away from its sides.
  Vec2 inBox(const ParamBox& b, double margin = 0) {
    return {uniform(b.u0 + margin * b.extent(0), b.u1 - margin * b.extent(0)),
            uniform(b.v0 + margin * b.extent(1), b.v1 - margin * b.extent(1))};
  }
  // A point of the surface's box at least `dist` away from every patch boundary.
  Vec2 awayFromKnots(const Surface& s, double dist, double margin = 0) {
    const auto ku = patchKnots(s, 0), kv = patchKnots(s, 1);
    for (;;) {
      const Vec2 p = inBox(s.box(), margin);
      if (!near(ku, p.x(), dist) && !near(kv, p.y(), dist)) return p;
    }
  }

 private:
  std::mt19937 rng_;
};

// |a - b| <= tol * max(1, |b|): relative for large values, absolute for small ones.
inline ::testing::AssertionResult closeRel(const Vec3& a, const Vec3& b, double tol,
                                           const std::string& what = "") {
  const double err = (a - b).norm(), bound = tol * std::max(1.0, b.norm());
  if (err <= bound) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << what << ": |a - b| = " << err << " > " << bound << "\n  a = " << a.transpose()
         << "\n  b = " << b.transpose();
}

// Central differences of a vector function of s in direction dir.
inline Vec3 centralDiff(const std::function<Vec3(const Vec2&)>& f, const Vec2& s, int dir,
                        double h) {
  Vec2 e = Vec2::Zero();
  e[dir] = h;
  return (f(s + e) - f(s - e)) / (2 * h);
}
inline Vec3 secondDiff(const std::function<Vec3(const Vec2&)>& f, const Vec2& s, int dir,
                       double h) {
  Vec2 e = Vec2::Zero();
  e[dir] = h;
  return (f(s + e) - 2 * f(s) + f(s - e)) / (h * h);
}
inline Vec3 mixedDiff(const std::function<Vec3(const Vec2&)>& f, const Vec2& s, double h) {
  const Vec2 a(h, h), b(h, -h);
  return (f(s + a) - f(s + b) - f(s - b) + f(s - a)) / (4 * h * h);
}

}  // namespace tracer::geomtest
