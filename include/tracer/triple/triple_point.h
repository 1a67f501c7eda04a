// Local differential geometry of the triple points of three deforming surfaces A, B, C
// (FORMULATION §7, paper §5.2): X(s,t) = X^(s^,t) = X~(s~,t).
//
// A triple point is a point y = (s0, s1, s^0, s^1, s~0, s~1, t) of R^7 (TripleVector, in this
// order) where the six functions F(y) = (X^ - X, X~ - X) vanish. Their zero set T is a curve
// (a 1-manifold) in R^7; its tangent is the kernel of the 6x7 Jacobian
//     J = ( -X_0 -X_1 X^_0 X^_1  0    0    dU^ )     dU^ = U^ - U
//         ( -X_0 -X_1  0    0   X~_0 X~_1  dU~ )     dU~ = U~ - U
// written by 6x6 minors (a generalised cross product), oriented so that its t-component is
// [N N^ N~] (the triple product of the three unnormalised normals; checked in the tests).
#pragma once

#include <Eigen/Core>
#include <memory>

#include "tracer/core/types.h"
#include "tracer/geometry/deforming_surface.h"

namespace tracer {

using TripleVector = Eigen::Matrix<double, 7, 1>;  // (s, s^, s~, t)
using TripleResidual = Eigen::Matrix<double, 6, 1>;
using TripleJacobian = Eigen::Matrix<double, 6, 7>;

// One triple point at one time.
struct TriplePoint {
  Vec2 uvA = Vec2::Zero(), uvB = Vec2::Zero(), uvC = Vec2::Zero();  // parameters on A, B, C
  double t = 0;
  Vec3 point = Vec3::Zero();  // the mean of X, X^ and X~
  // A number that stays with the point from frame to frame (-1: not tracked). The two points of
  // a created pair get new numbers.
  int id = -1;

  TripleVector vector() const;
  static TriplePoint fromVector(const TripleVector& y);
};

// The three surfaces, shared.
class TripleSurfaces {
 public:
  // Throws InvalidInput for a null surface.
  TripleSurfaces(std::shared_ptr<const DeformingSurface> a, std::shared_ptr<const DeformingSurface> b,
                 std::shared_ptr<const DeformingSurface> c);

  const DeformingSurface& a() const { return *a_; }
  const DeformingSurface& b() const { return *b_; }
  const DeformingSurface& c() const { return *c_; }
  // The surface that owns parameter k (0..5) of a TripleVector.
  const DeformingSurface& owner(int k) const { return k < 2 ? *a_ : k < 4 ? *b_ : *c_; }
  // A length scale: the smallest of the three surfaces' sizes.
  double size() const { return size_; }

  // F(y) = (X^ - X, X~ - X).
  TripleResidual residual(const TripleVector& y) const;
  // The 6x7 Jacobian J of F (columns s0, s1, s^0, s^1, s~0, s~1, t).
  TripleJacobian jacobian(const TripleVector& y) const;
  // The tangent of T: component i is (-1)^i det(J without column i), so J T = 0 and
  // T[6] = [N N^ N~]. Not normalised (it vanishes where J loses rank).
  TripleVector tangent(const TripleVector& y) const;
  // [N N^ N~] at y, and its gradient in the 7 variables (from the second derivatives).
  double tripleProduct(const TripleVector& y) const;
  TripleVector tripleProductGradient(const TripleVector& y) const;

  // The point with its parameters wrapped on each surface (periodic directions, poles), its
  // 3D point set.
  TriplePoint point(const TripleVector& y) const;
  TripleVector wrap(const TripleVector& y) const;
  // True if every parameter lies in its surface's box up to `slack` (relative to the extents).
  bool inside(const TripleVector& y, double slack = 1e-9) const;

 private:
  std::shared_ptr<const DeformingSurface> a_, b_, c_;
  double size_ = 1;
};

struct TripleRefineResult {
  bool converged = false;
  int iterations = 0;
  double residual = 0;  // max(|X^ - X|, |X~ - X|) at the end
};

// Newton on F = 0 at fixed t (the 6x6 left block of J); updates y in place (wrapped).
// Converged when the residual is below `tolerance` (absolute). Fails where the 6x6 block is
// singular: a pair event ([N N^ N~] = 0) or a singular parametrisation.
TripleRefineResult refineTriplePoint(const TripleSurfaces& s, TripleVector& y, double tolerance,
                                     int maxIterations = 12);

}  // namespace tracer
