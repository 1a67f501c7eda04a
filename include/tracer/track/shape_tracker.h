// Tracking the intersection of two deforming shapes (solids, shells, compounds, lists of faces)
// through time: every pair of faces that can meet is tracked by the two-face Tracker, and each
// frame's curves are joined into the wires of the shapes' intersection (wire_join.h), with the
// events of every pair and those of the shapes as a whole: the begin and end of contact
// (contact_events.h).
//
// Cost: pairs whose faces' swept boxes never meet in [t0, t1] are culled without tracking
// (swept_box.h); a pair whose boxes meet only in part of [t0, t1] is tracked over that part
// alone. The surviving pairs run in parallel (TBB, one Tracker per pair; the shared deforming
// surfaces are only read: OCCT's B-spline evaluation keeps no cache in its geometry, and every
// OCCT algorithm the tracker runs makes its own adaptors). Set-up is shared across the pairs that
// share a face: each face is converted and its field fitted once (the ShapeSide's surfaces),
// whatever the number of pairs it is in.
//
// A frame is verified when every pair's frame is and every end on an edge shared by two faces of
// its shape found its continuation.
#pragma once

#include <memory>
#include <vector>

#include "tracer/track/contact_events.h"
#include "tracer/track/shape_side.h"
#include "tracer/track/tracker.h"
#include "tracer/track/wire_join.h"

namespace tracer {

struct ShapeTrackOptions {
  TrackOptions track;        // options of every pair's Tracker; track.tolerance is the run's
  int cullSlabs = 64;        // time slabs of the swept boxes (more: tighter culling in time)
  double joinDistance = 0;   // ends this close are joined; 0: 100 x tolerance (edges' own
                             // tolerances are added)
  bool parallel = true;      // track the pairs in parallel (TBB)
};

// A pair of faces that can meet, tracked over [t0, t1] (part of the run's range).
struct ShapePair {
  int faceA = -1, faceB = -1;
  double t0 = 0, t1 = 0;
};

struct ShapeFrame {
  double time = 0;
  std::vector<Wire> wires;   // pieces index ShapeTrackResult::pairs and that pair's frame loops
  bool verified = true;
  int unjoined = 0;          // ends on a shared edge left without their continuation
};

struct ShapeTrackStats {
  int facesA = 0, facesB = 0;
  int pairs = 0;             // facesA x facesB
  int tracked = 0;           // pairs whose swept boxes meet
  int fallbacks = 0;         // pairs whose Tracker failed and were seeded afresh at every frame
  std::vector<std::string> fallbackReasons;
  int unverifiedFrames = 0;
  // Summed over the pairs' own runs (TrackStats): events applied by seeding afresh, evolutions
  // recovered by seeding afresh, curves of no extent dropped, curves passing over a pole.
  int eventFallbacks = 0, evolutionReseeds = 0, degeneratePieces = 0;
  long polePasses = 0;
  int contactMismatches = 0; // ContactSummary::mismatches
  double cullSeconds = 0, trackSeconds = 0, joinSeconds = 0;  // wall time of each stage
};

struct ShapeTrackResult {
  std::vector<ShapePair> pairs;          // the tracked pairs
  std::vector<TrackResult> pairResults;  // one per pair, one frame per time of the run
  // The pairs' intersection pairs (for the faces' own parameters and fitted curves).
  std::vector<std::shared_ptr<const IntersectionPair>> pairGeometry;
  std::vector<ShapeFrame> frames;
  ContactSummary contact;
  ShapeTrackStats stats;
  // The curves of pair p at frame i with their faces, as wire_join.h takes them.
  std::vector<PairCurves> curves(size_t frame) const;
};

class ShapeTracker {
 public:
  // Culls the face pairs (their swept boxes). Throws InvalidInput for null sides, t1 == t0 or
  // non-finite times, or a non-positive tolerance.
  ShapeTracker(std::shared_ptr<const ShapeSide> a, std::shared_ptr<const ShapeSide> b, double t0, double t1,
               ShapeTrackOptions options = {});
  // The face pairs given (culled by the caller, e.g. the clash study's boxes of rigid parts);
  // options.cullSlabs is not used. Throws InvalidInput as above, and for a pair whose faces or
  // times are out of range.
  ShapeTracker(std::shared_ptr<const ShapeSide> a, std::shared_ptr<const ShapeSide> b, double t0, double t1,
               std::vector<ShapePair> pairs, ShapeTrackOptions options = {});

  // Frames at `times` (in [t0, t1], from t0 towards t1). progress(done, total, time) is called
  // on the calling thread only, as the pairs' frames it tracks are made (done counts every
  // thread's, of total = the pairs' frames), and once at the end with (total, total, last
  // time); return false to cancel (Cancelled is thrown).
  ShapeTrackResult run(const std::vector<double>& times, const ProgressCallback& progress = {}) const;

  std::vector<double> evenTimes(int frames) const;
  const std::vector<ShapePair>& pairs() const { return pairs_; }
  const ShapeSide& a() const { return *a_; }
  const ShapeSide& b() const { return *b_; }
  const ShapeTrackOptions& options() const { return options_; }
  double t0() const { return t0_; }
  double t1() const { return t1_; }
  double cullSeconds() const { return cullSeconds_; }

 private:
  std::shared_ptr<const ShapeSide> a_, b_;
  double t0_, t1_;
  ShapeTrackOptions options_;
  std::vector<ShapePair> pairs_;
  double cullSeconds_ = 0;
  void checkInput() const;
};

}  // namespace tracer
