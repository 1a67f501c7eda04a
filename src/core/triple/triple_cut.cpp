#include "tracer/triple/triple_cut.h"

#include <algorithm>
#include <limits>

namespace tracer {
namespace {

struct Nearest {
  double distance = std::numeric_limits<double>::infinity();
  int segment = 0;
};

// The segment points[k] -> points[k + 1] (the closing one too for a closed curve) nearest to p.
Nearest nearestSegment(const PairPolyline& c, const Vec3& p) {
  Nearest best;
  const int n = static_cast<int>(c.points.size());
  for (int k = 0; k < (c.closed ? n : n - 1); ++k) {
    const Vec3& a = c.points[k];
    const Vec3 d = c.points[(k + 1) % n] - a;
    const double l2 = d.squaredNorm();
    const double tau = l2 == 0 ? 0.0 : std::clamp((p - a).dot(d) / l2, 0.0, 1.0);
    const double dist = (a + tau * d - p).norm();
    if (dist < best.distance) best = {dist, k};
  }
  return best;
}

}  // namespace

std::vector<std::vector<TripleVertex>> attachTriplePoints(std::vector<PairPolyline>& curves,
                                                          const std::vector<TripleMark>& points, double same) {
  static const int kFaces[3][2] = {{0, 1}, {0, 2}, {1, 2}};
  std::vector<std::vector<TripleVertex>> vertices(curves.size());
  for (const TripleMark& tp : points)
    for (int pair = 0; pair < 3; ++pair) {
      int which = -1;
      Nearest best;
      for (int c = 0; c < static_cast<int>(curves.size()); ++c) {
        if (curves[c].pair != pair || curves[c].points.size() < 2) continue;
        const Nearest n = nearestSegment(curves[c], tp.point);
        if (which < 0 || n.distance < best.distance) {
          best = n;
          which = c;
        }
      }
      if (which < 0) continue;
      PairPolyline& c = curves[which];
      const int n = static_cast<int>(c.points.size()), k = best.segment, next = (k + 1) % n;
      const double seg = (c.points[next] - c.points[k]).norm();
      if (best.distance > 0.25 * seg) continue;
      const Vec2 &first = tp.uv[kFaces[pair][0]], &second = tp.uv[kFaces[pair][1]];
      const double near = same * std::max(seg, 1.0);
      int index = -1;
      if ((tp.point - c.points[k]).norm() <= near)
        index = k;
      else if ((tp.point - c.points[next]).norm() <= near)
        index = next;
      std::vector<TripleVertex>& v = vertices[which];
      if (index >= 0) {
        c.points[index] = tp.point;
        c.uvFirst[index] = first;
        c.uvSecond[index] = second;
      } else {
        index = k + 1;
        c.points.insert(c.points.begin() + index, tp.point);
        c.uvFirst.insert(c.uvFirst.begin() + index, first);
        c.uvSecond.insert(c.uvSecond.begin() + index, second);
        for (TripleVertex& x : v)
          if (x.sample >= index) ++x.sample;
      }
      v.push_back({index, tp.id});
      std::sort(v.begin(), v.end(), [](const TripleVertex& a, const TripleVertex& b) {
        return a.sample < b.sample || (a.sample == b.sample && a.id < b.id);
      });
    }
  return vertices;
}

std::vector<std::pair<int, int>> piecesBetween(int samples, bool closed, const std::vector<TripleVertex>& vertices) {
  std::vector<std::pair<int, int>> out;
  if (samples <= 0) return out;
  if (vertices.empty()) {
    out.emplace_back(0, samples - 1);
    return out;
  }
  if (closed) {
    for (size_t j = 0; j < vertices.size(); ++j)
      out.emplace_back(vertices[j].sample, vertices[(j + 1) % vertices.size()].sample);
    return out;
  }
  std::vector<int> bounds{0};
  for (const TripleVertex& v : vertices) bounds.push_back(v.sample);
  bounds.push_back(samples - 1);
  for (size_t j = 0; j + 1 < bounds.size(); ++j)
    if (bounds[j + 1] > bounds[j]) out.emplace_back(bounds[j], bounds[j + 1]);
  return out;
}

}  // namespace tracer
