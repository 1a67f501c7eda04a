// The clash study of a mechanism: N moving parts, every pair of them, the exact intervals of
// contact of the pairs that touch (shape_tracker.h tracks each such pair as two whole objects).
//
// Cost. Each part's box is swept over time slabs (a rigidly moving part: its rest box carried
// by the motion at the slab's middle, enlarged by how far any of its points can travel in half
// a slab; any other field: its faces' swept boxes, swept_box.h). In each slab a bounding
// volume hierarchy over the parts' boxes finds the pairs whose boxes meet (O(N log N + near
// pairs) box tests per slab, not N^2); pairs whose boxes never meet cost nothing more. A near
// pair's face pairs are culled the same way with the faces' swept boxes, each face's boxes made
// once whatever the number of pairs it is in, and the surviving pairs are handed to a
// ShapeTracker; the ShapeSides (each face converted and its field bound once) are shared by all
// the pairs a part is in. A near pair of rigid parts is then cut to the time where it is not
// proven apart by separation certificates: the distance of the two parts' faces at the middle
// of an interval, less the most it can shrink in half the interval (the largest speed of the
// smaller part's points relative to the other's frame, from the two motions' twists), above
// the margin proves them apart over the interval; the certificates march from both ends in such
// windows (shortened where the distance proves less, down to proveShortest). The distance is
// bounded below by the faces' rest boxes carried into the other part's frame, and computed
// exactly (BRepExtrema) only between the faces whose boxes come nearer than what the window
// needs. A pair proven apart for all time is culled. The rest are tracked in parallel (TBB).
//
// Permanent contacts. Two parts whose relative motion is the identity (both static, or moved by
// the same motion: the placements agree at every sample time and at every break of their
// motions) touch for all time or never: they are checked once, at t0 (distance of their faces),
// and reported as a permanent contact or culled, never tracked. Two rigid parts with a pair of
// faces on the same plane, cylinder, sphere or torus at every sample time (a pin turning in its
// hole, a slider on its guide) that touch at every sample time are reported once as a
// permanent contact too (tracking coincident surfaces has no transversal curves to follow).
// Limit: a permanent pair is not tracked, so a transient contact of two other faces of the
// same two parts (a pin's head striking its plate) is not reported.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "tracer/track/shape_side.h"
#include "tracer/track/shape_tracker.h"

namespace tracer {

struct ClashPart {
  std::shared_ptr<const ShapeSide> side;  // the part's faces and their deforming surfaces
  std::string name;                       // for messages and the result; may be empty
};

struct ClashOptions {
  ShapeTrackOptions track;    // each near pair's ShapeTracker (track.track.tolerance is the
                              // study's); its cullSlabs is not used: the pairs come from `slabs`
  int slabs = 64;             // time slabs of the swept boxes (parts and faces)
  double margin = 0;          // boxes enlarged by this; 0: 10 x tolerance
  double contactDistance = 0; // faces this close touch (permanent contacts); 0: 10 x tolerance
  int permanentSamples = 17;  // times at which a permanent contact is checked (and each break)
  bool prove = true;          // separation certificates for near pairs of rigid parts
  double proveShortest = 1.0 / 256;  // shortest window a certificate's march tries, as a
                                     // fraction of [t0, t1] (shorter: tighter ranges, more
                                     // distances)
  bool parallel = true;       // track the near pairs in parallel (TBB)
};

enum class ClashKind {
  Culled,     // never near: the boxes never meet, or same motion and apart
  Tracked,    // tracked by a ShapeTracker
  Permanent,  // touching for all time (reported once, not tracked)
  Sampled,    // the tracker failed: each frame checked statically (inexact, counted)
};

// A pair of parts that came near (the culled ones are only counted).
struct ClashPair {
  int a = -1, b = -1;           // part indices, a < b
  ClashKind kind = ClashKind::Culled;
  double t0 = 0, t1 = 0;        // where their swept boxes meet (the slabs' union)
  std::vector<ShapePair> facePairs;  // the face pairs handed to the tracker (Tracked)
  ShapeTrackResult result;      // Tracked: the whole-object result (frames at the run's times)
  std::string reason;           // Permanent: why ('same motion', 'coincident cylinders, faces 3
                                // and 7'); Sampled: the tracker's failure
  Vec3 point = Vec3::Zero();    // Permanent: a point of contact at t0
  // Sampled: intervals from the frames where the faces are within contactDistance (begin and
  // end at frames, not exact); frames' contact flags.
  std::vector<ContactInterval> sampledIntervals;
  std::vector<char> sampledContact;
};

struct ClashStats {
  int parts = 0;
  int pairs = 0;              // N (N - 1) / 2
  int near = 0;               // pairs whose part boxes meet in some slab
  int culled = 0;             // pairs in all that were never tracked and never touch (boxes
                              // apart, same motion and apart, or proven apart)
  int tracked = 0;
  int permanent = 0;
  int sampled = 0;            // fallbacks: pairs whose tracker failed (checked per frame)
  std::vector<std::string> fallbackReasons;
  int facePairs = 0;          // face pairs handed to the trackers
  int faceFallbacks = 0;      // face pairs seeded afresh at every frame (ShapeTrackStats)
  int unverifiedFrames = 0;   // frames some pair could not vouch for
  long boxTests = 0;          // box-box tests of the part culling (all slabs)
  int proven = 0;             // near pairs proven apart for all time by separation certificates
  long distanceChecks = 0;    // exact distances computed by the certificates (the faces' boxes
                              // prove the rest)
  double boxSeconds = 0, cullSeconds = 0, permanentSeconds = 0, proveSeconds = 0, trackSeconds = 0;  // wall
};

struct ClashResult {
  std::vector<double> times;
  std::vector<ClashPair> pairs;  // the near pairs that were not culled, by (a, b)
  std::vector<char> verified;    // per frame: every pair's frame verified
  ClashStats stats;
};

class ClashStudy {
 public:
  // Culls the pairs and finds the permanent contacts. Throws InvalidInput for fewer than two
  // parts, a null side, non-finite times or t1 <= t0, a non-positive tolerance, slabs < 1.
  ClashStudy(std::vector<ClashPart> parts, double t0, double t1, ClashOptions options = {});

  // Tracks the near pairs at `times` (in [t0, t1], increasing). progress(done, total, time) is
  // called on the calling thread only; return false to cancel (Cancelled is thrown).
  ClashResult run(const std::vector<double>& times, const ProgressCallback& progress = {}) const;

  const std::vector<ClashPart>& parts() const { return parts_; }
  const std::vector<ClashPair>& pairs() const { return pairs_; }  // before run: no results
  const ClashStats& stats() const { return stats_; }
  double t0() const { return t0_; }
  double t1() const { return t1_; }
  const ClashOptions& options() const { return options_; }

 private:
  std::vector<ClashPart> parts_;
  double t0_, t1_;
  ClashOptions options_;
  std::vector<ClashPair> pairs_;
  ClashStats stats_;
};

// ClashStudy(parts, t0, t1, options).run(times, progress).
ClashResult clashStudy(std::vector<ClashPart> parts, double t0, double t1, const std::vector<double>& times,
                       const ClashOptions& options = {}, const ProgressCallback& progress = {});

}  // namespace tracer
