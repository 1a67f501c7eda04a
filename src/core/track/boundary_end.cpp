#include "tracer/track/boundary_end.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

#include "tracer/core/error.h"

namespace tracer {

const DeformingSurface& sideSurface(const IntersectionPair& pair, int side) {
  return side == 0 ? pair.a() : pair.b();
}
Vec2& sideParameters(Sample& q, int side) { return side == 0 ? q.s : q.sh; }
const Vec2& sideParameters(const Sample& q, int side) { return side == 0 ? q.s : q.sh; }

BoundaryCurve endCurve(const IntersectionPair& pair, const CurveEnd& end) {
  for (const BoundaryCurve& c : boundaryCurves(sideSurface(pair, end.side).base()))
    if (c.index == end.curve) return c;
  throw InvalidInput("boundary: surface " + std::string(end.side == 0 ? "A" : "B") +
                     " has no boundary curve " + std::to_string(end.curve));
}

namespace {

// J and F of the end system at q (own side O = end.side).
struct EndSystem {
  Eigen::Matrix3d J;
  Vec3 F, dU;
  DeformedD1 own, other;
};

EndSystem endSystem(const IntersectionPair& pair, double t, const BoundaryCurve& c, double w,
                    int side, const Sample& q) {
  const DeformingSurface& O = sideSurface(pair, side);
  const DeformingSurface& H = sideSurface(pair, 1 - side);
  EndSystem e;
  e.own = O.d1(sideParameters(q, side), t);
  e.other = H.d1(sideParameters(q, 1 - side), t);
  const Vec2 dc = c.tangent(w);
  e.J.col(0) = -(e.own.X0 * dc.x() + e.own.X1 * dc.y());  // -X_O,s c'(w)
  e.J.col(1) = e.other.X0;
  e.J.col(2) = e.other.X1;
  e.F = e.other.X - e.own.X;
  e.dU = e.other.U - e.own.U;
  return e;
}

bool wellPosed(const Eigen::Matrix3d& J) {
  const double scale = J.col(0).norm() * J.col(1).norm() * J.col(2).norm();
  return std::abs(J.determinant()) > 1e-12 * scale;
}

}  // namespace

bool solveEnd(const IntersectionPair& pair, double t, const CurveEnd& end, Sample& q,
              double tolerance, int maxIterations) {
  const BoundaryCurve c = endCurve(pair, end);
  const int side = end.side;
  const Surface& own = sideSurface(pair, side).base();
  const Surface& other = sideSurface(pair, 1 - side).base();
  Vec2& so = sideParameters(q, side);
  Vec2& sh = sideParameters(q, 1 - side);
  double w = c.parameterOf(so);
  so = own.wrap(c.point(w));
  for (int it = 0; it <= maxIterations; ++it) {
    const EndSystem e = endSystem(pair, t, c, w, side, q);
    if (!e.F.allFinite()) return false;
    if (e.F.norm() < tolerance) {
      pair.updateGeometry(q, t);
      return true;
    }
    if (it == maxIterations || !wellPosed(e.J)) return false;
    const Vec3 x = e.J.partialPivLu().solve(-e.F);
    w += x(0);
    sh += Vec2(x(1), x(2));
    so = own.wrap(c.point(w));
    sh = other.wrap(sh);
  }
  return false;
}

bool endVelocity(const IntersectionPair& pair, double t, const CurveEnd& end, const Sample& q,
                 double& dw, Vec2& dsOther) {
  const BoundaryCurve c = endCurve(pair, end);
  const EndSystem e = endSystem(pair, t, c, c.parameterOf(sideParameters(q, end.side)), end.side, q);
  if (!wellPosed(e.J)) return false;
  const Vec3 x = e.J.partialPivLu().solve(-e.dU);
  dw = x(0);
  dsOther = Vec2(x(1), x(2));
  return x.allFinite();
}

bool insideDomains(const IntersectionPair& pair, const Sample& q, double slack) {
  return pair.a().base().contains(q.s, slack) && pair.b().base().contains(q.sh, slack);
}

std::vector<Crossing> crossings(const IntersectionPair& pair, const Sample& in, const Sample& out) {
  std::vector<Crossing> r;
  for (int side = 0; side < 2; ++side) {
    const Surface& S = sideSurface(pair, side).base();
    const Vec2 a = sideParameters(in, side);
    const Vec2 d = S.delta(a, sideParameters(out, side));
    if (const TrimmedDomain* domain = S.trimmed()) {
      const auto hits = domain->chordCrossings(a, a + d);
      for (const auto& h : hits) r.push_back({{side, 4 + h.edge}, h.fraction});
      // The polygons are within their chord error of the edges: a chord that leaves the domain
      // near a polygon may miss it; the nearest edge is then the one left through.
      if (hits.empty() && !S.contains(a + d)) {
        double w, dist;
        const int k = domain->nearestEdge(a + d, w, dist);
        if (k >= 0) r.push_back({{side, 4 + k}, 1.0});
      }
      continue;
    }
    for (const BoundaryCurve& c : boundaryCurves(S)) {
      const double x = a[c.dir] + d[c.dir];
      const bool beyond = c.end == 0 ? x < c.value : x > c.value;
      if (!beyond || d[c.dir] == 0) continue;
      r.push_back({{side, c.index}, std::clamp((c.value - a[c.dir]) / d[c.dir], 0.0, 1.0)});
    }
  }
  std::sort(r.begin(), r.end(),
            [](const Crossing& x, const Crossing& y) { return x.fraction < y.fraction; });
  return r;
}

bool exitPoint(const IntersectionPair& pair, double t, const Sample& in, const Sample& out,
               double tolerance, Sample& end, CurveEnd& where) {
  for (const Crossing& c : crossings(pair, in, out)) {
    for (int attempt = 0; attempt < 2; ++attempt) {
      Sample q = attempt == 0 ? pair.between(in, out, c.fraction, t) : in;
      if (!solveEnd(pair, t, c.end, q, tolerance)) continue;
      if (!insideDomains(pair, q, 1e-9)) continue;
      end = q;
      where = c.end;
      return true;
    }
  }
  return false;
}

}  // namespace tracer
