#include "tracer/geometry/rigid_motion.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "tracer/core/error.h"

namespace tracer {
namespace {

Vec3 unitAxis(const Vec3& axis, const char* what) {
  if (!axis.allFinite()) throw InvalidInput(std::string(what) + ": the axis has NaN or infinite components");
  if (!(axis.norm() > 0)) throw InvalidInput(std::string(what) + ": the axis is the zero vector");
  return axis.normalized();
}

}  // namespace

Mat3 axisRotation(const Vec3& k, double angle) {
  return Eigen::AngleAxisd(angle, k).toRotationMatrix();
}

RigidMotion::RigidMotion(std::vector<ScrewPiece> pieces, std::string description)
    : pieces_(std::move(pieces)), description_(std::move(description)) {
  if (pieces_.empty()) throw InvalidInput("rigid motion: no pieces");
  for (size_t i = 0; i < pieces_.size(); ++i) {
    if (!(pieces_[i].t1 > pieces_[i].t0)) throw InvalidInput("rigid motion: a piece's times do not increase");
    if (i > 0 && pieces_[i].t0 != pieces_[i - 1].t1)
      throw InvalidInput("rigid motion: the pieces do not join end to start");
  }
}

const ScrewPiece& RigidMotion::pieceAt(double t) const {
  size_t i = 0;
  while (i + 1 < pieces_.size() && t >= pieces_[i + 1].t0) ++i;
  return pieces_[i];
}

Rigid RigidMotion::at(double t) const {
  const ScrewPiece& q = pieceAt(t);
  const double dt = t - q.t0;
  const Mat3 Rk = axisRotation(q.axis, q.rate * dt);
  Rigid g;
  g.R = Rk * q.start.R;
  g.p = q.point + Rk * (q.start.p - q.point) + q.advanceRate * dt * q.axis;
  return g;
}

Vec3 RigidMotion::velocity(const Vec3& X, double t) const {
  const ScrewPiece& q = pieceAt(t);
  return q.rate * q.axis.cross(X - q.point) + q.advanceRate * q.axis;
}

Vec3 RigidMotion::spin(const Vec3& w, double t) const {
  const ScrewPiece& q = pieceAt(t);
  return q.rate * q.axis.cross(w);
}

std::vector<double> RigidMotion::breaks(double lo, double hi) const {
  std::vector<double> out;
  const double eps = 1e-12 * std::max({1.0, std::abs(lo), std::abs(hi)});
  auto add = [&](double x) {
    if (x > lo + eps && x < hi - eps) out.push_back(x);
  };
  for (size_t i = 0; i < pieces_.size(); ++i) {
    const ScrewPiece& q = pieces_[i];
    if (i > 0) add(q.t0);
    if (q.rate == 0) continue;
    // The grid t0 + j h on this piece's span (the end pieces: unbounded on their far side).
    const double h = kMaxPieceTurn / std::abs(q.rate);
    const double from = i == 0 ? lo : std::max(lo, q.t0), to = i + 1 == pieces_.size() ? hi : std::min(hi, q.t1);
    if (!(to > from)) continue;
    const long j0 = static_cast<long>(std::ceil((from - q.t0) / h)), j1 = static_cast<long>(std::floor((to - q.t0) / h));
    if (j1 - j0 > 1000000) throw InvalidInput("rigid motion: the motion turns more than a million pieces over the time range");
    for (long j = j0; j <= j1; ++j) add(q.t0 + j * h);
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end(), [&](double a, double b) { return b - a <= eps; }), out.end());
  return out;
}

RigidMotionPtr makeScrewMotion(const Vec3& center, const Vec3& axis, double angle, double advance, double t0,
                               double t1) {
  const Vec3 k = unitAxis(axis, "Screw");
  if (!center.allFinite()) throw InvalidInput("Screw: the centre has NaN or infinite components");
  if (!std::isfinite(angle) || !std::isfinite(advance)) throw InvalidInput("Screw: the angle or the advance is not finite");
  if (angle == 0 && advance == 0) throw InvalidInput("Screw: the angle and the advance are both zero; use Static() for no motion");
  if (!std::isfinite(t0) || !std::isfinite(t1) || t1 == t0)
    throw InvalidInput("Screw: the time range is empty or not finite");
  ScrewPiece q;
  q.t0 = std::min(t0, t1);
  q.t1 = std::max(t0, t1);
  q.axis = k;
  q.point = center;
  q.rate = angle / (t1 - t0);
  q.advanceRate = advance / (t1 - t0);
  // The face is as given at t0 (t0 may be the later end for a run backwards).
  const double back = t0 - q.t0;
  q.start.R = axisRotation(k, -q.rate * back);
  q.start.p = center - q.start.R * center - q.advanceRate * back * k;
  std::ostringstream o;
  o << "Screw(angle " << angle * 180 / M_PI << " deg, advance " << advance << ")";
  return std::make_shared<RigidMotion>(std::vector<ScrewPiece>{q}, o.str());
}

RigidMotionPtr makeRotationMotion(const Vec3& center, const Vec3& axis, double angle, double t0, double t1) {
  if (!std::isfinite(angle)) throw InvalidInput("Rotation: the angle is not finite");
  if (angle == 0) throw InvalidInput("Rotation: the angle is zero; use Static() for no motion");
  unitAxis(axis, "Rotation");
  if (!center.allFinite()) throw InvalidInput("Rotation: the centre has NaN or infinite components");
  RigidMotionPtr m = makeScrewMotion(center, axis, angle, 0, t0, t1);
  std::ostringstream o;
  o << "Rotation(angle " << angle * 180 / M_PI << " deg)";
  return std::make_shared<RigidMotion>(m->pieces(), o.str());
}

ScrewParameters screwOf(const Rigid& g) {
  ScrewParameters s;
  const Eigen::AngleAxisd aa(g.R);
  double angle = aa.angle();
  Vec3 k = aa.axis();
  if (angle < 0) angle = -angle, k = -k;
  if (angle > M_PI) angle = 2 * M_PI - angle, k = -k;
  if (!(angle > 1e-12)) {
    // A pure translation (or none).
    const double d = g.p.norm();
    if (d > 0) s.axis = g.p / d;
    s.advance = d;
    return s;
  }
  s.axis = k;
  s.angle = angle;
  s.advance = k.dot(g.p);
  // (I - R) c = p - d k for c normal to k: in that plane I - R acts as 1 - e^{i angle}, whose
  // inverse is 1/2 + (i/2) cot(angle/2) (k x: multiplication by i).
  const Vec3 w = g.p - s.advance * k;
  s.point = 0.5 * w + 0.5 / std::tan(0.5 * angle) * k.cross(w);
  return s;
}

RigidMotionPtr makePlacementMotion(const std::vector<double>& times, const std::vector<Rigid>& placements) {
  if (times.size() != placements.size())
    throw InvalidInput("Placements: " + std::to_string(times.size()) + " times but " +
                       std::to_string(placements.size()) + " placements");
  if (times.size() < 2) throw InvalidInput("Placements: at least two keyframes are needed");
  for (size_t j = 0; j < times.size(); ++j) {
    if (!std::isfinite(times[j])) throw InvalidInput("Placements: a time is not finite");
    if (j > 0 && !(times[j] > times[j - 1])) throw InvalidInput("Placements: the times must increase strictly");
    const Rigid& g = placements[j];
    if (!g.R.allFinite() || !g.p.allFinite()) throw InvalidInput("Placements: a placement has NaN or infinite entries");
    if ((g.R.transpose() * g.R - Mat3::Identity()).norm() > 1e-9 || g.R.determinant() < 0)
      throw InvalidInput("Placements: placement " + std::to_string(j) + " is not a rotation and a translation");
  }
  const Rigid inv0 = placements[0].inverse();
  std::vector<ScrewPiece> pieces;
  bool moves = false;
  for (size_t j = 0; j + 1 < times.size(); ++j) {
    const Rigid delta = placements[j + 1] * placements[j].inverse();
    const ScrewParameters s = screwOf(delta);
    ScrewPiece q;
    q.t0 = times[j];
    q.t1 = times[j + 1];
    q.axis = s.axis;
    q.point = s.point;
    q.rate = s.angle / (q.t1 - q.t0);
    q.advanceRate = s.advance / (q.t1 - q.t0);
    q.start = placements[j] * inv0;
    moves = moves || s.angle > 0 || s.advance > 0;
    pieces.push_back(q);
  }
  if (!moves) throw InvalidInput("Placements: every placement is the same; use Static() for no motion");
  std::ostringstream o;
  o << "Placements(" << times.size() << " keyframes)";
  return std::make_shared<RigidMotion>(std::move(pieces), o.str());
}

}  // namespace tracer
