#include "tracer/track/boundary_pieces.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <set>

#include "tracer/core/error.h"
#include "tracer/geometry/piecewise_fit.h"
#include "tracer/track/motion_forms.h"

namespace tracer {
namespace {

bool onEdge(const ParamBox& cell, int dir, int end, double value) {
  const double c = end == 0 ? cell.lower(dir) : cell.upper(dir);
  return std::abs(c - value) <= 1e-12 * (1 + std::abs(value));
}

// The hull of the rational piece N / D: the convex hull of the coefficient points.
void boundingBox(EdgePiece& p) {
  const Bernstein D = p.D.elevated(p.N[0].degrees());
  p.lo = Vec3::Constant(1e300);
  p.hi = Vec3::Constant(-1e300);
  for (size_t f = 0; f < D.size(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const double x = p.N[k].coeffs()[f] / D.coeffs()[f];
      p.lo[k] = std::min(p.lo[k], x);
      p.hi[k] = std::max(p.hi[k], x);
    }
  }
}

std::vector<EdgePiece> trimPieces(const DeformingSurface& s, const BoundaryCurve& c, double t0,
                                  double t1, double tolerance) {
  // Position and field on the same pieces; the field's error moves X by |t| times as much.
  const double reach = std::max({std::abs(t0), std::abs(t1), 1e-300});
  Eigen::VectorXd tol(6);
  tol << Eigen::Vector3d::Constant(tolerance), Eigen::Vector3d::Constant(tolerance / reach);
  // In the face's own frame (before a rigid motion, which moves the forms exactly below).
  const auto f = [&](double w) {
    const DeformedD1 d = s.bodyD1(c.point(w), 0);
    Eigen::VectorXd r(6);
    r << d.X, d.U;
    return r;
  };
  std::vector<EdgePiece> out;
  for (const BezierPiece& b : fitPiecewise(f, c.w0, c.w1, tol)) {
    EdgePiece p;
    p.w0 = b.a;
    p.w1 = b.b;
    p.exact = false;
    const int d = static_cast<int>(b.poles.rows()) - 1;
    for (int k = 0; k < 3; ++k) {
      p.N[k] = Bernstein({d, 1});
      for (int j = 0; j <= d; ++j) {
        p.N[k].at({j, 0}) = b.poles(j, k) + t0 * b.poles(j, 3 + k);
        p.N[k].at({j, 1}) = b.poles(j, k) + t1 * b.poles(j, 3 + k);
      }
    }
    p.D = Bernstein({0, 0}, 1.0);
    if (const RigidMotion* m = s.motion()) applyMotion(motionForms(*m, t0, t1), p.N, p.D, 2, 1);
    boundingBox(p);
    out.push_back(p);
  }
  return out;
}

}  // namespace

std::vector<EdgePiece> edgePieces(const DeformingSurface& s, const BoundaryCurve& c,
                                  const std::vector<DeformedCell>& cells, double t0, double t1,
                                  double tolerance) {
  if (!c.iso()) return trimPieces(s, c, t0, t1, tolerance);
  std::vector<EdgePiece> out;
  for (const DeformedCell& cell : cells) {
    if (!onEdge(cell.box, c.dir, c.end, c.value)) continue;
    EdgePiece p;
    p.w0 = cell.box.lower(c.running());
    p.w1 = cell.box.upper(c.running());
    for (int k = 0; k < 3; ++k) p.N[k] = sliceVariable(cell.N[k], c.dir, c.end);
    p.D = sliceVariable(cell.D, c.dir, c.end);
    boundingBox(p);
    out.push_back(p);
  }
  return out;
}

}  // namespace tracer
