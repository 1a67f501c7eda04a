// Local surgery on the loops at a transition point (paper §4.3): the geometric steps of
// creation, annihilation and the switch of two arcs (split or merge). The tracker sequences
// them in time (tracker.cpp); each step here works on curves frozen at one time.
#pragma once

#include <vector>

#include "tracer/track/loop.h"
#include "tracer/track/march.h"
#include "tracer/track/transition.h"

namespace tracer {

// Scales of the quadric approximation at a transition point for a time offset dt.
struct LocalScale {
  double radius = 0;   // largest radius (3D) of the contour t - t_p = +-dt of the osculating quadric
  double minRadius = 0;  // smallest such radius: the neck width of a saddle
};
LocalScale localScale(const IntersectionPair& pair, const TransitionPoint& p, double dt);
// The time offset whose contour has the given largest 3D radius.
double timeOffsetForRadius(const IntersectionPair& pair, const TransitionPoint& p, double radius);

// A new loop born at an extremum: at time t (on the side of p where the loop exists) a point
// of the osculating quadric's contour (Algorithm 3's map), refined, then marched round with
// steps fitted to the loop's size. Throws NotConverged when the loop cannot be built.
// Where the march fails (so close to p that the surfaces are nearly tangent along the whole
// loop), the loop is quadricLoop's.
Loop createLoop(const IntersectionPair& pair, const TransitionPoint& p, double t, const MarchOptions& march);

// The new loop at time t (on the side of extremum p where it exists) as `samples` points of
// the osculating quadric's contour, each refined onto the exact intersection in the plane
// through p that holds the common normal and the point's direction (so their order is the
// contour's). Valid while the loop is small against the curvatures (the contour is then
// star-shaped about p). Throws NotConverged where a point does not refine.
Loop quadricLoop(const IntersectionPair& pair, const TransitionPoint& p, double t, double tolerance,
                 int samples = 32);

// Removes the loop that shrinks into p: the one whose samples all lie within `radius` of it.
// Returns false (nothing removed) when there is none.
bool removeLoopAround(std::vector<Loop>& loops, const Vec3& centre, double radius);

// An open piece of a loop left by cutting, with the index of the loop it came from.
struct Piece {
  Loop curve;  // open; its ends are cut ends (side -1) or the boundary ends of the segment it came
               // from
  int origin = -1;
};

// Removes every sample within `radius` of centre and breaks every chord that crosses that disk
// (a boundary end inside the disk goes too: the piece then ends in a cut end).
// Loops that do not come near stay in `loops`; the others become pieces. Returns the pieces.
std::vector<Piece> cutAround(std::vector<Loop>& loops, const Vec3& centre, double radius);
// The same around several disks at once (simultaneous events).
struct Disk {
  Vec3 centre = Vec3::Zero();
  double radius = 0;
};
std::vector<Piece> cutAround(std::vector<Loop>& loops, const std::vector<Disk>& disks);

// Joins the pieces' cut ends through the region around centre by marching the exact curves at
// time t from each end to the end it meets, or out of a face to an exact end point on its
// boundary; assembles closed loops and open segments (a piece's own boundary ends stay).
// Throws NotConverged when a march fails.
std::vector<Loop> reconnect(const IntersectionPair& pair, double t, std::vector<Piece> pieces,
                            const MarchOptions& march);

}  // namespace tracer
