#include "tracer/geometry/deforming_surface.h"

#include <gp_Trsf.hxx>
#include <gp_Vec.hxx>

#include <algorithm>

#include "tracer/core/error.h"
#include "tracer/geometry/fit_surface.h"

namespace tracer {

namespace {

// Rejects a motion that only slides the face in itself (a plane turning about its normal, a
// sphere about its centre): the velocity tangent to the face on a sample grid at the middle of
// every piece.
void checkMotionTransversal(const DeformingSurface& s) {
  const Surface& base = s.base();
  constexpr int n = 9;
  double maxNormalComponent = 0, maxNorm = 0;
  for (const ScrewPiece& q : s.motion()->pieces()) {
    const double t = 0.5 * (q.t0 + q.t1);
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        const Vec2 p(base.box().u0 + base.box().extent(0) * (i + 0.5) / n,
                     base.box().v0 + base.box().extent(1) * (j + 0.5) / n);
        const DeformedD1 d = s.d1(p, t);
        const Vec3 nrm = d.normal();
        maxNorm = std::max(maxNorm, d.U.norm());
        if (nrm.norm() > 0) maxNormalComponent = std::max(maxNormalComponent, std::abs(d.U.dot(nrm.normalized())));
      }
    }
  }
  if (maxNorm == 0) throw DegenerateGeometry("motion: " + s.motion()->describe() + " does not move the face");
  if (maxNormalComponent <= 1e-12 * maxNorm)
    throw DegenerateGeometry("motion: " + s.motion()->describe() +
                             " moves the face within itself (the face slides in itself, as a plane "
                             "turning about its normal or a sphere about its centre), so it does not "
                             "move; choose a motion transversal to the face");
}

}  // namespace

DeformingSurface::DeformingSurface(Surface base, OffsetFieldPtr field, RigidMotionPtr motion,
                                   bool requireTransversal)
    : base_(std::move(base)), field_(std::move(field)), motion_(std::move(motion)) {
  if (!field_) throw InvalidInput("DeformingSurface: no offset field");
  if (motion_) {
    const FieldKind k = field_->kind();
    if (k == FieldKind::Translation)
      throw InvalidInput("a rigid motion (" + motion_->describe() + ") cannot be combined with a "
                         "Translation: a turn with a slide along its axis is a Screw, any other "
                         "path of placements is Placements");
    if (k == FieldKind::Morph)
      throw InvalidInput("a rigid motion (" + motion_->describe() + ") cannot be combined with a Morph");
    if (!requireTransversal) return;
    if (k != FieldKind::Static) checkTransversal(base_, *field_);
    checkMotionTransversal(*this);
    return;
  }
  if (requireTransversal) checkTransversal(base_, *field_);
}

Vec3 DeformingSurface::point(const Vec2& s, double t) const {
  if (isStatic()) return base_.point(s);
  const Vec3 y = field_->kind() == FieldKind::Static ? base_.point(s)
                                                     : Vec3(base_.point(s) + t * field_->value(base_.wrap(s)));
  return motion_ ? motion_->at(t).apply(y) : y;
}

DeformedD1 DeformingSurface::d1(const Vec2& s, double t) const {
  DeformedD1 r = bodyD1(s, t);
  if (!motion_) return r;
  // X = R Y + p: X_i = R Y_i, X_t = omega k x (X - c) + v k + R Y_t.
  const Rigid g = motion_->at(t);
  r.X = g.apply(r.X);
  r.X0 = g.R * r.X0;
  r.X1 = g.R * r.X1;
  r.U = motion_->velocity(r.X, t) + g.R * r.U;
  return r;
}

DeformedD2 DeformingSurface::d2(const Vec2& s, double t) const {
  DeformedD2 r = bodyD2(s, t);
  if (!motion_) return r;
  // X_ij = R Y_ij; X_ti = omega k x X_i + R Y_ti.
  const Rigid g = motion_->at(t);
  r.X = g.apply(r.X);
  for (Vec3* v : {&r.X0, &r.X1, &r.X00, &r.X01, &r.X11, &r.U, &r.U0, &r.U1}) *v = g.R * *v;
  r.U = motion_->velocity(r.X, t) + r.U;
  r.U0 = motion_->spin(r.X0, t) + r.U0;
  r.U1 = motion_->spin(r.X1, t) + r.U1;
  return r;
}

DeformedD1 DeformingSurface::bodyD1(const Vec2& s, double t) const {
  const SurfaceD1 x = base_.d1(s);
  DeformedD1 r;
  if (field_->kind() == FieldKind::Static) {
    r.X = x.p, r.X0 = x.du, r.X1 = x.dv, r.U.setZero();
    return r;
  }
  const FieldD1 u = field_->d1(base_.wrap(s));
  r.X = x.p + t * u.u;
  r.X0 = x.du + t * u.du;
  r.X1 = x.dv + t * u.dv;
  r.U = u.u;
  return r;
}

DeformedD2 DeformingSurface::bodyD2(const Vec2& s, double t) const {
  const SurfaceD2 x = base_.d2(s);
  const FieldD2 u = field_->d2(base_.wrap(s));
  DeformedD2 r;
  r.X = x.p + t * u.u;
  r.X0 = x.du + t * u.du;
  r.X1 = x.dv + t * u.dv;
  r.U = u.u;
  r.X00 = x.duu + t * u.duu;
  r.X01 = x.duv + t * u.duv;
  r.X11 = x.dvv + t * u.dvv;
  r.U0 = u.du;
  r.U1 = u.dv;
  return r;
}

Handle(Geom_BSplineSurface) DeformingSurface::snapshot(double t, double tolerance) const {
  if (motion_) {
    // The body's snapshot, moved exactly.
    Handle(Geom_BSplineSurface) body = bodySnapshot(t, tolerance);
    const Rigid g = motion_->at(t);
    gp_Trsf trsf;
    trsf.SetValues(g.R(0, 0), g.R(0, 1), g.R(0, 2), g.p.x(), g.R(1, 0), g.R(1, 1), g.R(1, 2), g.p.y(),
                   g.R(2, 0), g.R(2, 1), g.R(2, 2), g.p.z());
    body->Transform(trsf);
    return body;
  }
  return bodySnapshot(t, tolerance);
}

Handle(Geom_BSplineSurface) DeformingSurface::bodySnapshot(double t, double tolerance) const {
  const FieldKind kind = field_->kind();
  if (kind == FieldKind::Static || t == 0)
    return Handle(Geom_BSplineSurface)::DownCast(base_.bspline()->Copy());
  if (kind == FieldKind::Translation) {
    Handle(Geom_BSplineSurface) moved = Handle(Geom_BSplineSurface)::DownCast(base_.bspline()->Copy());
    const Vec3 v = t * field_->constant();
    moved->Translate(gp_Vec(v.x(), v.y(), v.z()));
    return moved;
  }
  Eigen::Matrix3d A;
  Vec3 b;
  if (field_->affineInPoint(A, b)) {
    // x + t (A x + b) is an affine map of x: the base's poles mapped, its weights kept (exact,
    // and as quick to intersect as the base; a fitted snapshot of a growing sphere had so many
    // knots that IntSS took minutes on it).
    Handle(Geom_BSplineSurface) moved = Handle(Geom_BSplineSurface)::DownCast(base_.bspline()->Copy());
    const Eigen::Matrix3d M = Eigen::Matrix3d::Identity() + t * A;
    for (int i = 1; i <= moved->NbUPoles(); ++i)
      for (int j = 1; j <= moved->NbVPoles(); ++j) {
        const gp_Pnt p = moved->Pole(i, j);
        const Vec3 q = M * Vec3(p.X(), p.Y(), p.Z()) + t * b;
        moved->SetPole(i, j, gp_Pnt(q.x(), q.y(), q.z()));
      }
    return moved;
  }
  FitOptions options;
  options.tolerance = tolerance;
  return fitVectorFunction([&](const Vec2& s) { return bodyD1(s, t).X; }, base_.box(), options, nullptr,
                           knotBreaks(base_.bspline(), 0), knotBreaks(base_.bspline(), 1));
}

}  // namespace tracer

namespace tracer {

std::vector<double> timePieces(std::initializer_list<const DeformingSurface*> surfaces, double lo, double hi) {
  std::vector<double> b = {lo, hi};
  for (const DeformingSurface* s : surfaces)
    if (s && s->motion())
      for (double x : s->motion()->breaks(lo, hi)) b.push_back(x);
  std::sort(b.begin(), b.end());
  const double eps = 1e-12 * std::max({1.0, std::abs(lo), std::abs(hi)});
  b.erase(std::unique(b.begin(), b.end(), [&](double x, double y) { return y - x <= eps; }), b.end());
  b.front() = lo;
  b.back() = hi;
  return b;
}

}  // namespace tracer
