// Local differential geometry of the intersection of two deforming surfaces A and B
// (FORMULATION §2-4): the residual d = X^ - X, the evolution velocity of an intersection point
// (Algorithm 1 with the fields zeta, eta or chi), and refinement onto the exact intersection.
//
// Notation: A is X(s,t), B is X^(s^,t); a Sample holds (s, s^) and its 3D point.
#pragma once

#include <limits>
#include <memory>
#include <utility>

#include "tracer/core/types.h"
#include "tracer/geometry/deforming_surface.h"

namespace tracer {

// One sample of an intersection curve at some time.
struct Sample {
  Vec2 s = Vec2::Zero();   // parameters on A
  Vec2 sh = Vec2::Zero();  // parameters on B
  Vec3 p = Vec3::Zero();   // 3D point: the midpoint of X(s,t) and X^(s^,t)
  Vec3 tangent = Vec3::Zero();  // unit tangent N x N^ / |N x N^| (consistent along a loop)
};

// Which evolution vector field moves the intersection points (paper §2).
enum class EvolutionField {
  Zeta,  // velocity decomposed in A's basis {U, X_0, X_1}: Algorithm 1
  Eta,   // the same in B's basis {U^, X^_0, X^_1}
  Chi,   // front propagation: the velocity has no component along the curve
};

// Parameter velocities (ds/dt, ds^/dt) and the 3D velocity of an intersection point.
struct Velocity {
  Vec2 ds = Vec2::Zero(), dsh = Vec2::Zero();
  Vec3 dp = Vec3::Zero();
};

struct RefineResult {
  bool converged = false;
  int iterations = 0;
  double residual = 0;  // |X^ - X| at the end
  double initialResidual = 0;  // |X^ - X| before the first step
};

class IntersectionPair {
 public:
  IntersectionPair(std::shared_ptr<const DeformingSurface> a,
                   std::shared_ptr<const DeformingSurface> b);

  const DeformingSurface& a() const { return *a_; }
  const DeformingSurface& b() const { return *b_; }
  // A length scale of the pair (smaller of the two surfaces' sizes).
  double size() const { return size_; }

  // d(s, s^, t) = X^(s^,t) - X(s,t).
  Vec3 residual(const Sample& q, double t) const;

  // Velocity of the intersection point q at time t along `field`. Returns false where the
  // field's linear systems are singular (coincident tangent planes: a transition point; or a
  // singular parametrisation), leaving `v` unset.
  bool velocity(const Sample& q, double t, EvolutionField field, Velocity& v) const;
  // The same from the surfaces' derivatives at the sample (x on A, y on B), already evaluated.
  bool velocity(const DeformedD1& x, const DeformedD1& y, EvolutionField field, Velocity& v) const;

  // Minimum-norm Gauss-Newton on d(s, s^) = 0 at fixed t (equivalent to Algorithm 2, with
  // quadratic convergence). Updates q (parameters wrapped, p and tangent set) in place.
  // Where it converges, jets (if not null) receives both surfaces' derivatives at the result.
  RefineResult refine(Sample& q, double t, double tolerance, int maxIterations,
                      std::pair<DeformedD1, DeformedD1>* jets = nullptr) const;

  // Newton on d = 0 together with (X - c).n = 0: the intersection point on the plane through c
  // with normal n. Used to measure how far a fitted curve is from the exact intersection.
  RefineResult refineOnPlane(Sample& q, double t, const Vec3& c, const Vec3& n, double tolerance,
                             int maxIterations) const;

  // Sets q.p and q.tangent from q's parameters.
  void updateGeometry(Sample& q, double t) const;

  // Parameters of the point of surface `side` (0: A, 1: B) at time t nearest to P, by
  // Gauss-Newton from `s`. Used where a parametrisation is nearly singular (near a pole),
  // where parameter velocities blow up but positions do not.
  bool projectOnto(int side, const Vec3& P, double t, Vec2& s) const;

  // A sample whose parameters lie the fraction f of the way from a to b on both surfaces at
  // time t (across seams the short way; across a pole, projected from the chord); geometry
  // unset, to be refined.
  Sample between(const Sample& a, const Sample& b, double f, double t) const;

 private:
  // Records a converged refinement: point, tangent and the derivative jets.
  static void setConverged(Sample& q, double t, const DeformedD1& x, const DeformedD1& y);

  std::shared_ptr<const DeformingSurface> a_, b_;
  double size_ = 1;
};

}  // namespace tracer
