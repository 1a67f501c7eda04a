#include "tracer/geometry/deforming_surface.h"

#include <BSplCLib.hxx>
#include <Standard_Failure.hxx>
#include <TColStd_Array1OfInteger.hxx>
#include <TColStd_Array1OfReal.hxx>
#include <gp_Trsf.hxx>
#include <gp_Vec.hxx>

#include <algorithm>

#include "tracer/core/error.h"
#include "tracer/geometry/bezier_patches.h"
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
  kind_ = field_->kind();
  shift_ = field_->constant();
  if (motion_) {
    if (kind_ == FieldKind::Translation)
      throw InvalidInput("a rigid motion (" + motion_->describe() + ") cannot be combined with a "
                         "Translation: a turn with a slide along its axis is a Screw, any other "
                         "path of placements is Placements");
    if (kind_ == FieldKind::Morph)
      throw InvalidInput("a rigid motion (" + motion_->describe() + ") cannot be combined with a Morph");
    if (!requireTransversal) return;
    if (kind_ != FieldKind::Static) checkTransversal(base_, *field_);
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

// (Inline: d1's hot path, called only in this file.)
inline DeformedD1 DeformingSurface::translatedD1(const Vec2& s, double t) const {
  // U constant (zero when static), its derivatives zero: the patch's jet straight into the result.
  const Vec2 w = base_.wrap(s);
  PatchJet j;
  base_.patches().evaluate(w.x(), w.y(), 1, j);
  DeformedD1 r;
  r.X = kind_ == FieldKind::Static ? j.p : Vec3(j.p + t * shift_);
  r.X0 = j.du;
  r.X1 = j.dv;
  r.U = shift_;
  return r;
}

DeformedD1 DeformingSurface::d1(const Vec2& s, double t) const {
  // The commonest surfaces, and the evolution's innermost call: no layer between.
  if (!motion_ && translated()) return translatedD1(s, t);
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
  if (translated()) return translatedD1(s, t);
  DeformedD1 r;
  const SurfaceD1 x = base_.d1(s);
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

Handle(Geom_BSplineSurface) DeformingSurface::snapshot(double t, double tolerance, SnapshotReport* report) const {
  SnapshotReport rep;
  Handle(Geom_BSplineSurface) snap = bodySnapshot(t, tolerance, &rep);
  if (motion_) {
    // The body's snapshot, moved exactly.
    const Rigid g = motion_->at(t);
    gp_Trsf trsf;
    trsf.SetValues(g.R(0, 0), g.R(0, 1), g.R(0, 2), g.p.x(), g.R(1, 0), g.R(1, 1), g.R(1, 2), g.p.y(),
                   g.R(2, 0), g.R(2, 1), g.R(2, 2), g.p.z());
    snap->Transform(trsf);
  }
  if (report) *report = rep;
  return snap;
}

Handle(Geom_BSplineSurface) DeformingSurface::bodySnapshot(double t, double tolerance, SnapshotReport* report) const {
  const FieldKind kind = field_->kind();
  *report = {};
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
  if (kind == FieldKind::Morph) {
    if (Handle(Geom_BSplineSurface) exact = exactMorphSnapshot(t, tolerance)) return exact;
  }
  FitOptions options;
  options.tolerance = tolerance;
  options.bestEffort = true;
  // Breaks where X may be only C1: the base's knots, and a morph target's mapped onto the
  // base's parameters (without them the fit converges only quadratically across them).
  std::vector<double> breaks[2] = {knotBreaks(base_.bspline(), 0), knotBreaks(base_.bspline(), 1)};
  if (const Surface* target = field_->morphTarget()) {
    const ParamBox &bb = base_.box(), &tb = target->box();
    for (int dir = 0; dir < 2; ++dir)
      for (double k : knotBreaks(target->bspline(), dir))
        breaks[dir].push_back(bb.lower(dir) + (k - tb.lower(dir)) / tb.extent(dir) * bb.extent(dir));
  }
  FitReport fit;
  Handle(Geom_BSplineSurface) snap = fitVectorFunction([&](const Vec2& s) { return bodyD1(s, t).X; },
                                                       base_.box(), options, &fit, breaks[0], breaks[1]);
  *report = {false, fit.reached, fit.maxError};
  return snap;
}

Handle(Geom_BSplineSurface) DeformingSurface::exactMorphSnapshot(double t, double tolerance) const {
  // (1 - t) x + t y with x = sum B w P / sum B w and y = sum B c w Q / sum B c w on the same
  // basis (degrees and knots) is sum B w ((1 - t) P + t Q) / sum B w: the poles blend. OCCT
  // makes the two B-splines compatible exactly (degree elevation, knot insertion, on the
  // faces' boxes, the target's reparametrised onto the base's as the Morph field maps it);
  // where the weights are then not proportional (a plane into a sphere), the form would need
  // B-spline products, and the caller fits instead.
  const Surface* target = field_->morphTarget();
  if (!target) return nullptr;
  const ParamBox& bb = base_.box();
  auto prepared = [](const Surface& s) -> Handle(Geom_BSplineSurface) {
    Handle(Geom_BSplineSurface) c = Handle(Geom_BSplineSurface)::DownCast(s.bspline()->Copy());
    if (c->IsUPeriodic()) c->SetUNotPeriodic();
    if (c->IsVPeriodic()) c->SetVNotPeriodic();
    // Clamped on the face's box (a periodic surface made non-periodic keeps unclamped ends).
    const ParamBox& b = s.box();
    c->Segment(b.u0, b.u1, b.v0, b.v1);
    return c;
  };
  Handle(Geom_BSplineSurface) x, y;
  try {
    x = prepared(base_);
    y = prepared(*target);
    // The target's knots mapped onto the base's bounds (the Morph field's affine map).
    double u0, u1, v0, v1;
    x->Bounds(u0, u1, v0, v1);
    TColStd_Array1OfReal uk(1, y->NbUKnots()), vk(1, y->NbVKnots());
    y->UKnots(uk);
    y->VKnots(vk);
    BSplCLib::Reparametrize(u0, u1, uk);
    BSplCLib::Reparametrize(v0, v1, vk);
    y->SetUKnots(uk);
    y->SetVKnots(vk);
    const int ud = std::max(x->UDegree(), y->UDegree()), vd = std::max(x->VDegree(), y->VDegree());
    x->IncreaseDegree(ud, vd);
    y->IncreaseDegree(ud, vd);
    const double pu = 1e-10 * (u1 - u0), pv = 1e-10 * (v1 - v0);
    // (Interior knots only: the ends are clamped alike, with multiplicity degree + 1.)
    auto insertKnotsOf = [&](const Handle(Geom_BSplineSurface)& from, const Handle(Geom_BSplineSurface)& into) {
      for (int dir = 0; dir < 2; ++dir) {
        const int n = dir == 0 ? from->NbUKnots() : from->NbVKnots();
        if (n <= 2) continue;
        TColStd_Array1OfReal k(1, n - 2);
        TColStd_Array1OfInteger m(1, n - 2);
        for (int i = 2; i < n; ++i) {
          k(i - 1) = dir == 0 ? from->UKnot(i) : from->VKnot(i);
          m(i - 1) = dir == 0 ? from->UMultiplicity(i) : from->VMultiplicity(i);
        }
        if (dir == 0)
          into->InsertUKnots(k, m, pu, false);
        else
          into->InsertVKnots(k, m, pv, false);
      }
    };
    insertKnotsOf(y, x);
    insertKnotsOf(x, y);
  } catch (const Standard_Failure&) {
    return nullptr;
  }
  const int nu = x->NbUPoles(), nv = x->NbVPoles();
  if (y->NbUPoles() != nu || y->NbVPoles() != nv || x->NbUKnots() != y->NbUKnots() || x->NbVKnots() != y->NbVKnots())
    return nullptr;
  for (int i = 1; i <= x->NbUKnots(); ++i)
    if (x->UMultiplicity(i) != y->UMultiplicity(i) || std::abs(x->UKnot(i) - y->UKnot(i)) > 1e-9 * bb.extent(0))
      return nullptr;
  for (int i = 1; i <= x->NbVKnots(); ++i)
    if (x->VMultiplicity(i) != y->VMultiplicity(i) || std::abs(x->VKnot(i) - y->VKnot(i)) > 1e-9 * bb.extent(1))
      return nullptr;
  const double c = y->Weight(1, 1) / x->Weight(1, 1);
  for (int i = 1; i <= nu; ++i)
    for (int j = 1; j <= nv; ++j)
      if (std::abs(y->Weight(i, j) - c * x->Weight(i, j)) > 1e-12 * std::abs(c * x->Weight(i, j))) return nullptr;
  for (int i = 1; i <= nu; ++i) {
    for (int j = 1; j <= nv; ++j) {
      const gp_XYZ p = (1 - t) * x->Pole(i, j).XYZ() + t * y->Pole(i, j).XYZ();
      x->SetPole(i, j, gp_Pnt(p));
    }
  }
  // Checked against X itself on a grid (cheap, and it catches a map that differs from the
  // field's: then the fit stands in).
  constexpr int n = 12;
  for (int i = 0; i <= n; ++i) {
    for (int j = 0; j <= n; ++j) {
      const Vec2 s(bb.u0 + bb.extent(0) * (i + 0.37) / (n + 1), bb.v0 + bb.extent(1) * (j + 0.61) / (n + 1));
      const gp_Pnt p = x->Value(s.x(), s.y());
      if ((Vec3(p.X(), p.Y(), p.Z()) - bodyD1(s, t).X).norm() > 0.5 * tolerance) return nullptr;
    }
  }
  return x;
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
