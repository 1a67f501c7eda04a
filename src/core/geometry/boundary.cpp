#include "tracer/geometry/boundary.h"

namespace tracer {

Vec2 BoundaryCurve::point(double w) const {
  Vec2 s;
  s[dir] = value;
  s[1 - dir] = w;
  return s;
}

Vec2 BoundaryCurve::tangent() const {
  Vec2 e = Vec2::Zero();
  e[1 - dir] = 1;
  return e;
}

Vec2 BoundaryCurve::inward() const {
  Vec2 n = Vec2::Zero();
  n[dir] = end == 0 ? 1 : -1;
  return n;
}

std::string boundaryName(int index) {
  return std::string(index / 2 == 0 ? "u" : "v") + (index % 2 == 0 ? "0" : "1");
}

namespace {

// An iso-line is a boundary unless its direction wraps (a seam) or it is a single point that
// curves pass over (a pole).
bool isBoundary(const Surface& s, int dir, int end) {
  return !s.periodic(dir) && !s.pole(dir, end);
}

}  // namespace

std::vector<BoundaryCurve> boundaryCurves(const Surface& surface) {
  std::vector<BoundaryCurve> out;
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
      c.name = boundaryName(c.index);
      out.push_back(c);
    }
  }
  return out;
}

std::vector<BoundaryVertex> boundaryVertices(const Surface& surface) {
  std::vector<BoundaryVertex> out;
  const ParamBox& box = surface.box();
  for (int eu = 0; eu < 2; ++eu) {
    for (int ev = 0; ev < 2; ++ev) {
      if (!isBoundary(surface, 0, eu) || !isBoundary(surface, 1, ev)) continue;
      BoundaryVertex v;
      v.curves[0] = eu;
      v.curves[1] = 2 + ev;
      v.s = Vec2(eu == 0 ? box.u0 : box.u1, ev == 0 ? box.v0 : box.v1);
      v.along[0] = Vec2(0, ev == 0 ? 1 : -1);  // along u = const, into the v range
      v.along[1] = Vec2(eu == 0 ? 1 : -1, 0);
      v.name = std::string("u") + (eu ? "1" : "0") + "v" + (ev ? "1" : "0");
      out.push_back(v);
    }
  }
  return out;
}

}  // namespace tracer
