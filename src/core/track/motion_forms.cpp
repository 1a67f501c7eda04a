#include "tracer/track/motion_forms.h"

#include <cmath>
#include <stdexcept>

#include "tracer/track/transition_system.h"

namespace tracer {
namespace {

constexpr double kTaylorBound = 1.0 / 72057594037927936.0;  // 2^-56

Bernstein constant(double c) { return Bernstein({0}, c); }

// sum_k f^(k)(theta_m) phi^k / k! by Horner, phi = the local offset from the piece's middle;
// derivative k of cos is cos(theta_m + k pi/2) (of sin, sin(theta_m + k pi/2)).
Bernstein taylor(bool sine, double thetaM, const Bernstein& phi, int n) {
  auto coefficient = [&](int k) {
    double f = sine ? std::sin(thetaM + k * M_PI_2) : std::cos(thetaM + k * M_PI_2);
    for (int j = 2; j <= k; ++j) f /= j;
    return f;
  };
  Bernstein r = constant(coefficient(n));
  for (int k = n - 1; k >= 0; --k) r = r * phi + constant(coefficient(k));
  return r;
}

}  // namespace

int taylorDegree(double h) {
  h = std::abs(h);
  int n = 0;
  double term = h;  // h^(n+1) / (n+1)!
  while (term > kTaylorBound && n < 60) {
    ++n;
    term *= h / (n + 1);
  }
  return n;
}

MotionForms motionForms(const RigidMotion& motion, double t0, double t1, bool inverse) {
  const double mid = 0.5 * (t0 + t1);
  const ScrewPiece& q = motion.pieceAt(mid);
  const std::vector<ScrewPiece>& all = motion.pieces();
  const double eps = 1e-9 * std::max(std::abs(t1 - t0), 1e-300);
  const bool first = &q == &all.front(), last = &q == &all.back();
  if ((!first && t0 < q.t0 - eps) || (!last && t1 > q.t1 + eps))
    throw std::logic_error("motionForms: the time range crosses a keyframe (split it at RigidMotion::breaks)");
  const double ta = q.rate * (t0 - q.t0), tb = q.rate * (t1 - q.t0);
  const double thetaM = 0.5 * (ta + tb), half = 0.5 * (tb - ta);
  const Bernstein phi = Bernstein::affine(1, 0, -half, half);
  const int n = taylorDegree(half);
  const Bernstein C = taylor(false, thetaM, phi, n), S = taylor(true, thetaM, phi, n);
  const Vec3& k = q.axis;
  const Mat3 kk = k * k.transpose();
  Mat3 kx;
  kx << 0, -k.z(), k.y(), k.z(), 0, -k.x(), -k.y(), k.x(), 0;
  const Bernstein advance = Bernstein::affine(1, 0, q.advanceRate * (t0 - q.t0), q.advanceRate * (t1 - q.t0));
  MotionForms m;
  if (inverse) {
    // g^-1 X = R_i^T (R_k(-theta) (X - c) + c - p_i - a k), R_k(-theta) = k k^T + C (I - k k^T)
    // - S [k]x (R_k k = k takes the advance out of the turn).
    const Mat3 Rt = q.start.R.transpose();
    const Mat3 A = Rt * kk, B = Rt * (Mat3::Identity() - kk), E = -(Rt * kx);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) m.R[i][j] = constant(A(i, j)) + C * B(i, j) + S * E(i, j);
    const Vec3 c = q.point;
    const Vec3 a0 = Rt * (c - q.start.p) - A * c, b = -(B * c), e = -(E * c), ak = -(Rt * k);
    for (int i = 0; i < 3; ++i) m.p[i] = constant(a0(i)) + C * b(i) + S * e(i) + advance * ak(i);
    return m;
  }
  // R(t) = (k k^T + C (I - k k^T) + S [k]x) R_i.
  const Mat3 A = kk * q.start.R, B = (Mat3::Identity() - kk) * q.start.R, E = kx * q.start.R;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m.R[i][j] = constant(A(i, j)) + C * B(i, j) + S * E(i, j);
  // p(t) = c + a(t) k + (k k^T + C (I - k k^T) + S [k]x) (p_i - c).
  const Vec3 w = q.start.p - q.point;
  const Vec3 a0 = q.point + kk * w, b = (Mat3::Identity() - kk) * w, e = k.cross(w);
  for (int i = 0; i < 3; ++i) m.p[i] = constant(a0(i)) + C * b(i) + S * e(i) + advance * k(i);
  return m;
}

void applyMotion(const MotionForms& m, Bernstein (&N)[3], const Bernstein& D, int vars, int tVar) {
  const std::vector<int> map = {tVar};
  Bernstein out[3];
  for (int i = 0; i < 3; ++i) {
    Bernstein r = liftVariables(m.p[i], vars, map) * D;
    for (int j = 0; j < 3; ++j) r = r + liftVariables(m.R[i][j], vars, map) * N[j];
    out[i] = std::move(r);
  }
  for (int i = 0; i < 3; ++i) N[i] = std::move(out[i]);
}

}  // namespace tracer
