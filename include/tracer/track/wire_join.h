// The intersection of two shapes as wires (shape_tracker.h): the curves of the face pairs joined
// where they meet at the shapes' shared edges.
//
// A segment of pair (f, g) that ends on face f's boundary (side A) at an edge E that f shares with
// another face f' of the same shape continues as a segment of pair (f', g) that ends on E at the
// same point. Two ends are joined when they lie on a common edge E bounding both faces (each
// end's rest point within the join distance plus E's tolerance of E, shape_side.h) and their
// points at the frame's time are within the join distance of each other (plus the motion between
// the two pairs' sample times, where a frame at an event's very time shows one pair just after
// it). Ends are matched nearest first, each at most once. Closed loops are wires of one piece;
// chains of segments are closed wires where the last end meets the first, open otherwise (their
// ends on free edges of a shell, or on edges of loose faces).
//
// Limit: an end at a corner where the curve leaves through a vertex (not through an edge) joins
// the nearest end on any edge through that vertex; a curve passing exactly through a vertex is
// a degenerate moment and may leave ends unjoined there.
#pragma once

#include <vector>

#include "tracer/track/loop.h"
#include "tracer/track/shape_side.h"

namespace tracer {

// The curves of one face pair at one frame.
struct PairCurves {
  int faceA = -1, faceB = -1;          // the pair's faces in their shapes' face order
  const std::vector<Loop>* loops = nullptr;
  double sampleTime = 0;               // the time the loops are exact at
};

// A piece of a wire: a curve of pair `pair` (an index into the PairCurves given), run backwards
// in the wire when `reversed`.
struct WirePiece {
  int pair = -1;
  int loop = -1;
  bool reversed = false;
};

struct Wire {
  std::vector<WirePiece> pieces;  // in order along the wire
  bool closed = false;            // the last piece's end meets the first piece's start
};

struct JoinReport {
  int joins = 0;     // pairs of ends joined
  // Ends that lie on an edge shared by two faces of their shape but found no partner: a curve
  // the frame should have and does not (such a frame is not verified).
  int unjoined = 0;
};

// @param[in] distance     how far apart two ends may be to be joined (model units); the edges'
//                         own tolerances are added
// @param[in] eventSlack   how much further apart the ends of two pairs shown at different sample
//                         times may be: near a boundary event the ends move as the square root of
//                         the time, so the motion bound |dt| |U| does not cover them (the tracker's
//                         surgery radius does: the ends born at an event lie within it)
std::vector<Wire> joinWires(const std::vector<PairCurves>& pairs, const ShapeSide& a, const ShapeSide& b,
                            double distance, JoinReport* report = nullptr, double eventSlack = 0);

// The samples of a wire in order: the pieces' samples, each join's repeated point once (a closed
// wire does not repeat its first sample).
std::vector<Sample> wireSamples(const std::vector<PairCurves>& pairs, const Wire& wire);

}  // namespace tracer
