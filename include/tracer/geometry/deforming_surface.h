// A deforming surface X(s,t) = x(s) + t U(s): a base surface and its offset field.
#pragma once

#include <Geom_BSplineSurface.hxx>

#include "tracer/geometry/offset_field.h"
#include "tracer/geometry/surface.h"

namespace tracer {

// X, its first derivatives X_0 = x_u + t U_u, X_1 = x_v + t U_v, and U.
struct DeformedD1 {
  Vec3 X, X0, X1, U;
  Vec3 normal() const { return X0.cross(X1); }  // N, not normalised
};
// Adds the second derivatives X_00, X_01, X_11 and U_0, U_1.
struct DeformedD2 : DeformedD1 {
  Vec3 X00, X01, X11, U0, U1;
};

class DeformingSurface {
 public:
  // Throws DegenerateGeometry if the field is tangent to the base everywhere, unless
  // `requireTransversal` is false: a face of a moving solid may slide in itself (a box's side
  // face under a translation along it), where only its boundary moves; its curves are then
  // tracked like any other's (the evolution uses only U^ - U), with ends moving along its edges.
  DeformingSurface(Surface base, OffsetFieldPtr field, bool requireTransversal = true);

  const Surface& base() const { return base_; }
  const OffsetField& field() const { return *field_; }
  const OffsetFieldPtr& fieldPtr() const { return field_; }
  bool isStatic() const { return field_->kind() == FieldKind::Static; }

  Vec3 point(const Vec2& s, double t) const;
  DeformedD1 d1(const Vec2& s, double t) const;
  DeformedD2 d2(const Vec2& s, double t) const;

  // X(., t) as a B-spline parametrised like the base: exact for static and translated
  // surfaces, fitted within `tolerance` otherwise. Used for static intersection seeds.
  Handle(Geom_BSplineSurface) snapshot(double t, double tolerance) const;

 private:
  Surface base_;
  OffsetFieldPtr field_;
};

}  // namespace tracer
