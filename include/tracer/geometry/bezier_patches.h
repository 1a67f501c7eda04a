// A B-spline surface split into its rational Bezier patches (OCCT's
// GeomConvert_BSplineSurfaceToBezierSurface), kept in homogeneous form (w P, w).
//
// Two uses: fast evaluation with first and second derivatives (a patch lookup and a Bernstein
// sum, several times cheaper than Geom_BSplineSurface::D2, which re-derives the span's
// polynomial on every call), and the Bernstein coefficients that the transition solver needs.
#pragma once

#include <Geom_BSplineSurface.hxx>

#include <Eigen/Core>
#include <array>
#include <vector>

#include "tracer/core/types.h"

namespace tracer {

using Vec4 = Eigen::Vector4d;

struct PatchJet;
struct BezierPatch;
// Evaluates a patch at (u, v) of its knot span, to one derivative order.
using PatchEvaluator = void (*)(const BezierPatch&, double, double, PatchJet&);

struct BezierPatch {
  int degreeU = 0, degreeV = 0;
  double u0 = 0, u1 = 1, v0 = 0, v1 = 1;  // the patch's knot span
  // (degreeU + 1) x (degreeV + 1) homogeneous control points (w x, w y, w z, w), row i = u index.
  std::vector<Vec4> poles;
  const Vec4& pole(int i, int j) const { return poles[i * (degreeV + 1) + j]; }
  // Its evaluation of derivative orders 0, 1 and 2 (chosen for its degrees by BezierPatches).
  std::array<PatchEvaluator, 3> evaluators{};
};

// Position and derivatives up to second order (second ones only when asked).
struct PatchJet {
  Vec3 p, du, dv, duu, duv, dvv;
};

class BezierPatches {
 public:
  explicit BezierPatches(const Handle(Geom_BSplineSurface)& surface);

  int countU() const { return static_cast<int>(uKnots_.size()) - 1; }
  int countV() const { return static_cast<int>(vKnots_.size()) - 1; }
  const BezierPatch& patch(int i, int j) const { return patches_[i * countV() + j]; }
  bool rational() const { return rational_; }
  // Patch boundaries (distinct knots) in direction dir.
  const std::vector<double>& knots(int dir) const { return dir == 0 ? uKnots_ : vKnots_; }
  // Indices of the patch that holds (u, v) (end patches for points outside).
  int locateU(double u) const;
  int locateV(double v) const;

  // Evaluates at (u, v) in the B-spline's own domain (no wrapping here); outside it, the
  // end patches extrapolate. order is 0, 1 or 2.
  void evaluate(double u, double v, int order, PatchJet& out) const;

 private:
  std::vector<double> uKnots_, vKnots_;  // distinct knots, patch boundaries
  std::vector<BezierPatch> patches_;
  bool rational_ = false;
};

}  // namespace tracer
