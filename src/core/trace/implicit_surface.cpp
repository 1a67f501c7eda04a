#include "tracer/trace/implicit_surface.h"

#include <cmath>
#include <sstream>

#include "tracer/core/error.h"

namespace tracer {

Mat3 ImplicitSurface::hessian(const Vec3& x) const {
  // Central differences of the exact gradient: user functions give no Hessian.
  const double h = 1e-5 * std::max(1.0, scale());
  Mat3 H;
  for (int k = 0; k < 3; ++k) {
    Vec3 e = Vec3::Zero();
    e[k] = h;
    Vec3 gp, gm;
    evaluate(x + e, gp);
    evaluate(x - e, gm);
    H.col(k) = (gp - gm) / (2 * h);
  }
  return 0.5 * (H + H.transpose());
}

namespace {

Vec3 unitOrThrow(const Vec3& v, const char* what) {
  const double n = v.norm();
  if (!std::isfinite(n) || n < 1e-300) throw InvalidInput(std::string(what) + " is zero or NaN");
  return v / n;
}

void checkPoint(const Vec3& p, const char* what) {
  if (!p.allFinite()) throw InvalidInput(std::string(what) + " has NaN or infinite coordinates");
}

void checkPositive(double r, const char* what) {
  if (!(r > 0) || !std::isfinite(r)) throw InvalidInput(std::string(what) + " must be > 0");
}

std::string vec(const Vec3& v) {
  std::ostringstream s;
  s << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  return s.str();
}

class Plane : public ImplicitSurface {
 public:
  Plane(const Vec3& o, const Vec3& n) : o_(o), n_(n) {}
  double evaluate(const Vec3& x, Vec3& g) const override {
    g = n_;
    return (x - o_).dot(n_);
  }
  Mat3 hessian(const Vec3&) const override { return Mat3::Zero(); }
  std::string describe() const override {
    return "plane through " + vec(o_) + " normal " + vec(n_);
  }

 private:
  Vec3 o_, n_;
};

class Sphere : public ImplicitSurface {
 public:
  Sphere(const Vec3& c, double r) : c_(c), r_(r) {}
  double evaluate(const Vec3& x, Vec3& g) const override {
    const Vec3 w = x - c_;
    g = w / r_;
    return (w.squaredNorm() - r_ * r_) / (2 * r_);
  }
  Mat3 hessian(const Vec3&) const override { return Mat3::Identity() / r_; }
  bool bounds(Vec3& lo, Vec3& hi) const override {
    lo = c_.array() - r_;
    hi = c_.array() + r_;
    return true;
  }
  double scale() const override { return r_; }
  std::string describe() const override {
    return "sphere centre " + vec(c_) + " radius " + std::to_string(r_);
  }

 private:
  Vec3 c_;
  double r_;
};

class Cylinder : public ImplicitSurface {
 public:
  Cylinder(const Vec3& o, const Vec3& a, double r) : o_(o), a_(a), r_(r) {}
  double evaluate(const Vec3& x, Vec3& g) const override {
    const Vec3 w = x - o_;
    const Vec3 perp = w - w.dot(a_) * a_;
    g = perp / r_;
    return (perp.squaredNorm() - r_ * r_) / (2 * r_);
  }
  Mat3 hessian(const Vec3&) const override { return (Mat3::Identity() - a_ * a_.transpose()) / r_; }
  double scale() const override { return r_; }
  std::string describe() const override {
    return "cylinder through " + vec(o_) + " axis " + vec(a_) + " radius " + std::to_string(r_);
  }

 private:
  Vec3 o_, a_;
  double r_;
};

class Cone : public ImplicitSurface {
 public:
  Cone(const Vec3& apex, const Vec3& a, double angle)
      : p_(apex),
        a_(a),
        c2_(std::cos(angle) * std::cos(angle)),
        s2_(std::sin(angle) * std::sin(angle)) {}
  double evaluate(const Vec3& x, Vec3& g) const override {
    const Vec3 w = x - p_;
    const double h = w.dot(a_);
    const Vec3 perp = w - h * a_;
    g = c2_ * perp - s2_ * h * a_;
    return 0.5 * (c2_ * perp.squaredNorm() - s2_ * h * h);
  }
  Mat3 hessian(const Vec3&) const override {
    const Mat3 aa = a_ * a_.transpose();
    return c2_ * (Mat3::Identity() - aa) - s2_ * aa;
  }
  std::string describe() const override { return "cone apex " + vec(p_) + " axis " + vec(a_); }

 private:
  Vec3 p_, a_;
  double c2_, s2_;
};

class Torus : public ImplicitSurface {
 public:
  Torus(const Vec3& c, const Vec3& a, double R, double r) : c_(c), a_(a), R_(R), r_(r) {
    k_ = 1 / (8 * R * R * r);
  }
  double evaluate(const Vec3& x, Vec3& g) const override {
    const Vec3 w = x - c_;
    const Vec3 perp = w - w.dot(a_) * a_;
    const double q = w.squaredNorm() + R_ * R_ - r_ * r_;
    g = k_ * (4 * q * w - 8 * R_ * R_ * perp);
    return k_ * (q * q - 4 * R_ * R_ * perp.squaredNorm());
  }
  Mat3 hessian(const Vec3& x) const override {
    const Vec3 w = x - c_;
    const double q = w.squaredNorm() + R_ * R_ - r_ * r_;
    const Mat3 I = Mat3::Identity();
    return k_ * (4 * q * I + 8 * w * w.transpose() - 8 * R_ * R_ * (I - a_ * a_.transpose()));
  }
  bool bounds(Vec3& lo, Vec3& hi) const override {
    lo = c_.array() - (R_ + r_);
    hi = c_.array() + (R_ + r_);
    return true;
  }
  double scale() const override { return R_ + r_; }
  std::string describe() const override {
    return "torus centre " + vec(c_) + " axis " + vec(a_) + " radii " + std::to_string(R_) + ", " +
           std::to_string(r_);
  }

 private:
  Vec3 c_, a_;
  double R_, r_, k_;
};

class Function : public ImplicitSurface {
 public:
  Function(ImplicitFunction fn, double scale, const Vec3& lo, const Vec3& hi)
      : fn_(std::move(fn)), scale_(scale), lo_(lo), hi_(hi) {}
  double evaluate(const Vec3& x, Vec3& g) const override {
    const double f = fn_(x, g);
    if (!std::isfinite(f) || !g.allFinite())
      throw InvalidInput("implicit function: NaN value or gradient at " + vec(x));
    return f;
  }
  bool bounds(Vec3& lo, Vec3& hi) const override {
    if (!(lo_.array() <= hi_.array()).all()) return false;
    lo = lo_;
    hi = hi_;
    return true;
  }
  double scale() const override { return scale_; }
  std::string describe() const override { return "implicit function"; }

 private:
  ImplicitFunction fn_;
  double scale_;
  Vec3 lo_, hi_;
};

}  // namespace

ImplicitPtr makeImplicitPlane(const Vec3& origin, const Vec3& normal) {
  checkPoint(origin, "plane origin");
  return std::make_shared<Plane>(origin, unitOrThrow(normal, "plane normal"));
}

ImplicitPtr makeImplicitSphere(const Vec3& centre, double radius) {
  checkPoint(centre, "sphere centre");
  checkPositive(radius, "sphere radius");
  return std::make_shared<Sphere>(centre, radius);
}

ImplicitPtr makeImplicitCylinder(const Vec3& origin, const Vec3& axis, double radius) {
  checkPoint(origin, "cylinder origin");
  checkPositive(radius, "cylinder radius");
  return std::make_shared<Cylinder>(origin, unitOrThrow(axis, "cylinder axis"), radius);
}

ImplicitPtr makeImplicitCone(const Vec3& apex, const Vec3& axis, double halfAngle) {
  checkPoint(apex, "cone apex");
  if (!(halfAngle > 0 && halfAngle < M_PI / 2))
    throw InvalidInput("cone half angle must be in (0, pi/2)");
  return std::make_shared<Cone>(apex, unitOrThrow(axis, "cone axis"), halfAngle);
}

ImplicitPtr makeImplicitTorus(const Vec3& centre, const Vec3& axis, double major, double minor) {
  checkPoint(centre, "torus centre");
  checkPositive(minor, "torus minor radius");
  if (!(major > minor)) throw InvalidInput("torus: the major radius must exceed the minor one");
  return std::make_shared<Torus>(centre, unitOrThrow(axis, "torus axis"), major, minor);
}

ImplicitPtr makeImplicitFunction(ImplicitFunction fn, double scale, const Vec3& lo,
                                 const Vec3& hi) {
  if (!fn) throw InvalidInput("implicit function: empty callable");
  checkPositive(scale, "implicit function scale");
  return std::make_shared<Function>(std::move(fn), scale, lo, hi);
}

}  // namespace tracer
