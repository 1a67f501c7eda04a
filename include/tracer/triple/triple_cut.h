// The curves of the three pairs of faces cut at the triple points (where all three faces meet):
// each triple point is put into the nearest curve of each pair, as one of its samples, so that
// the three pairs' curves through it share that exact point as a vertex, and each curve can be
// cut into pieces there.
//
// The curves are polylines of samples at one time (their 3D points and (u, v) on the pair's two
// faces), as any tracker gives them; the triple points carry their (u, v) on all three faces.
#pragma once

#include <vector>

#include "tracer/core/types.h"

namespace tracer {

// A curve of one pair: pair 0 is A-B, 1 is A-C, 2 is B-C.
struct PairPolyline {
  int pair = 0;
  bool closed = true;
  std::vector<Vec3> points;
  std::vector<Vec2> uvFirst, uvSecond;  // on the pair's first and second face
};

struct TripleMark {
  Vec3 point = Vec3::Zero();
  Vec2 uv[3] = {Vec2::Zero(), Vec2::Zero(), Vec2::Zero()};  // on A, B, C
  int id = -1;
};

// A triple point as a sample of a curve.
struct TripleVertex {
  int sample = 0;
  int id = -1;
};

// Puts each triple point (in order) into the nearest curve of each pair: the curve whose sample
// polygon passes nearest, if the point lies within a quarter of that segment's length of it
// (the polygon's sag there is far smaller). A sample within `same` of the point (relative to
// max(segment length, 1)) is replaced by it; otherwise it is inserted into the segment. Curves
// of fewer than two samples take none. Returns, per curve, its vertices in sample order; the
// curves are changed in place.
std::vector<std::vector<TripleVertex>> attachTriplePoints(std::vector<PairPolyline>& curves,
                                                          const std::vector<TripleMark>& points,
                                                          double same = 1e-12);

// The pieces of a curve between its vertices, as sample index ranges [first, last] (a closed
// curve's pieces run round its end: last may be below first); a curve without vertices is one
// piece (for a closed one [0, n - 1], closing on itself).
std::vector<std::pair<int, int>> piecesBetween(int samples, bool closed, const std::vector<TripleVertex>& vertices);

}  // namespace tracer
