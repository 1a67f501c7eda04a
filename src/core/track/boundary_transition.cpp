#include "tracer/track/boundary_transition.h"

#include <algorithm>
#include <cmath>

#include "tracer/core/error.h"
#include "tracer/core/tangent_coordinates.h"
#include "tracer/track/boundary_end.h"
#include "tracer/track/transition_system.h"

namespace tracer {
namespace {

constexpr long kBoundaryBoxBudget = 20000;  // boxes per boundary system (see solveGrown)
constexpr double kCellGrowth = 1e-6;  // relative growth of each system's box, as for transitions

// Tangent numerator N_i D - N D_i of a cell along direction i.
std::vector<Bernstein> tangentNumerator(const DeformedCell& c, int i) {
  std::vector<Bernstein> r;
  const Bernstein Di = c.D.derivative(i);
  for (int k = 0; k < 3; ++k) r.push_back(c.N[k].derivative(i) * c.D - c.N[k] * Di);
  return r;
}

// Solves f on [lo, hi] grown by a sliver; variables listed in `poleVars` (with the surface and
// direction they belong to) are shrunk off pole rows instead (see findTransitionPoints).
struct VarOwner {
  const Surface* surface = nullptr;
  int dir = 0;
};

std::vector<SolverRoot> solveGrown(std::vector<Bernstein> f, Eigen::VectorXd lo, Eigen::VectorXd hi,
                                   const std::vector<VarOwner>& owners, const SolverOptions& o) {
  const int n = static_cast<int>(lo.size());
  for (int k = 0; k < n; ++k) {
    const double w = hi(k) - lo(k);
    double lower = -kCellGrowth, upper = 1 + kCellGrowth;
    if (const Surface* s = owners[k].surface) {
      const ParamBox& box = s->box();
      const int dir = owners[k].dir;
      if (s->pole(dir, 0) && std::abs(lo(k) - box.lower(dir)) <= 1e-12 * w) lower = kCellGrowth;
      if (s->pole(dir, 1) && std::abs(hi(k) - box.upper(dir)) <= 1e-12 * w) upper = 1 - kCellGrowth;
    }
    for (Bernstein& p : f) p = p.restricted(k, lower, upper);
    const double l0 = lo(k);
    lo(k) = l0 + lower * w;
    hi(k) = l0 + upper * w;
  }
  // A boundary system of isolated roots needs few boxes; one that keeps splitting has a curve
  // or surface of roots (an edge of one face lying along the other face at some instant, two
  // edges that coincide). Such a contact is not generic: it is skipped, not chased down to
  // the solver's global guard (limit: it is not reported as an event).
  SolverOptions bounded = o;
  bounded.maxBoxes = std::min(o.maxBoxes, kBoundaryBoxBudget);
  try {
    return solvePolynomialSystem(f, lo, hi, bounded);
  } catch (const NotConverged&) {
    return {};
  }
}

double maxAbs(const Bernstein& p) {
  double m = 0;
  for (double c : p.coeffs()) m = std::max(m, std::abs(c));
  return m;
}

bool overlaps(const DeformedCell& a, const DeformedCell& b, double slack) {
  return !(((a.lo.array() - slack) > b.hi.array()).any() ||
           ((b.lo.array() - slack) > a.hi.array()).any());
}

bool onEdge(const ParamBox& cell, int dir, int end, double value) {
  const double c = end == 0 ? cell.lower(dir) : cell.upper(dir);
  return std::abs(c - value) <= 1e-12 * (1 + std::abs(value));
}

}  // namespace

void classifyBoundaryPoint(const IntersectionPair& pair, BoundaryPoint& p) {
  const int side = p.side;
  const DeformingSurface& O = sideSurface(pair, side);
  const DeformingSurface& H = sideSurface(pair, 1 - side);
  const Vec2 so = side == 0 ? p.s : p.sh, sH = side == 0 ? p.sh : p.s;
  const DeformedD2 x = O.d2(so, p.t), y = H.d2(sH, p.t);
  const Vec3 Nh = y.X0.cross(y.X1), dU = y.U - x.U;
  const double Dn = Nh.dot(dU);
  if (!(std::abs(Dn) > 1e-14 * Nh.norm() * (dU.norm() + 1e-300)))
    throw DegenerateGeometry(
        "boundary: the relative motion is tangent to the other surface at a boundary point");
  p.point = 0.5 * (x.X + y.X);
  auto along = [&](const Vec2& e) { return Vec3(e.x() * x.X0 + e.y() * x.X1); };
  if (p.kind == BoundaryPointKind::Crossing) {
    // Each end's velocity along its own edge of I, and its rate into the other face.
    const CurveEnd ends[2] = {{0, p.curve}, {1, p.curveB}};
    Sample q;
    q.s = p.s;
    q.sh = p.sh;
    for (int i = 0; i < 2; ++i) {
      double dw;
      Vec2 dOther;
      if (!endVelocity(pair, p.t, ends[i], q, dw, dOther))
        throw DegenerateGeometry(
            "boundary: an end point's motion is singular where two faces' boundaries cross");
      const BoundaryCurve own = endCurve(pair, ends[i]), other = endCurve(pair, ends[1 - i]);
      const double rate = other.inward().dot(dOther);
      const DeformedD1 d = sideSurface(pair, i).d1(sideParameters(q, i), p.t);
      const Vec3 zeta = (own.running() == 0 ? d.X0 : d.X1) * dw + d.U;
      p.slopes[i] = 1 / rate;
      p.speeds[i] = zeta.norm() / std::abs(rate);
    }
    return;
  }
  if (p.kind == BoundaryPointKind::Corner) {
    const BoundaryVertex v = boundaryVertices(O.base())[p.vertex];
    for (int i = 0; i < 2; ++i) {
      const Vec3 Xe = along(v.along[i]);
      p.slopes[i] = Nh.dot(Xe) / Dn;
      p.speeds[i] = Xe.norm();
    }
    return;
  }
  const BoundaryCurve c = endCurve(pair, {side, p.curve});
  const Vec3 Xc = along(c.tangent());
  const Vec3 Xcc = c.running() == 0 ? x.X00 : x.X11;  // X_O,ss(c', c'); c'' = 0 on an iso-line
  Vec2 a;
  if (!tangentCoordinates(y.X0, y.X1, Xc, a))
    throw DegenerateGeometry(
        "boundary: the other surface's parametrisation is singular at a boundary point");
  const double second =
      Nh.dot(y.X00 * a.x() * a.x() + 2 * y.X01 * a.x() * a.y() + y.X11 * a.y() * a.y());
  p.curvature = (Nh.dot(Xcc) - second) / Dn;
  p.inwardSlope = Nh.dot(along(c.inward())) / Dn;
  p.inwardSpeed = along(c.inward()).norm();
  p.speed = Xc.norm();
}

int endsNear(const BoundaryPoint& p, double dt) {
  if (p.kind == BoundaryPointKind::Tangency) return dt * p.curvature > 0 ? 2 : 0;
  int n = 0;
  for (double g : p.slopes) n += dt / g > 0 ? 1 : 0;
  return n;
}

double boundaryOffsetForRadius(const BoundaryPoint& p, double radius) {
  if (p.kind == BoundaryPointKind::Tangency) {
    const double w = radius / std::max(p.speed, 1e-300);
    return 0.5 * std::abs(p.curvature) * w * w;
  }
  double off = 1e300;
  for (int i = 0; i < 2; ++i)
    off = std::min(off, radius * std::abs(p.slopes[i]) / std::max(p.speeds[i], 1e-300));
  return off;
}

double boundaryRadius(const BoundaryPoint& p, double dt) {
  if (p.kind == BoundaryPointKind::Tangency)
    return p.speed * std::sqrt(2 * std::abs(dt) / std::max(std::abs(p.curvature), 1e-300));
  double r = 0;
  for (int i = 0; i < 2; ++i)
    r = std::max(r, p.speeds[i] * std::abs(dt) / std::max(std::abs(p.slopes[i]), 1e-300));
  return r;
}

std::vector<BoundaryPoint> findBoundaryPoints(const IntersectionPair& pair, double t0, double t1,
                                              const SolverOptions& o, BoundaryStats* statsOut) {
  const double lo = std::min(t0, t1), hi = std::max(t0, t1);
  BoundaryStats st;
  std::vector<BoundaryPoint> points;
  const double slack = 1e-9 * pair.size();
  const std::vector<DeformedCell> cells[2] = {deformedCells(pair.a(), lo, hi),
                                              deformedCells(pair.b(), lo, hi)};
  auto add = [&](BoundaryPoint p) {
    classifyBoundaryPoint(pair, p);
    const bool duplicate = std::any_of(points.begin(), points.end(), [&](const BoundaryPoint& q) {
      return q.kind == p.kind && std::abs(q.t - p.t) <= 1e-9 * (hi - lo) &&
             (q.point - p.point).norm() <= 1e-7 * pair.size();
    });
    if (!duplicate) points.push_back(p);
  };
  for (int side = 0; side < 2; ++side) {
    const DeformingSurface& O = sideSurface(pair, side);
    const DeformingSurface& H = sideSurface(pair, 1 - side);
    const Surface& hs = H.base();
    // Roots must lie on H's face, and H's normal must exist there (not at a pole).
    auto regularOnH = [&](const Vec2& sH, double t) {
      if (!hs.contains(sH, 1e-12)) return false;
      const DeformedD1 y = H.d1(sH, t);
      return y.normal().norm() > 1e-8 * y.X0.norm() * y.X1.norm();
    };
    auto assign = [&](BoundaryPoint& p, const Vec2& so, const Vec2& sH) {
      p.s = side == 0 ? so : sH;
      p.sh = side == 0 ? sH : so;
    };
    for (const BoundaryCurve& c : boundaryCurves(O.base())) {
      const int r = c.running();
      for (const DeformedCell& ca : cells[side]) {
        if (!onEdge(ca.box, c.dir, c.end, c.value)) continue;
        std::vector<Bernstein> Nw = tangentNumerator(ca, r);
        std::vector<Bernstein> No;
        for (int k = 0; k < 3; ++k) {
          Nw[k] = sliceVariable(Nw[k], c.dir, c.end);
          No.push_back(liftVariables(sliceVariable(ca.N[k], c.dir, c.end), 4, {0, 3}));
        }
        const Bernstein Do = liftVariables(sliceVariable(ca.D, c.dir, c.end), 4, {0, 3});
        for (Bernstein& q : Nw) q = liftVariables(q, 4, {0, 3});
        for (const DeformedCell& cb : cells[1 - side]) {
          if (!overlaps(ca, cb, slack)) continue;
          std::vector<Bernstein> B0 = tangentNumerator(cb, 0), B1 = tangentNumerator(cb, 1);
          for (auto* v : {&B0, &B1})
            for (Bernstein& q : *v) q = liftVariables(q, 4, {1, 2, 3});
          std::vector<Bernstein> n = {B0[1] * B1[2] - B0[2] * B1[1], B0[2] * B1[0] - B0[0] * B1[2],
                                      B0[0] * B1[1] - B0[1] * B1[0]};
          for (int k : {1, 2}) divideBoundaryFactors(n, k);
          const Bernstein Dh = liftVariables(cb.D, 4, {1, 2, 3});
          std::vector<Bernstein> f;
          for (int k = 0; k < 3; ++k)
            f.push_back(liftVariables(cb.N[k], 4, {1, 2, 3}) * Do - No[k] * Dh);
          f.push_back(Nw[0] * n[0] + Nw[1] * n[1] + Nw[2] * n[2]);
          // The curve runs parallel to this edge wherever it crosses the cells (two planes
          // with a common edge direction): no isolated tangency, and the solver would chase
          // a 2-D root set. Limit: a curve that lies along the edge at some instant is not
          // reported.
          if (maxAbs(f[3]) <= 1e-12 * std::max(maxAbs(Nw[0]) + maxAbs(Nw[1]) + maxAbs(Nw[2]), 1e-300) *
                                   std::max(maxAbs(n[0]) + maxAbs(n[1]) + maxAbs(n[2]), 1e-300)) {
            ++st.parallel;
            continue;
          }
          Eigen::VectorXd dlo(4), dhi(4);
          dlo << ca.box.lower(r), cb.box.u0, cb.box.v0, lo;
          dhi << ca.box.upper(r), cb.box.u1, cb.box.v1, hi;
          ++st.systems;
          const auto roots = solveGrown(f, dlo, dhi, {{}, {&hs, 0}, {&hs, 1}, {}}, o);
          for (const SolverRoot& x : roots) {
            ++st.roots;
            const double w = x.x(0), t = x.x(3);
            const double span = c.w1 - c.w0;
            if (t < lo - 1e-12 * (hi - lo) || t > hi + 1e-12 * (hi - lo)) continue;
            // Strictly inside the curve: a tangency at a corner is not generic (limit).
            if (!O.base().periodic(r) && (w <= c.w0 + 1e-9 * span || w >= c.w1 - 1e-9 * span))
              continue;
            const Vec2 sH(x.x(1), x.x(2));
            if (!regularOnH(sH, t)) continue;
            BoundaryPoint p;
            p.kind = BoundaryPointKind::Tangency;
            p.side = side;
            p.curve = c.index;
            p.name = c.name;
            p.t = t;
            p.certified = x.certified;
            assign(p, c.point(w), sH);
            add(p);
          }
        }
      }
    }
    const std::vector<BoundaryVertex> vertices = boundaryVertices(O.base());
    for (size_t vi = 0; vi < vertices.size(); ++vi) {
      const BoundaryVertex& v = vertices[vi];
      const int eu = v.curves[0] % 2, ev = v.curves[1] % 2;
      for (const DeformedCell& ca : cells[side]) {
        if (!onEdge(ca.box, 0, eu, v.s.x()) || !onEdge(ca.box, 1, ev, v.s.y())) continue;
        std::vector<Bernstein> No;
        for (int k = 0; k < 3; ++k)
          No.push_back(liftVariables(sliceVariable(sliceVariable(ca.N[k], 0, eu), 0, ev), 3, {2}));
        const Bernstein Do =
            liftVariables(sliceVariable(sliceVariable(ca.D, 0, eu), 0, ev), 3, {2});
        for (const DeformedCell& cb : cells[1 - side]) {
          if (!overlaps(ca, cb, slack)) continue;
          const Bernstein Dh = cb.D;
          std::vector<Bernstein> f;
          for (int k = 0; k < 3; ++k) f.push_back(cb.N[k] * Do - No[k] * Dh);
          Eigen::VectorXd dlo(3), dhi(3);
          dlo << cb.box.u0, cb.box.v0, lo;
          dhi << cb.box.u1, cb.box.v1, hi;
          ++st.systems;
          for (const SolverRoot& x : solveGrown(f, dlo, dhi, {{&hs, 0}, {&hs, 1}, {}}, o)) {
            ++st.roots;
            const double t = x.x(2);
            if (t < lo - 1e-12 * (hi - lo) || t > hi + 1e-12 * (hi - lo)) continue;
            const Vec2 sH(x.x(0), x.x(1));
            if (!regularOnH(sH, t)) continue;
            BoundaryPoint p;
            p.kind = BoundaryPointKind::Corner;
            p.side = side;
            p.vertex = static_cast<int>(vi);
            p.name = v.name;
            p.t = t;
            p.certified = x.certified;
            assign(p, v.s, sH);
            add(p);
          }
        }
      }
    }
  }
  // Crossings of A's and B's boundary curves on the intersection.
  for (const BoundaryCurve& ca : boundaryCurves(pair.a().base())) {
    for (const DeformedCell& a : cells[0]) {
      if (!onEdge(a.box, ca.dir, ca.end, ca.value)) continue;
      std::vector<Bernstein> Na;
      for (int k = 0; k < 3; ++k)
        Na.push_back(liftVariables(sliceVariable(a.N[k], ca.dir, ca.end), 3, {0, 2}));
      const Bernstein Da = liftVariables(sliceVariable(a.D, ca.dir, ca.end), 3, {0, 2});
      for (const BoundaryCurve& cb : boundaryCurves(pair.b().base())) {
        for (const DeformedCell& b : cells[1]) {
          if (!onEdge(b.box, cb.dir, cb.end, cb.value) || !overlaps(a, b, slack)) continue;
          std::vector<Bernstein> f;
          const Bernstein Db = liftVariables(sliceVariable(b.D, cb.dir, cb.end), 3, {1, 2});
          for (int k = 0; k < 3; ++k)
            f.push_back(liftVariables(sliceVariable(b.N[k], cb.dir, cb.end), 3, {1, 2}) * Da -
                        Na[k] * Db);
          Eigen::VectorXd dlo(3), dhi(3);
          dlo << a.box.lower(ca.running()), b.box.lower(cb.running()), lo;
          dhi << a.box.upper(ca.running()), b.box.upper(cb.running()), hi;
          ++st.systems;
          for (const SolverRoot& x : solveGrown(f, dlo, dhi, {{}, {}, {}}, o)) {
            ++st.roots;
            const double t = x.x(2);
            if (t < lo - 1e-12 * (hi - lo) || t > hi + 1e-12 * (hi - lo)) continue;
            const Vec2 s = ca.point(x.x(0)), sh = cb.point(x.x(1));
            if (!pair.a().base().contains(s, 1e-12) || !pair.b().base().contains(sh, 1e-12))
              continue;
            BoundaryPoint p;
            p.kind = BoundaryPointKind::Crossing;
            p.side = 0;
            p.curve = ca.index;
            p.curveB = cb.index;
            p.name = ca.name + "/" + cb.name;
            p.t = t;
            p.s = s;
            p.sh = sh;
            p.certified = x.certified;
            add(p);
          }
        }
      }
    }
  }
  std::sort(points.begin(), points.end(),
            [](const BoundaryPoint& a, const BoundaryPoint& b) { return a.t < b.t; });
  if (statsOut) *statsOut = st;
  return points;
}

}  // namespace tracer
