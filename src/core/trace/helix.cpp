#include "tracer/trace/helix.h"

#include <cmath>
#include <sstream>

#include "tracer/core/error.h"
#include "tracer/trace/constrained_curve.h"
#include "tracer/trace/integrator.h"
#include "tracer/trace/tangent_uv.h"

namespace tracer {
namespace {

// The helix tangent at a point with unit normal n: T = a e + sigma sqrt(1 - a^2) (n x e).
// Returns the discriminant 1 - a^2 (T is valid only where it is >= 0).
double helixTangent(const Vec3& n, const Vec3& D, double cosPhi, int sigma, Vec3& T) {
  const Vec3 Dt = D - D.dot(n) * n;
  const double len = Dt.norm();
  if (!(len > 1e-12)) {
    T = Vec3::Zero();
    return -1;
  }
  const Vec3 e = Dt / len;
  const double a = cosPhi / len;
  const double disc = 1 - a * a;
  T = a * e + sigma * std::sqrt(std::max(disc, 0.0)) * n.cross(e);
  return disc;
}

std::string noHelixMessage(double disc) {
  std::ostringstream s;
  s << "helix: no helix exists at the start (discriminant 1 - cos^2(phi) / |D_t|^2 = " << disc
    << " < 0; |D_t| is the part of the direction tangent to the surface)";
  return s.str();
}

class ParametricHelix : public SurfaceOdeCurve {
 public:
  ParametricHelix(const Surface& s, const Vec3& D, double c, int sigma)
      : SurfaceOdeCurve(s), D_(D), c_(c), sigma_(sigma) {}
  int dim() const override { return 2; }
  bool velocity(const VecX& x, VecX& v) const override {
    const SurfaceD1 d = s_.d1(x.head<2>());
    Vec3 T;
    // Past the zero of the discriminant (in a trial stage) T is clamped to a e: the step's end
    // then has a negative discriminant and the event locates the zero.
    helixTangent(d.normal().normalized(), D_, c_, sigma_, T);
    if (T.isZero()) return false;
    v = tangentialUv(d, T);
    return v.allFinite();
  }
  int stopCount() const override { return 1; }
  double stopValue(int, const VecX& x) const override { return disc(x); }
  StopReason stopReason(int) const override { return StopReason::NoHelix; }
  double disc(const VecX& x) const {
    Vec3 T;
    return helixTangent(s_.d1(x.head<2>()).normal().normalized(), D_, c_, sigma_, T);
  }

 private:
  Vec3 D_;
  double c_;
  int sigma_;
};

class ImplicitHelix : public OdeCurve {
 public:
  ImplicitHelix(ImplicitPtr f, const Vec3& D, double c, int sigma, double size)
      : f_(std::move(f)), D_(D), c_(c), sigma_(sigma), size_(size) {}
  int dim() const override { return 3; }
  bool velocity(const VecX& x, VecX& v) const override {
    Vec3 T;
    helixTangent(normal(x), D_, c_, sigma_, T);
    if (T.isZero()) return false;
    v = T;
    return true;
  }
  bool project(VecX& x) const override {
    return newtonProject(
        [this](const VecX& y, VecX& F, MatX& J) {
          Vec3 g;
          F.resize(1);
          F[0] = f_->evaluate(y.head<3>(), g);
          J = g.transpose();
        },
        x, 1e-14);
  }
  void projectOnBound(VecX& x, const DomainBound& b) const override {
    x[b.coord] = b.value;
    newtonProject(
        [this](const VecX& y, VecX& F, MatX& J) {
          Vec3 g;
          F.resize(1);
          F[0] = f_->evaluate(y.head<3>(), g);
          J = g.transpose();
        },
        x, 1e-14, b.coord);
  }
  Vec3 point(const VecX& x) const override { return x.head<3>(); }
  std::vector<DomainBound> bounds() const override { return bounds_; }
  int stopCount() const override { return 1; }
  double stopValue(int, const VecX& x) const override { return disc(x); }
  StopReason stopReason(int) const override { return StopReason::NoHelix; }
  double size() const override { return size_; }
  double disc(const VecX& x) const {
    Vec3 T;
    return helixTangent(normal(x), D_, c_, sigma_, T);
  }
  Vec3 normal(const VecX& x) const {
    Vec3 g;
    f_->evaluate(x.head<3>(), g);
    return g.normalized();
  }
  std::vector<DomainBound> bounds_;

 private:
  ImplicitPtr f_;
  Vec3 D_;
  double c_;
  int sigma_;
  double size_;
};

Vec3 checkArgs(const Vec3& direction, double angle) {
  const double n = direction.norm();
  if (!std::isfinite(n) || n == 0) throw InvalidInput("helix: the direction is zero or NaN");
  if (!(angle >= 0 && angle <= M_PI)) throw InvalidInput("helix: the angle must be in [0, pi]");
  return direction / n;
}

}  // namespace

TracedCurve helix(const Surface& surface, const Vec2& startUv, const Vec3& direction, double angle,
                  const HelixOptions& options) {
  const Vec3 D = checkArgs(direction, angle);
  if (!startUv.allFinite()) throw InvalidInput("helix: the start has NaN parameters");
  ParametricHelix curve(surface, D, std::cos(angle), options.sign >= 0 ? 1 : -1);
  const double disc = curve.disc(startUv);
  if (disc <= 0) throw DegenerateGeometry(noHelixMessage(disc));
  return traceCurve(curve, startUv, options.trace);
}

TracedCurve helix(const ImplicitPtr& surface, const Vec3& start, const Vec3& direction,
                  double angle, const HelixOptions& options) {
  if (!surface) throw InvalidInput("helix: null implicit surface");
  const Vec3 D = checkArgs(direction, angle);
  Vec3 lo, hi;
  bool boxed = true;
  try {
    implicitBox({surface.get()}, options.trace, "helix", lo, hi);
  } catch (const InvalidInput&) {
    boxed = false;  // an unbounded surface without a box: the length and step guards stop it
  }
  const double size = boxed ? (hi - lo).norm() : std::max(surface->scale(), start.norm());
  checkOnSurface(*surface, start, size, "helix");
  ImplicitHelix curve(surface, D, std::cos(angle), options.sign >= 0 ? 1 : -1, size);
  if (boxed) appendBoxBounds(lo, hi, curve.bounds_);
  VecX x = start;
  curve.project(x);
  const double disc = curve.disc(x);
  if (disc <= 0) throw DegenerateGeometry(noHelixMessage(disc));
  return traceCurve(curve, x, options.trace);
}

}  // namespace tracer
