// Offset vector fields U(s) on a base surface's parameter box, for generalized offsets
// X(s,t) = x(s) + t U(s) (FORMULATION §1).
//
// Kinds: static (U = 0), translation (U = v), morph (U = y(phi(s)) - x(s), with phi the affine
// map between the two boxes), normal offset (a bicubic B-spline fitted to d n(s)), and explicit
// vector poles on the base surface's own knots. All are immutable and shareable.
#pragma once

#include <Geom_BSplineSurface.hxx>

#include <memory>
#include <string>
#include <vector>

#include "tracer/core/types.h"
#include "tracer/geometry/surface.h"

namespace tracer {

struct FieldD1 {
  Vec3 u = Vec3::Zero(), du = Vec3::Zero(), dv = Vec3::Zero();
};
struct FieldD2 : FieldD1 {
  Vec3 duu = Vec3::Zero(), duv = Vec3::Zero(), dvv = Vec3::Zero();
};

enum class FieldKind { Static, Translation, Morph, NormalOffset, Poles };

class OffsetField {
 public:
  virtual ~OffsetField() = default;
  virtual FieldKind kind() const = 0;
  // U and its first (and second) derivatives at base parameter s.
  virtual FieldD1 d1(const Vec2& s) const = 0;
  virtual FieldD2 d2(const Vec2& s) const = 0;
  Vec3 value(const Vec2& s) const { return d1(s).u; }
  // For translations: the constant vector; zero for Static.
  virtual Vec3 constant() const { return Vec3::Zero(); }
  virtual std::string describe() const = 0;

  // Piecewise-polynomial forms, for the Bernstein-based transition solver.
  // B-spline fields (normal offset, poles): their Bezier patches on the base's parameters.
  virtual const BezierPatches* bezierPatches() const { return nullptr; }
  // Morphs: the target surface, reached from base parameters through targetParameter().
  virtual const Surface* morphTarget() const { return nullptr; }
  virtual Vec2 targetParameter(const Vec2& s) const { return s; }
  // Fields affine in the base's point, U(s) = A x(s) + b (the exact normal offsets of spheres,
  // cylinders and planes): sets A and b and returns true; false for every other field.
  virtual bool affineInPoint(Eigen::Matrix3d& /*A*/, Vec3& /*b*/) const { return false; }
};

using OffsetFieldPtr = std::shared_ptr<const OffsetField>;

OffsetFieldPtr makeStaticField();

// Throws InvalidInput for a zero or non-finite vector (use Static for no motion).
OffsetFieldPtr makeTranslationField(const Vec3& v);

// U = y(phi(s)) - x(s), phi the affine map of base's box onto target's box. Throws InvalidInput
// when the domains cannot be matched: a closed (periodic) direction of the base mapped onto an
// open one of the target would tear the surface along the seam.
OffsetFieldPtr makeMorphField(const Surface& base, const Surface& target);

// U = distance * n(s), n the unit normal (of the base's B-spline form), fitted by a bicubic
// B-spline within `tolerance`. Where the unit normal is an affine function of the point,
// n = M x + m (a sphere: M = I / r; a cylinder: M = (I - a a^T) / r; a plane: M = 0), U is
// that function instead, exactly (affineInPoint), and `tolerance` is not used: the Bernstein
// forms of the moving surface then keep the base's own cells and degrees (a fitted field on a
// sphere at 1e-6 had hundreds of bicubic cells, and the transition search took minutes).
// Such a surface is recognised from the face's own surface (Surface::original) and accepted
// only where the B-spline form's normals agree with M x + m at a grid of points; any other
// surface is fitted. Throws InvalidInput for a zero or non-finite distance.
OffsetFieldPtr makeNormalOffsetField(const Surface& base, double distance, double tolerance);

// U = sum N_i(u) N_j(v) P_ij on the base surface's knots and degrees (non-rational).
// @param[in] poles  #NbUPoles rows of #NbVPoles vectors (periodic B-splines count each pole once)
OffsetFieldPtr makePoleField(const Surface& base, const std::vector<std::vector<Vec3>>& poles);

// Checks that `field` moves `base`: rejects (DegenerateGeometry) a non-static field that is
// tangent to the surface at every point of a sample grid, where the surface slides in itself.
void checkTransversal(const Surface& base, const OffsetField& field);

}  // namespace tracer
