// A deforming surface X(s,t) = x(s) + t U(s): a base surface and its offset field; or, with a
// rigid motion g(t) (rigid_motion.h), X(s,t) = g(t) (x(s) + t U(s)): the face moves rigidly
// while it deforms in its own (moving) frame. Motions combine with Static, NormalOffset and
// Poles fields (defined on the face itself); a Translation (use a Screw or Placements) or a
// Morph with a motion is refused.
#pragma once

#include <Geom_BSplineSurface.hxx>

#include <initializer_list>
#include <vector>

#include "tracer/geometry/offset_field.h"
#include "tracer/geometry/rigid_motion.h"
#include "tracer/geometry/surface.h"

namespace tracer {

// X, its first derivatives X_0 = x_u + t U_u, X_1 = x_v + t U_v, and U = X_t (the velocity;
// the offset field itself unless the surface moves rigidly).
struct DeformedD1 {
  Vec3 X, X0, X1, U;
  Vec3 normal() const { return X0.cross(X1); }  // N, not normalised
};
// Adds the second derivatives X_00, X_01, X_11 and U_0 = X_t0, U_1 = X_t1.
struct DeformedD2 : DeformedD1 {
  Vec3 X00, X01, X11, U0, U1;
};

// How a snapshot was made.
struct SnapshotReport {
  // An exact B-spline form: static, translated and rigidly moved surfaces, and a morph between
  // B-splines that can be made compatible (same degrees and knots after degree elevation and
  // knot insertion, weights proportional: two spheres, two non-rational sheets). Else fitted.
  bool exact = true;
  // Within the tolerance asked for. False: the fit did not reach it with its most cells (a
  // rational quadratic, as a sphere's 120-degree spans, converges slowly under bicubic
  // interpolation), and the finest fit is returned; `error` is its largest deviation.
  bool reached = true;
  double error = 0;  // the fit's largest deviation at its check points (0 when exact)
};

class DeformingSurface {
 public:
  // Throws DegenerateGeometry if the motion is tangent to the base everywhere, InvalidInput
  // for a motion combined with a Translation or a Morph field.
  // With `requireTransversal` false neither is checked: a face of a moving solid may slide in
  // itself (a box's side face under a translation along it, a cylinder turning about its axis),
  // where only its boundary moves; its curves are then tracked like any other's (the evolution
  // uses only U^ - U), with ends moving along its edges.
  DeformingSurface(Surface base, OffsetFieldPtr field, RigidMotionPtr motion = nullptr,
                   bool requireTransversal = true);

  const Surface& base() const { return base_; }
  const OffsetField& field() const { return *field_; }
  const OffsetFieldPtr& fieldPtr() const { return field_; }
  // The rigid motion, or null.
  const RigidMotion* motion() const { return motion_.get(); }
  const RigidMotionPtr& motionPtr() const { return motion_; }
  bool isStatic() const { return field_->kind() == FieldKind::Static && !motion_; }

  // x(s) + t U(s), before the rigid motion (the whole X without one): the face in its own frame.
  DeformedD1 bodyD1(const Vec2& s, double t) const;

  Vec3 point(const Vec2& s, double t) const;
  DeformedD1 d1(const Vec2& s, double t) const;
  DeformedD2 d2(const Vec2& s, double t) const;

  // X(., t) as a B-spline parametrised like the base: exact for static, translated and rigidly
  // moved surfaces and for morphs between compatible B-splines (SnapshotReport::exact), fitted
  // within `tolerance` otherwise. Used for static intersection seeds, which are refined onto
  // the exact X afterwards: where the fit cannot reach `tolerance`, the finest fit is
  // returned rather than nothing, and `report` says so (the trackers count it).
  Handle(Geom_BSplineSurface) snapshot(double t, double tolerance, SnapshotReport* report = nullptr) const;

 private:
  DeformedD2 bodyD2(const Vec2& s, double t) const;
  // A static or translated body (U constant): bodyD1 without any call into the field.
  bool translated() const { return kind_ == FieldKind::Static || kind_ == FieldKind::Translation; }
  DeformedD1 translatedD1(const Vec2& s, double t) const;
  Handle(Geom_BSplineSurface) bodySnapshot(double t, double tolerance, SnapshotReport* report) const;
  // The morph's exact snapshot, or null where the two B-splines are not compatible.
  Handle(Geom_BSplineSurface) exactMorphSnapshot(double t, double tolerance) const;

  Surface base_;
  OffsetFieldPtr field_;
  // The field's kind and, for a translation, its vector: read on every evaluation, which for
  // the commonest fields needs no call into the field.
  FieldKind kind_ = FieldKind::Static;
  Vec3 shift_ = Vec3::Zero();
  RigidMotionPtr motion_;
};

// The times where the event systems of these surfaces break their time range [lo, hi]
// (rigid_motion.h's breaks of every moving one), lo and hi included, sorted: {lo, hi} for
// surfaces without rigid motion.
std::vector<double> timePieces(std::initializer_list<const DeformingSurface*> surfaces, double lo, double hi);

}  // namespace tracer
