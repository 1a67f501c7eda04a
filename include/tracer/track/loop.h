// An intersection curve at one time: an ordered list of samples, closed (a loop) or open
// (a segment whose ends lie on a boundary).
#pragma once

#include <cmath>
#include <limits>
#include <vector>

#include "tracer/track/intersection_pair.h"

namespace tracer {

// Where an end of an open curve lies: on boundary curve `curve` (boundary.h: 2 dir + end) of
// surface `side` (0: A, 1: B), or nowhere (side -1: a cut end, only inside event surgery).
struct CurveEnd {
  int side = -1;
  int curve = -1;
  bool onBoundary() const { return side >= 0; }
};

// What the evolution knows of a sample beyond its place on the curve, kept beside the loop's
// samples (Loop::motion) so that a sample stays a point of the curve and nothing more. An entry
// holds only at the very parameters and time it was made for (at()): anything that moves, adds
// or removes samples leaves entries that no longer hold, and the next step finds them out.
struct SampleMotion {
  Vec2 s = Vec2::Zero(), sh = Vec2::Zero();
  double t = std::numeric_limits<double>::quiet_NaN();  // where and when it holds (NaN: nowhere)
  // The parameter velocity the step that arrived here started with, and that step's dt (0:
  // none): the history of the two-step (Adams-Bashforth) predictor.
  Vec2 lastDs = Vec2::Zero(), lastDsh = Vec2::Zero();
  double lastStep = 0;
  // The evolution velocity here, where the step found it (from the jets its refinement ended
  // with), so that the next step and the dense frames need not evaluate both surfaces again.
  bool hasVelocity = false;
  Velocity v;
  bool singularA = false, singularB = false;    // that side is near a pole of its parametrisation
  EvolutionField field = EvolutionField::Zeta;  // the field v was found with
  bool at(const Sample& q, double time) const { return t == time && s == q.s && sh == q.sh; }
};

struct Loop {
  std::vector<Sample> samples;  // in order along the curve; a closed loop does not repeat its first
  bool closed = true;
  // For an open segment: ends[0] is at samples.front(), ends[1] at samples.back(). Unused
  // for a closed loop.
  CurveEnd ends[2];
  // The evolution's knowledge of the samples (tracker_evolution.cpp), in their order where the
  // last step left them (each entry says where it holds); empty in a result's frames.
  std::vector<SampleMotion> motion;
  // The same curve without the evolution's motion entries (a frame's copy).
  Loop withoutMotion() const {
    Loop l;
    l.samples = samples;
    l.closed = closed;
    l.ends[0] = ends[0];
    l.ends[1] = ends[1];
    return l;
  }
  // 3D length of the sample polygon (closing chord included for a closed loop).
  double polygonLength() const;
  // The end on a boundary curve that sample i moves on, or an end with side -1: ends[0] for
  // the first sample of a segment, ends[1] for its last where that end is on a boundary (which
  // wins for a segment of one sample).
  CurveEnd endAt(size_t i) const {
    CurveEnd e;
    if (!closed && i == 0) e = ends[0];
    if (!closed && i + 1 == samples.size() && ends[1].onBoundary()) e = ends[1];
    return e;
  }
};

// Bounds on the sampling of a loop. Gaps and turning are measured between neighbours.
struct SpacingOptions {
  double maxSpacing = 0.25;   // largest 3D gap between neighbours, model units
  double minSpacing = 0.02;   // gaps below this are merged where the bounds above allow
  double maxTurning = 0.05;   // largest angle between neighbouring tangents, radians
  int minSamples = 8;         // a closed loop never has fewer samples
};

// Gaps shorter than this, relative to the pair's size, may turn by any angle: a kink, where the
// curve crosses a crease of a face (a C0 knot line) and its tangent jumps. The march crosses a
// crease with a step this short, and leaves a sample on each side of it; the evolution keeps
// such a pair, and the resampling refines a kinked gap down to this length, not below.
constexpr double kKinkGap = 1e-6;

struct ResampleStats {
  int inserted = 0, deleted = 0;
};

// Inserts samples (refined midpoints) where a gap or turning exceeds its bound (turning only
// on gaps longer than kKinkGap, or two tolerances if that is longer, except next to a pole or
// a cone's apex), and deletes samples that are closer than minSpacing to a neighbour where
// that keeps every bound (or where the neighbours are within that floor of each other).
// Linear in the number of samples per pass.
// Returns false if an inserted sample cannot be refined onto the intersection.
bool resampleLoop(const IntersectionPair& pair, double t, const SpacingOptions& options,
                  double tolerance, Loop& loop, ResampleStats* stats = nullptr);

// True if the gap between samples a and b (neighbours, or one sample's states before and after a
// step) crosses a crease of either face (a C0 knot line).
bool acrossCrease(const IntersectionPair& pair, const Sample& a, const Sample& b);

// Angle between two unit tangents, in radians.
double turningAngle(const Vec3& a, const Vec3& b);

// turningAngle(a, b) <= angle, for an angle in [0, pi] given by its cosine: a dot product, no
// atan2 (the resampling asks this for every gap of every loop at every step and frame).
inline bool turnsAtMost(const Vec3& a, const Vec3& b, double cosAngle) {
  return a.dot(b) >= cosAngle * std::sqrt(a.squaredNorm() * b.squaredNorm());
}

}  // namespace tracer
