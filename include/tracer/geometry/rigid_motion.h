// Rigid motions of a face over time: a rotation about an axis, a screw motion (the same turn
// plus a slide along the axis), and keyframed placements joined by the screw motion that
// carries one keyframe into the next (Chasles).
//
// A motion is a chain of screw pieces. On piece i (times [t_i, t_{i+1}]) a point y of the face
// as given moves to
//     g(t) y = c + R_k(theta(t)) (R_i y + p_i - c) + a(t) k,
//     theta(t) = omega (t - t_i),  a(t) = v (t - t_i),
// with (R_i, p_i) the placement at t_i relative to the face as given, k the unit axis through
// c, omega the angular rate and v the advance rate. The first and last pieces extend beyond
// their ends (a Rotation or Screw keeps turning at the same rate before t0 and after t1).
// Angles are in radians here (the Python API takes degrees, as FreeCAD does).
//
// The motion is exact: X, X_t and their derivatives are evaluated in closed form, and the
// event systems use the polynomial forms of track/motion_forms.h on time pieces that never
// cross a keyframe and turn by at most kMaxPieceTurn.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "tracer/core/types.h"

namespace tracer {

using Mat3 = Eigen::Matrix3d;

// A rigid placement y -> R y + p.
struct Rigid {
  Mat3 R = Mat3::Identity();
  Vec3 p = Vec3::Zero();
  Vec3 apply(const Vec3& y) const { return R * y + p; }
  Rigid operator*(const Rigid& o) const { return {R * o.R, R * o.p + p}; }  // this after o
  Rigid inverse() const { return {R.transpose(), -(R.transpose() * p)}; }
};

struct ScrewPiece {
  double t0 = 0, t1 = 1;  // the piece's times (keyframes); the ends of the chain extend
  Vec3 axis = Vec3::UnitZ();  // k, unit
  Vec3 point = Vec3::Zero();  // c, on the axis
  double rate = 0;            // omega, radians per unit time
  double advanceRate = 0;     // v, length per unit time along k
  Rigid start;                // (R_i, p_i): the placement at t0
};

// Largest turn of one time piece of the event systems (30 degrees): the Taylor forms of cos
// and sin stay of degree 12 or less there (motion_forms.h).
constexpr double kMaxPieceTurn = M_PI / 6;

class RigidMotion {
 public:
  // Pieces sorted by time, each starting where the previous ends (checked).
  explicit RigidMotion(std::vector<ScrewPiece> pieces, std::string description);

  const std::vector<ScrewPiece>& pieces() const { return pieces_; }
  // The piece that holds t (the first or last one outside the keyframes); at a keyframe, the
  // later piece (the motion is continuous there, its velocity is not).
  const ScrewPiece& pieceAt(double t) const;
  // The placement g(t) (X = g(t) y for a point y of the face as given).
  Rigid at(double t) const;
  // The velocity of the moving frame at world point X at time t: omega k x (X - c) + v k.
  Vec3 velocity(const Vec3& X, double t) const;
  // omega k x w: the time derivative of a world vector w carried by the motion.
  Vec3 spin(const Vec3& w, double t) const;
  // The times in (lo, hi) where the event systems' time pieces must break: the keyframes and
  // a fixed grid on each piece fine enough that no sub-piece turns by more than
  // kMaxPieceTurn. The grid does not depend on lo and hi (a sub-interval between two breaks
  // has none inside).
  std::vector<double> breaks(double lo, double hi) const;
  const std::string& describe() const { return description_; }

 private:
  std::vector<ScrewPiece> pieces_;
  std::string description_;
};

using RigidMotionPtr = std::shared_ptr<const RigidMotion>;

// R_k(angle): the rotation by `angle` (radians, right hand) about unit axis k.
Mat3 axisRotation(const Vec3& k, double angle);

// Turns by `angle` (radians) about the axis through `center` along `axis`, uniformly over
// [t0, t1] (the face as given at t0). With `advance`, also slides by `advance` along the
// (normalised) axis over the same time: a screw motion. Throws InvalidInput for a zero or
// non-finite axis, a non-finite centre, angle or advance, both angle and advance zero, or
// t1 == t0.
RigidMotionPtr makeRotationMotion(const Vec3& center, const Vec3& axis, double angle, double t0, double t1);
RigidMotionPtr makeScrewMotion(const Vec3& center, const Vec3& axis, double angle, double advance,
                               double t0, double t1);

// Keyframes: at times[j] the face has placement placements[j]; the face as given is at
// placements[0] (so it moves by placements[j] * placements[0]^-1). Between keyframes the screw
// motion that carries one into the next, the one turning by at most a half turn (Chasles);
// before the first and after the last keyframe the first and last screws continue. Throws
// InvalidInput for fewer than two keyframes, times not strictly increasing, a matrix that is
// not a rotation, or a motion that never moves.
RigidMotionPtr makePlacementMotion(const std::vector<double>& times, const std::vector<Rigid>& placements);

// The screw (axis k through c, angle in [0, pi], advance d along k) with g = screw, for a
// rigid g: g y = c + R_k(angle)(y - c) + d k. A pure translation has angle 0, k along it and
// c = 0; the identity angle 0, d 0, k = z.
struct ScrewParameters {
  Vec3 axis = Vec3::UnitZ(), point = Vec3::Zero();
  double angle = 0, advance = 0;
};
ScrewParameters screwOf(const Rigid& g);

}  // namespace tracer
