#include "tracer/geometry/boundary.h"

#include <cmath>

namespace tracer {

Vec2 BoundaryCurve::point(double w) const {
  if (trim) return trim->point(w);
  Vec2 s;
  s[dir] = value;
  s[1 - dir] = w;
  return s;
}

Vec2 BoundaryCurve::tangent(double w) const {
  if (trim) return trim->tangent(w);
  Vec2 e = Vec2::Zero();
  e[1 - dir] = 1;
  return e;
}

Vec2 BoundaryCurve::second(double w) const {
  if (trim) return trim->second(w);
  return Vec2::Zero();
}

Vec2 BoundaryCurve::inward(double w) const {
  if (trim) return trim->inward(w);
  Vec2 n = Vec2::Zero();
  n[dir] = end == 0 ? 1 : -1;
  return n;
}

double BoundaryCurve::parameterOf(const Vec2& s) const {
  if (trim) return trim->project(s);
  return s[1 - dir];
}

bool BoundaryCurve::covers(double w, double slack) const {
  return periodic || (w >= w0 - slack && w <= w1 + slack);
}

namespace {

constexpr int kFirstEdge = 4;  // curve index of a trimmed domain's edge 0

std::string isoName(int index) {
  return std::string(index / 2 == 0 ? "u" : "v") + (index % 2 == 0 ? "0" : "1");
}

// An iso-line is a boundary unless its direction wraps (a seam) or it is a single point that
// curves pass over (a pole).
bool isBoundary(const Surface& s, int dir, int end) {
  return !s.periodic(dir) && !s.pole(dir, end);
}

}  // namespace

std::string boundaryName(const Surface& surface, int index) {
  if (index < kFirstEdge) return isoName(index);
  const TrimmedDomain* d = surface.trimmed();
  const int k = index - kFirstEdge;
  if (d && k < static_cast<int>(d->edges().size())) return d->edges()[k].name;
  return "edge?";
}

std::vector<BoundaryCurve> boundaryCurves(const Surface& surface) {
  std::vector<BoundaryCurve> out;
  if (const TrimmedDomain* d = surface.trimmed()) {
    for (size_t k = 0; k < d->edges().size(); ++k) {
      const TrimEdge& e = d->edges()[k];
      BoundaryCurve c;
      c.index = kFirstEdge + static_cast<int>(k);
      c.dir = -1;
      c.trim = &e;
      c.w0 = e.w0;
      c.w1 = e.w1;
      c.periodic = e.closed;
      c.name = e.name;
      out.push_back(c);
    }
    return out;
  }
  const ParamBox& box = surface.box();
  for (int dir = 0; dir < 2; ++dir) {
    for (int end = 0; end < 2; ++end) {
      if (!isBoundary(surface, dir, end)) continue;
      BoundaryCurve c;
      c.index = 2 * dir + end;
      c.dir = dir;
      c.end = end;
      c.value = end == 0 ? box.lower(dir) : box.upper(dir);
      c.w0 = box.lower(1 - dir);
      c.w1 = box.upper(1 - dir);
      c.periodic = surface.periodic(1 - dir);
      c.name = isoName(c.index);
      out.push_back(c);
    }
  }
  return out;
}

std::vector<BoundaryVertex> boundaryVertices(const Surface& surface) {
  std::vector<BoundaryVertex> out;
  if (const TrimmedDomain* d = surface.trimmed()) {
    for (const TrimVertex& tv : d->vertices()) {
      BoundaryVertex v;
      v.s = tv.s;
      for (int i = 0; i < 2; ++i) {
        const TrimEdge& e = d->edges()[tv.edges[i]];
        v.curves[i] = kFirstEdge + tv.edges[i];
        v.w[i] = tv.w[i];
        // Into the edge: increasing w from its start, decreasing from its end.
        const bool atStart = std::abs(tv.w[i] - e.w0) <= std::abs(tv.w[i] - e.w1);
        const Vec2 t = e.tangent(tv.w[i]);
        v.along[i] = (atStart ? 1.0 : -1.0) * t.normalized();
      }
      v.name = d->edges()[tv.edges[0]].name + "/" + d->edges()[tv.edges[1]].name;
      out.push_back(v);
    }
    return out;
  }
  const ParamBox& box = surface.box();
  for (int eu = 0; eu < 2; ++eu) {
    for (int ev = 0; ev < 2; ++ev) {
      if (!isBoundary(surface, 0, eu) || !isBoundary(surface, 1, ev)) continue;
      BoundaryVertex v;
      v.curves[0] = eu;
      v.curves[1] = 2 + ev;
      v.s = Vec2(eu == 0 ? box.u0 : box.u1, ev == 0 ? box.v0 : box.v1);
      v.w[0] = v.s.y();  // u = const runs in v
      v.w[1] = v.s.x();
      v.along[0] = Vec2(0, ev == 0 ? 1 : -1);  // along u = const, into the v range
      v.along[1] = Vec2(eu == 0 ? 1 : -1, 0);
      v.name = std::string("u") + (eu ? "1" : "0") + "v" + (ev ? "1" : "0");
      out.push_back(v);
    }
  }
  return out;
}

}  // namespace tracer
