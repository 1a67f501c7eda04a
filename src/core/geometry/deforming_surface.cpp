#include "tracer/geometry/deforming_surface.h"

#include <gp_Vec.hxx>

#include "tracer/core/error.h"
#include "tracer/geometry/fit_surface.h"

namespace tracer {

DeformingSurface::DeformingSurface(Surface base, OffsetFieldPtr field, bool requireTransversal)
    : base_(std::move(base)), field_(std::move(field)) {
  if (!field_) throw InvalidInput("DeformingSurface: no offset field");
  if (requireTransversal) checkTransversal(base_, *field_);
}

Vec3 DeformingSurface::point(const Vec2& s, double t) const {
  if (isStatic()) return base_.point(s);
  return base_.point(s) + t * field_->value(base_.wrap(s));
}

DeformedD1 DeformingSurface::d1(const Vec2& s, double t) const {
  const SurfaceD1 x = base_.d1(s);
  DeformedD1 r;
  if (isStatic()) {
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

DeformedD2 DeformingSurface::d2(const Vec2& s, double t) const {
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
  const FieldKind kind = field_->kind();
  if (kind == FieldKind::Static || t == 0)
    return Handle(Geom_BSplineSurface)::DownCast(base_.bspline()->Copy());
  if (kind == FieldKind::Translation) {
    Handle(Geom_BSplineSurface) moved = Handle(Geom_BSplineSurface)::DownCast(base_.bspline()->Copy());
    const Vec3 v = t * field_->constant();
    moved->Translate(gp_Vec(v.x(), v.y(), v.z()));
    return moved;
  }
  FitOptions options;
  options.tolerance = tolerance;
  return fitVectorFunction([&](const Vec2& s) { return point(s, t); }, base_.box(), options, nullptr,
                           knotBreaks(base_.bspline(), 0), knotBreaks(base_.bspline(), 1));
}

}  // namespace tracer
