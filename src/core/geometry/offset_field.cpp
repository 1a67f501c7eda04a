#include "tracer/geometry/offset_field.h"

#include <GeomLib.hxx>
#include <Geom_CylindricalSurface.hxx>
#include <Geom_Plane.hxx>
#include <Geom_RectangularTrimmedSurface.hxx>
#include <Geom_SphericalSurface.hxx>
#include <TColStd_Array1OfInteger.hxx>
#include <TColStd_Array1OfReal.hxx>
#include <TColgp_Array2OfPnt.hxx>
#include <gp_Dir.hxx>

#include <Eigen/Core>
#include <cmath>
#include <optional>
#include <sstream>

#include "tracer/core/error.h"
#include "tracer/geometry/fit_surface.h"

namespace tracer {
namespace {

std::string vecString(const Vec3& v) {
  std::ostringstream o;
  o << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  return o.str();
}

class StaticField final : public OffsetField {
 public:
  FieldKind kind() const override { return FieldKind::Static; }
  FieldD1 d1(const Vec2&) const override { return {}; }
  FieldD2 d2(const Vec2&) const override { return {}; }
  std::string describe() const override { return "Static()"; }
};

class TranslationField final : public OffsetField {
 public:
  explicit TranslationField(const Vec3& v) : v_(v) {}
  FieldKind kind() const override { return FieldKind::Translation; }
  FieldD1 d1(const Vec2&) const override {
    FieldD1 r;
    r.u = v_;
    return r;
  }
  FieldD2 d2(const Vec2&) const override {
    FieldD2 r;
    r.u = v_;
    return r;
  }
  Vec3 constant() const override { return v_; }
  std::string describe() const override { return "Translation" + vecString(v_); }

 private:
  Vec3 v_;
};

// A field given by a vector-valued B-spline parametrised on the base's own parameter box
// (fitted normal offsets and explicit poles).
class BSplineField : public OffsetField {
 public:
  BSplineField(FieldKind kind, Handle(Geom_BSplineSurface) s, std::string description)
      : kind_(kind), patches_(s), description_(std::move(description)) {}
  FieldKind kind() const override { return kind_; }
  FieldD1 d1(const Vec2& s) const override {
    PatchJet j;
    patches_.evaluate(s.x(), s.y(), 1, j);
    FieldD1 r;
    r.u = j.p, r.du = j.du, r.dv = j.dv;
    return r;
  }
  FieldD2 d2(const Vec2& s) const override {
    PatchJet j;
    patches_.evaluate(s.x(), s.y(), 2, j);
    FieldD2 r;
    r.u = j.p, r.du = j.du, r.dv = j.dv;
    r.duu = j.duu, r.duv = j.duv, r.dvv = j.dvv;
    return r;
  }
  std::string describe() const override { return description_; }
  const BezierPatches* bezierPatches() const override { return &patches_; }

 private:
  FieldKind kind_;
  BezierPatches patches_;
  std::string description_;
};

// U(s) = A x(s) + b on the base surface: the exact normal offset of a surface whose unit
// normal is affine in the point (makeNormalOffsetField).
class AffineNormalField final : public OffsetField {
 public:
  AffineNormalField(Surface base, const Eigen::Matrix3d& A, const Vec3& b, std::string description)
      : base_(std::move(base)), A_(A), b_(b), description_(std::move(description)) {}
  FieldKind kind() const override { return FieldKind::NormalOffset; }
  FieldD1 d1(const Vec2& s) const override {
    const SurfaceD1 x = base_.d1(s);
    FieldD1 r;
    r.u = A_ * x.p + b_, r.du = A_ * x.du, r.dv = A_ * x.dv;
    return r;
  }
  FieldD2 d2(const Vec2& s) const override {
    const SurfaceD2 x = base_.d2(s);
    FieldD2 r;
    r.u = A_ * x.p + b_, r.du = A_ * x.du, r.dv = A_ * x.dv;
    r.duu = A_ * x.duu, r.duv = A_ * x.duv, r.dvv = A_ * x.dvv;
    return r;
  }
  std::string describe() const override { return description_; }
  bool affineInPoint(Eigen::Matrix3d& A, Vec3& b) const override {
    A = A_, b = b_;
    return true;
  }

 private:
  Surface base_;
  Eigen::Matrix3d A_;
  Vec3 b_;
  std::string description_;
};

Vec3 toVec(const gp_XYZ& p) { return Vec3(p.X(), p.Y(), p.Z()); }

// The unit normal of the face's own surface as an affine function of the point, n = M x + m,
// up to sign: spheres, cylinders and planes; nothing for other surfaces.
std::optional<std::pair<Eigen::Matrix3d, Vec3>> affineNormal(const Surface& base) {
  Handle(Geom_Surface) own = base.original();
  if (own.IsNull()) return std::nullopt;
  if (const auto trimmed = Handle(Geom_RectangularTrimmedSurface)::DownCast(own)) own = trimmed->BasisSurface();
  Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
  if (const auto sphere = Handle(Geom_SphericalSurface)::DownCast(own)) {
    const double r = sphere->Radius();
    M = Eigen::Matrix3d::Identity() / r;
    return std::make_pair(M, Vec3(-M * toVec(sphere->Location().XYZ())));
  }
  if (const auto cylinder = Handle(Geom_CylindricalSurface)::DownCast(own)) {
    const Vec3 a = toVec(cylinder->Axis().Direction().XYZ());
    M = (Eigen::Matrix3d::Identity() - a * a.transpose()) / cylinder->Radius();
    return std::make_pair(M, Vec3(-M * toVec(cylinder->Location().XYZ())));
  }
  if (const auto plane = Handle(Geom_Plane)::DownCast(own))
    return std::make_pair(M, toVec(plane->Axis().Direction().XYZ()));
  return std::nullopt;
}

class MorphField final : public OffsetField {
 public:
  MorphField(Surface base, Surface target) : base_(std::move(base)), target_(std::move(target)) {
    for (int dir = 0; dir < 2; ++dir) {
      scale_[dir] = target_.box().extent(dir) / base_.box().extent(dir);
    }
  }
  FieldKind kind() const override { return FieldKind::Morph; }
  Vec2 map(const Vec2& s) const {
    return {target_.box().u0 + scale_[0] * (s.x() - base_.box().u0),
            target_.box().v0 + scale_[1] * (s.y() - base_.box().v0)};
  }
  FieldD1 d1(const Vec2& s) const override {
    const SurfaceD1 x = base_.d1(s), y = target_.d1(map(base_.wrap(s)));
    FieldD1 r;
    r.u = y.p - x.p;
    r.du = scale_[0] * y.du - x.du;
    r.dv = scale_[1] * y.dv - x.dv;
    return r;
  }
  FieldD2 d2(const Vec2& s) const override {
    const SurfaceD2 x = base_.d2(s), y = target_.d2(map(base_.wrap(s)));
    FieldD2 r;
    r.u = y.p - x.p;
    r.du = scale_[0] * y.du - x.du;
    r.dv = scale_[1] * y.dv - x.dv;
    r.duu = scale_[0] * scale_[0] * y.duu - x.duu;
    r.duv = scale_[0] * scale_[1] * y.duv - x.duv;
    r.dvv = scale_[1] * scale_[1] * y.dvv - x.dvv;
    return r;
  }
  std::string describe() const override { return "Morph(target face)"; }
  const Surface* morphTarget() const override { return &target_; }
  Vec2 targetParameter(const Vec2& s) const override { return map(s); }

 private:
  Surface base_, target_;
  double scale_[2] = {1, 1};
};

}  // namespace

OffsetFieldPtr makeStaticField() { return std::make_shared<StaticField>(); }

OffsetFieldPtr makeTranslationField(const Vec3& v) {
  if (!v.allFinite()) throw InvalidInput("Translation: the vector has NaN or infinite components");
  if ((v.array() == 0).all()) throw InvalidInput("Translation: the vector is zero; use Static() for no motion");
  return std::make_shared<TranslationField>(v);
}

OffsetFieldPtr makeMorphField(const Surface& base, const Surface& target) {
  static const char* names[2] = {"u", "v"};
  for (int dir = 0; dir < 2; ++dir) {
    if (base.periodic(dir) && !target.periodic(dir)) {
      throw InvalidInput(std::string("Morph: the base face is closed (periodic) in ") + names[dir] +
                         " but the target face is not; their parameter domains cannot be matched "
                         "without tearing the surface along its seam");
    }
  }
  return std::make_shared<MorphField>(base, target);
}

OffsetFieldPtr makeNormalOffsetField(const Surface& base, double distance, double tolerance) {
  if (!std::isfinite(distance)) throw InvalidInput("NormalOffset: the distance is not finite");
  if (distance == 0) throw InvalidInput("NormalOffset: the distance is zero; use Static() for no motion");
  if (!(tolerance > 0)) throw InvalidInput("NormalOffset: the tolerance must be positive");
  const Handle(Geom_BSplineSurface)& surface = base.bspline();
  auto offset = [&](const Vec2& s) -> Vec3 {
    const Vec2 w = base.wrap(s);
    gp_Dir n;
    // NormEstim also copes with singular points (sphere poles, cone apex).
    const int status = GeomLib::NormEstim(surface, gp_Pnt2d(w.x(), w.y()), 1e-12, n);
    if (status > 1) throw DegenerateGeometry("NormalOffset: the normal is undefined on the face");
    return distance * Vec3(n.X(), n.Y(), n.Z());
  };
  std::ostringstream o;
  o << "NormalOffset(" << distance << ")";
  if (const auto affine = affineNormal(base)) {
    // Accepted where it is the B-spline form's normal (its sign taken from the first point) at
    // a 9 x 9 grid of points of the box, the sides included (NormEstim copes with poles).
    const auto& [M, m] = *affine;
    const ParamBox& box = base.box();
    double sign = 0;
    bool agrees = true;
    for (int i = 0; i <= 8 && agrees; ++i)
      for (int j = 0; j <= 8 && agrees; ++j) {
        const Vec2 s(box.u0 + box.extent(0) * i / 8, box.v0 + box.extent(1) * j / 8);
        const Vec3 n = offset(s) / distance, e = M * base.point(s) + m;
        if (sign == 0) sign = n.dot(e) < 0 ? -1 : 1;
        agrees = (sign * e - n).norm() <= 1e-9;
      }
    if (agrees)
      return std::make_shared<AffineNormalField>(base, sign * distance * M, sign * distance * m, o.str());
  }
  FitOptions options;
  options.tolerance = tolerance;
  Handle(Geom_BSplineSurface) fit = fitVectorFunction(offset, base.box(), options, nullptr,
                                                      knotBreaks(surface, 0), knotBreaks(surface, 1));
  return std::make_shared<BSplineField>(FieldKind::NormalOffset, fit, o.str());
}

OffsetFieldPtr makePoleField(const Surface& base, const std::vector<std::vector<Vec3>>& poles) {
  const Handle(Geom_BSplineSurface)& s = base.bspline();
  const int nu = s->NbUPoles(), nv = s->NbVPoles();
  if (static_cast<int>(poles.size()) != nu)
    throw InvalidInput("Poles: expected " + std::to_string(nu) + " rows of poles (the base surface's "
                       "u poles), got " + std::to_string(poles.size()));
  TColgp_Array2OfPnt p(1, nu, 1, nv);
  for (int i = 0; i < nu; ++i) {
    if (static_cast<int>(poles[i].size()) != nv)
      throw InvalidInput("Poles: row " + std::to_string(i) + " has " + std::to_string(poles[i].size()) +
                         " poles, expected " + std::to_string(nv));
    for (int j = 0; j < nv; ++j) {
      if (!poles[i][j].allFinite()) throw InvalidInput("Poles: a pole has NaN or infinite components");
      p(i + 1, j + 1) = gp_Pnt(poles[i][j].x(), poles[i][j].y(), poles[i][j].z());
    }
  }
  TColStd_Array1OfReal uk(1, s->NbUKnots()), vk(1, s->NbVKnots());
  TColStd_Array1OfInteger um(1, s->NbUKnots()), vm(1, s->NbVKnots());
  s->UKnots(uk);
  s->VKnots(vk);
  s->UMultiplicities(um);
  s->VMultiplicities(vm);
  Handle(Geom_BSplineSurface) field = new Geom_BSplineSurface(
      p, uk, vk, um, vm, s->UDegree(), s->VDegree(), s->IsUPeriodic(), s->IsVPeriodic());
  return std::make_shared<BSplineField>(FieldKind::Poles, field, "Poles(" + std::to_string(nu) +
                                                                     "x" + std::to_string(nv) + ")");
}

void checkTransversal(const Surface& base, const OffsetField& field) {
  if (field.kind() == FieldKind::Static) return;
  constexpr int n = 9;
  double maxNormalComponent = 0, maxNorm = 0;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const Vec2 s(base.box().u0 + base.box().extent(0) * (i + 0.5) / n,
                   base.box().v0 + base.box().extent(1) * (j + 0.5) / n);
      const Vec3 nrm = base.d1(s).normal();
      const Vec3 u = field.value(s);
      if (!u.allFinite()) throw InvalidInput("field: the offset field has NaN values");
      maxNorm = std::max(maxNorm, u.norm());
      if (nrm.norm() > 0) maxNormalComponent = std::max(maxNormalComponent, std::abs(u.dot(nrm.normalized())));
    }
  }
  if (maxNorm == 0) throw DegenerateGeometry("field: " + field.describe() + " is zero on the whole face");
  if (maxNormalComponent <= 1e-12 * maxNorm)
    throw DegenerateGeometry("field: " + field.describe() +
                             " is tangent to the face everywhere, so the face slides in itself and "
                             "does not move; choose a field transversal to the face");
}

}  // namespace tracer
