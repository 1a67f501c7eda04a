#include "tracer/track/boundary_transition.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>

#include <Eigen/Dense>

#include "tracer/core/error.h"
#include "tracer/core/tangent_coordinates.h"
#include "tracer/track/boundary_end.h"
#include "tracer/track/boundary_pieces.h"
#include "tracer/trace/surface_cells.h"
#include "tracer/track/motion_forms.h"
#include "tracer/track/transition_system.h"

namespace tracer {
namespace {

constexpr long kBoundaryBoxBudget = 20000;  // boxes per boundary system (see solveGrown)
constexpr double kCellGrowth = 1e-6;  // relative growth of each system's box, as for transitions

// Solves f on [lo, hi] grown by a sliver; variables listed in `poleVars` (with the surface and
// direction they belong to) are shrunk off pole rows instead (see findTransitionPoints).
struct VarOwner {
  const Surface* surface = nullptr;
  int dir = 0;
};

std::vector<SolverRoot> solveGrown(std::vector<Bernstein> f, Eigen::VectorXd lo, Eigen::VectorXd hi,
                                   const std::vector<VarOwner>& owners, const SolverOptions& o,
                                   bool* overflow = nullptr) {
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
    if (overflow) *overflow = true;
    return {};
  }
}

double maxAbs(const Bernstein& p) {
  double m = 0;
  for (double c : p.coeffs()) m = std::max(m, std::abs(c));
  return m;
}

// The generators next to an apex point p of side O (at 1e-6 of the box from the row; the cone
// is straight there to that order): O's parameters there, the unit direction d from the apex
// and g = n.d / n.dU (n: H's unit normal at the apex, dU the relative velocity).
struct ApexRay {
  Vec2 s;
  Vec3 d;
  double g;
};
std::vector<ApexRay> apexRays(const IntersectionPair& pair, const BoundaryPoint& p, const Vec3& apex, const Vec3& n) {
  const DeformingSurface& O = sideSurface(pair, p.side);
  const DeformingSurface& H = sideSurface(pair, 1 - p.side);
  const Surface& os = O.base();
  const Vec2 so = p.side == 0 ? p.s : p.sh, sH = p.side == 0 ? p.sh : p.s;
  const double c = n.dot(H.d1(sH, p.t).U - O.d1(so, p.t).U);
  const int dir = p.vertex / 2, end = p.vertex % 2, other = 1 - dir;
  constexpr int kRays = 64;
  std::vector<ApexRay> out;
  for (int k = 0; k < kRays; ++k) {
    Vec2 s;
    s[dir] = (end == 0 ? os.box().lower(dir) : os.box().upper(dir)) + (end == 0 ? 1e-6 : -1e-6) * os.box().extent(dir);
    s[other] = os.box().lower(other) + os.box().extent(other) * (k + 0.5) / kRays;
    const Vec3 d = O.point(s, p.t) - apex;
    if (!(d.norm() > 0)) continue;
    out.push_back({s, d.normalized(), n.dot(d.normalized()) / c});
  }
  return out;
}

}  // namespace

bool apexCurvePoint(const IntersectionPair& pair, const BoundaryPoint& p, double t, double tolerance, Sample& q) {
  const DeformingSurface& O = sideSurface(pair, p.side);
  const DeformingSurface& H = sideSurface(pair, 1 - p.side);
  const Vec2 so = p.side == 0 ? p.s : p.sh, sH = p.side == 0 ? p.sh : p.s;
  const DeformedD1 y = H.d1(sH, p.t);
  const Vec3 n = y.normal().normalized();
  const double dt = t - p.t;
  const ApexRay* best = nullptr;
  const std::vector<ApexRay> rays = apexRays(pair, p, O.point(so, p.t), n);
  for (const ApexRay& r : rays)
    if (dt * r.g > 0 && (!best || std::abs(r.g) > std::abs(best->g))) best = &r;
  if (!best) return false;
  // Along the generator to the distance dt / g (the row's parameter scaled by the 3D speed).
  const double rho = dt / best->g;
  const Vec2 step = best->s - so;
  const double speed = (O.point(best->s, p.t) - O.point(so, p.t)).norm() / step.norm();
  const Vec2 sO = O.base().wrap(so + step.normalized() * (rho / speed));
  Vec2 sh = sH;
  if (!pair.projectOnto(1 - p.side, O.point(sO, t), t, sh)) return false;
  q = Sample();
  q.s = p.side == 0 ? sO : sh;
  q.sh = p.side == 0 ? sh : sO;
  return pair.refine(q, t, tolerance, 20).converged;
}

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
      const double rate = other.inward(other.parameterOf(sideParameters(q, 1 - i))).dot(dOther);
      const DeformedD1 d = sideSurface(pair, i).d1(sideParameters(q, i), p.t);
      const Vec2 dc = own.tangent(own.parameterOf(sideParameters(q, i)));
      const Vec3 zeta = (d.X0 * dc.x() + d.X1 * dc.y()) * dw + d.U;
      p.slopes[i] = 1 / rate;
      p.speeds[i] = zeta.norm() / std::abs(rate);
    }
    return;
  }
  if (p.kind == BoundaryPointKind::Apex) {
    p.slopes[0] = 1e300;
    p.slopes[1] = -1e300;
    for (const ApexRay& r : apexRays(pair, p, x.X, Nh.normalized())) {
      p.slopes[0] = std::min(p.slopes[0], r.g);
      p.slopes[1] = std::max(p.slopes[1], r.g);
    }
    p.speeds[0] = p.speeds[1] = 1;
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
  const double w = c.parameterOf(so);
  const Vec2 dc = c.tangent(w), ddc = c.second(w);
  const Vec3 Xc = along(dc);
  // X_O,ss(c', c') + X_O,s c''
  const Vec3 Xcc = x.X00 * dc.x() * dc.x() + 2 * x.X01 * dc.x() * dc.y() + x.X11 * dc.y() * dc.y() +
                   along(ddc);
  Vec2 a;
  if (!tangentCoordinates(y.X0, y.X1, Xc, a))
    throw DegenerateGeometry(
        "boundary: the other surface's parametrisation is singular at a boundary point");
  const double second =
      Nh.dot(y.X00 * a.x() * a.x() + 2 * y.X01 * a.x() * a.y() + y.X11 * a.y() * a.y());
  p.curvature = (Nh.dot(Xcc) - second) / Dn;
  p.inwardSlope = Nh.dot(along(c.inward(w))) / Dn;
  p.inwardSpeed = along(c.inward(w)).norm();
  p.speed = Xc.norm();
}

int endsNear(const BoundaryPoint& p, double dt) {
  if (p.kind == BoundaryPointKind::Apex) return 0;
  if (p.kind == BoundaryPointKind::Tangency) return dt * p.curvature > 0 ? 2 : 0;
  int n = 0;
  for (double g : p.slopes) n += dt / g > 0 ? 1 : 0;
  return n;
}

std::string apexKind(const BoundaryPoint& p, double dt) {
  if (p.slopes[0] * p.slopes[1] <= 0) return "apex_pass";
  return dt * p.slopes[1] > 0 ? "create" : "annihilate";
}

double boundaryOffsetForRadius(const BoundaryPoint& p, double radius) {
  // At an apex the nearest curve point on either side is |dt| / max |g| away.
  if (p.kind == BoundaryPointKind::Apex) return radius * std::max(std::abs(p.slopes[0]), std::abs(p.slopes[1]));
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
  if (p.kind == BoundaryPointKind::Apex)
    return std::abs(dt) / std::max(std::max(std::abs(p.slopes[0]), std::abs(p.slopes[1])), 1e-300);
  if (p.kind == BoundaryPointKind::Tangency)
    return p.speed * std::sqrt(2 * std::abs(dt) / std::max(std::abs(p.curvature), 1e-300));
  double r = 0;
  for (int i = 0; i < 2; ++i)
    r = std::max(r, p.speeds[i] * std::abs(dt) / std::max(std::abs(p.slopes[i]), 1e-300));
  return r;
}

double boundaryReach(const BoundaryPoint& p, double dt) {
  if (p.kind == BoundaryPointKind::Apex)
    return 3 * std::abs(dt) / std::max(std::min(std::abs(p.slopes[0]), std::abs(p.slopes[1])), 1e-300);
  double reach = boundaryRadius(p, dt);
  if (p.kind == BoundaryPointKind::Tangency)
    reach = std::max(reach, p.inwardSpeed * std::abs(dt) / std::max(std::abs(p.inwardSlope), 1e-300));
  return reach;
}

namespace {

// Newton with a central-difference Jacobian on R(x) = 0, for roots found on approximated
// pieces: it moves them onto the exact composition X(c(w), t). h: the difference steps.
// Stops below `tight`; keeps the best iterate and accepts it below `loose` (a root exactly at
// a joint of a fitted pcurve's pieces, whose tangent jumps by the fit's error, gets no closer).
// Returns false (x unchanged) otherwise: the approximation's root has no exact root near it.
bool polish(const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& R, Eigen::VectorXd& x,
            const Eigen::VectorXd& h, double tight, double loose) {
  Eigen::VectorXd y = x, best = x;
  double bestNorm = 1e300;
  const int n = static_cast<int>(x.size());
  for (int it = 0; it < 20; ++it) {
    const Eigen::VectorXd r = R(y);
    if (!r.allFinite()) break;
    if (r.norm() < bestNorm) {
      bestNorm = r.norm();
      best = y;
    }
    if (bestNorm <= tight) break;
    Eigen::MatrixXd J(r.size(), n);
    for (int k = 0; k < n; ++k) {
      Eigen::VectorXd a = y, b = y;
      a(k) += h(k);
      b(k) -= h(k);
      J.col(k) = (R(a) - R(b)) / (2 * h(k));
    }
    const Eigen::VectorXd step = J.colPivHouseholderQr().solve(-r);
    if (!step.allFinite()) break;
    y += step;
  }
  if (bestNorm > loose) return false;
  x = best;
  return true;
}

std::vector<Bernstein> lifted(const Bernstein (&p)[3], int vars, const std::vector<int>& map) {
  std::vector<Bernstein> r;
  for (int k = 0; k < 3; ++k) r.push_back(liftVariables(p[k], vars, map));
  return r;
}

bool boxesOverlap(const Vec3& alo, const Vec3& ahi, const Vec3& blo, const Vec3& bhi, double slack) {
  return !(((alo.array() - slack) > bhi.array()).any() || ((blo.array() - slack) > ahi.array()).any());
}

}  // namespace

std::vector<PointOnFace> pointOnOtherFace(const IntersectionPair& pair, int side, const Vec2& s,
                                          const std::vector<DeformedCell>& cellsH, double lo, double hi,
                                          const SolverOptions& o, BoundaryStats& st) {
  const DeformingSurface& O = sideSurface(pair, side);
  const Surface& hs = sideSurface(pair, 1 - side).base();
  const double slack = 1e-9 * pair.size();
  // The point moves on a straight line, X = x + t U: exact degree-1 forms in t (then moved by a
  // rigid motion's exact forms).
  const DeformedD1 x = O.bodyD1(s, 0);
  Bernstein Nc[3];
  for (int k = 0; k < 3; ++k) {
    Nc[k] = Bernstein({1});
    Nc[k].coeffs() = {x.X[k] + lo * x.U[k], x.X[k] + hi * x.U[k]};
  }
  if (const RigidMotion* m = O.motion()) applyMotion(motionForms(*m, lo, hi), Nc, Bernstein({0}, 1.0), 1, 0);
  Vec3 clo = Vec3::Constant(1e300), chi = Vec3::Constant(-1e300);
  for (size_t f = 0; f < Nc[0].size(); ++f) {
    const Vec3 q(Nc[0].coeffs()[f], Nc[1].coeffs()[f], Nc[2].coeffs()[f]);
    clo = clo.cwiseMin(q);
    chi = chi.cwiseMax(q);
  }
  const std::vector<Bernstein> No = lifted(Nc, 3, {2});
  std::vector<PointOnFace> out;
  for (const DeformedCell& cb : cellsH) {
    if (!boxesOverlap(clo, chi, cb.lo, cb.hi, slack)) continue;
    std::vector<Bernstein> f;
    for (int k = 0; k < 3; ++k) f.push_back(cb.N[k] - No[k] * cb.D);
    Eigen::VectorXd dlo(3), dhi(3);
    dlo << cb.box.u0, cb.box.v0, lo;
    dhi << cb.box.u1, cb.box.v1, hi;
    ++st.systems;
    for (const SolverRoot& root : solveGrown(f, dlo, dhi, {{&hs, 0}, {&hs, 1}, {}}, o)) {
      ++st.roots;
      const double t = root.x(2);
      if (t < lo - 1e-12 * (hi - lo) || t > hi + 1e-12 * (hi - lo)) continue;
      out.push_back({Vec2(root.x(0), root.x(1)), t, root.certified});
    }
  }
  return out;
}

std::vector<BoundaryPoint> findBoundaryPoints(const IntersectionPair& pair, double t0, double t1,
                                              const SolverOptions& o, BoundaryStats* statsOut) {
  const double lo = std::min(t0, t1), hi = std::max(t0, t1);
  // A rigid motion's systems hold on its time pieces only: each on its own, merged.
  if (const std::vector<double> cuts = timePieces({&pair.a(), &pair.b()}, lo, hi); cuts.size() > 2) {
    std::vector<BoundaryPoint> all;
    BoundaryStats sum;
    for (size_t i = 0; i + 1 < cuts.size(); ++i) {
      BoundaryStats st;
      for (BoundaryPoint& p : findBoundaryPoints(pair, cuts[i], cuts[i + 1], o, &st))
        if (std::none_of(all.begin(), all.end(), [&](const BoundaryPoint& q) {
              return q.kind == p.kind && std::abs(q.t - p.t) <= 1e-9 * (hi - lo) &&
                     (q.point - p.point).norm() <= 1e-7 * pair.size();
            }))
          all.push_back(std::move(p));
      sum.systems += st.systems;
      sum.roots += st.roots;
      sum.parallel += st.parallel;
      sum.edgeContacts.insert(sum.edgeContacts.end(), st.edgeContacts.begin(), st.edgeContacts.end());
    }
    if (statsOut) *statsOut = sum;
    return all;
  }
  BoundaryStats st;
  std::vector<BoundaryPoint> points;
  const double size = pair.size();
  const double slack = 1e-9 * size;
  const double approx = 1e-10 * size;  // error of approximated trimming-edge pieces
  const std::vector<DeformedCell> cells[2] = {deformedCells(pair.a(), lo, hi),
                                              deformedCells(pair.b(), lo, hi)};
  // Every boundary curve of each side as pieces.
  struct CurvePieces {
    BoundaryCurve curve;
    std::vector<EdgePiece> pieces;
  };
  std::vector<CurvePieces> curves[2];
  for (int side = 0; side < 2; ++side) {
    const DeformingSurface& O = sideSurface(pair, side);
    for (const BoundaryCurve& c : boundaryCurves(O.base()))
      curves[side].push_back({c, edgePieces(O, c, cells[side], lo, hi, approx)});
  }
  auto add = [&](BoundaryPoint p) {
    classifyBoundaryPoint(pair, p);
    const bool duplicate = std::any_of(points.begin(), points.end(), [&](const BoundaryPoint& q) {
      return q.kind == p.kind && std::abs(q.t - p.t) <= 1e-9 * (hi - lo) &&
             (q.point - p.point).norm() <= 1e-7 * size;
    });
    if (!duplicate) points.push_back(p);
  };
  auto inTime = [&](double t) { return t >= lo - 1e-12 * (hi - lo) && t <= hi + 1e-12 * (hi - lo); };
  // Two translating surfaces: t drops out of the tangency systems as it does out of the
  // transition system (transition_system.h, translationSystem).
  Vec3 W;
  const bool rigid = relativeTranslation(pair.a(), pair.b(), W);
  const Eigen::Matrix3d R = rigid ? motionFrame(W) : Eigen::Matrix3d::Identity();
  for (int side = 0; side < 2; ++side) {
    const DeformingSurface& O = sideSurface(pair, side);
    const DeformingSurface& H = sideSurface(pair, 1 - side);
    const Surface& hs = H.base();
    // Pieces of O's boundary curves whose tangency system has a curve of roots (it runs along
    // H: parallel, or over the solver's budget): checked below for a contact along the edge.
    struct AlongH {
      const BoundaryCurve* curve;
      const EdgePiece* piece;
    };
    std::vector<AlongH> alongH;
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
    // The exact tangency equations at (w, s_H, t): X_H - X_O(c(w)) and the sine of the angle
    // between X_O,s c' and H's tangent plane, times the size.
    auto tangencyResidual = [&](const BoundaryCurve& c) {
      return [&, c](const Eigen::VectorXd& x) {
        const Vec2 dc = c.tangent(x(0));
        const DeformedD1 a = O.d1(c.point(x(0)), x(3)), b = H.d1(Vec2(x(1), x(2)), x(3));
        const Vec3 along = a.X0 * dc.x() + a.X1 * dc.y(), n = b.normal();
        Eigen::VectorXd r(4);
        r.head<3>() = b.X - a.X;
        r(3) = size * along.dot(n) / (along.norm() * n.norm() + 1e-300);
        return r;
      };
    };
    // H's forms on a cell in the tangency system's variables (w, s_H, t): N, D and the normal
    // numerator, built once per cell (on first use), not once per piece that meets it.
    struct CellForms {
      std::vector<Bernstein> N, n;
      Bernstein D;
    };
    std::vector<std::unique_ptr<CellForms>> forms(cells[1 - side].size());
    auto formsOf = [&](size_t i) -> const CellForms& {
      if (!forms[i]) {
        const DeformedCell& cb = cells[1 - side][i];
        auto cf = std::make_unique<CellForms>();
        std::vector<Bernstein> B0 = tangentNumerator(cb, 0), B1 = tangentNumerator(cb, 1);
        for (auto* v : {&B0, &B1})
          for (Bernstein& q : *v) q = liftVariables(q, 4, {1, 2, 3});
        cf->n = {B0[1] * B1[2] - B0[2] * B1[1], B0[2] * B1[0] - B0[0] * B1[2], B0[0] * B1[1] - B0[1] * B1[0]};
        for (int k : {1, 2}) divideBoundaryFactors(cf->n, k);
        cf->N = lifted(cb.N, 4, {1, 2, 3});
        cf->D = liftVariables(cb.D, 4, {1, 2, 3});
        forms[i] = std::move(cf);
      }
      return *forms[i];
    };
    // A root (w, s_H, t) of a tangency system on a piece of curve c.
    auto tangencyRoot = [&](const BoundaryCurve& c, const EdgePiece& piece, Eigen::VectorXd x, bool certified) {
      if (!piece.exact) {
        Eigen::VectorXd h(4);
        h << 1e-7 * (c.w1 - c.w0), 1e-7 * hs.box().extent(0), 1e-7 * hs.box().extent(1), 1e-7 * (hi - lo);
        // A root of the approximation only: no tangency of the exact curve near it.
        if (!polish(tangencyResidual(c), x, h, 1e-13 * size, 1e-8 * size)) return;
      }
      const double w = x(0), t = x(3);
      const double span = c.w1 - c.w0;
      if (!inTime(t)) return;
      // Strictly inside the curve: a tangency at a corner is not generic (limit).
      if (!c.periodic && (w <= c.w0 + 1e-9 * span || w >= c.w1 - 1e-9 * span)) return;
      const Vec2 sH(x(1), x(2));
      if (!regularOnH(sH, t)) return;
      BoundaryPoint p;
      p.kind = BoundaryPointKind::Tangency;
      p.side = side;
      p.curve = c.index;
      p.name = c.name;
      p.t = t;
      p.certified = certified;
      assign(p, O.base().wrap(c.point(w)), sH);
      add(p);
    };
    // The curve runs parallel to the edge wherever it crosses the cells (two planes with a
    // common edge direction): no isolated tangency, and the solver would chase a 2-D root set.
    // Limit: a curve that lies along the edge at some instant is not reported.
    auto parallelRun = [&](const Bernstein& f, const std::vector<Bernstein>& T, const std::vector<Bernstein>& n) {
      return maxAbs(f) <= 1e-12 * std::max(maxAbs(T[0]) + maxAbs(T[1]) + maxAbs(T[2]), 1e-300) *
                              std::max(maxAbs(n[0]) + maxAbs(n[1]) + maxAbs(n[2]), 1e-300);
    };
    if (rigid) {
      // x_H - x_O = t (U_O - U_H) = t sigma W at a tangency; with e1, e2 normal to W, the
      // three polynomials in (w, s_H)
      //     e_k . (D_O P_H - w_H E),   T_w . n_H
      // (E / D_O the edge at t = 0, T_w its tangent numerator, P_H / w_H and n_H a cell of H
      // and its normal numerator: surface_cells.h), sums of tensor products, and t recovered.
      const double sigma = side == 0 ? 1 : -1, speed = W.norm();
      const Vec3 e1 = R.row(0), e2 = R.row(1);
      const SurfaceForms fh(hs, false);
      std::vector<Vec3> hlo(fh.cells().size()), hhi(fh.cells().size());
      for (size_t i = 0; i < fh.cells().size(); ++i) frameHull(fh.cells()[i].P, fh.cells()[i].w, R, hlo[i], hhi[i]);
      const Vec3 UO = O.field().constant();
      auto along = [](const Bernstein (&P)[3], const Vec3& e) {
        Bernstein r = P[0] * e[0];
        r.axpy(e[1], P[1]).axpy(e[2], P[2]);
        return r;
      };
      for (const CurvePieces& cp : curves[side]) {
        const BoundaryCurve& c = cp.curve;
        for (const EdgePiece& piece : cp.pieces) {
          // The edge at t = 0: N at the range's start is E + lo U_O D.
          const Bernstein D = sliceVariable(piece.D, 1, 0);
          const Bernstein De = D.elevated({piece.N[0].degree(0)});
          Bernstein E[3];
          for (int k = 0; k < 3; ++k) {
            E[k] = sliceVariable(piece.N[k], 1, 0);
            E[k].axpy(-lo * UO[k], De);
          }
          const std::vector<Bernstein> T = tangentNumerator(E, D, 0);
          const DirectionCone coneT = directionCone({T[0], T[1], T[2]});
          Vec3 elo, ehi;
          frameHull(E, De, R, elo, ehi);
          const Bernstein eE[2] = {along(E, e1), along(E, e2)};
          for (size_t ci = 0; ci < fh.cells().size(); ++ci) {
            // Equal along e1, e2; (x_H - x_O) . d = t sigma |W| with t in [lo, hi].
            const double a = hlo[ci].z() - ehi.z(), b = hhi[ci].z() - elo.z();
            const double tlo = std::min(sigma * lo, sigma * hi) * speed, thi = std::max(sigma * lo, sigma * hi) * speed;
            if (elo.x() - slack > hhi[ci].x() || hlo[ci].x() - slack > ehi.x() || elo.y() - slack > hhi[ci].y() ||
                hlo[ci].y() - slack > ehi.y() || a > thi + slack || b < tlo - slack)
              continue;
            if (!perpendicularPossible(coneT, fh.normalCone(ci))) continue;
            const SurfaceCell& h = fh.cells()[ci];
            const Form3& n = fh.normal(ci);
            const Bernstein wH = h.w.elevated(h.P[0].degrees());
            std::vector<Bernstein> f;
            for (int k = 0; k < 2; ++k) {
              Bernstein r = outer(De, along(h.P, k == 0 ? e1 : e2));
              r.axpy(-1.0, outer(eE[k], wH));
              f.push_back(std::move(r));
            }
            f.push_back(outerDot({T[0], T[1], T[2]}, n));
            if (parallelRun(f[2], T, {n[0], n[1], n[2]})) {
              ++st.parallel;
              alongH.push_back({&c, &piece});
              continue;
            }
            Eigen::VectorXd dlo(3), dhi(3);
            dlo << piece.w0, h.box.u0, h.box.v0;
            dhi << piece.w1, h.box.u1, h.box.v1;
            ++st.systems;
            bool overflow = false;
            const auto found = solveGrown(f, dlo, dhi, {{}, {&hs, 0}, {&hs, 1}}, o, &overflow);
            if (overflow) alongH.push_back({&c, &piece});
            for (const SolverRoot& root : found) {
              ++st.roots;
              Eigen::VectorXd x(4);
              x << root.x(0), root.x(1), root.x(2), 0;
              const Vec3 xO = O.base().point(O.base().wrap(c.point(x(0)))), xH = hs.point(Vec2(x(1), x(2)));
              x(3) = (xH - xO).dot(W) * sigma / (speed * speed);
              tangencyRoot(c, piece, x, root.certified);
            }
          }
        }
      }
    }
    for (const CurvePieces& cp : curves[side]) {
      if (rigid) break;
      const BoundaryCurve& c = cp.curve;
      for (const EdgePiece& piece : cp.pieces) {
        const std::vector<Bernstein> No = lifted(piece.N, 4, {0, 3});
        const Bernstein Do = liftVariables(piece.D, 4, {0, 3});
        std::vector<Bernstein> Nw;
        for (const Bernstein& q : tangentNumerator(piece.N, piece.D, 0)) Nw.push_back(liftVariables(q, 4, {0, 3}));
        for (size_t ci = 0; ci < cells[1 - side].size(); ++ci) {
          const DeformedCell& cb = cells[1 - side][ci];
          if (!boxesOverlap(piece.lo, piece.hi, cb.lo, cb.hi, slack)) continue;
          const CellForms& h = formsOf(ci);
          const std::vector<Bernstein>& n = h.n;
          std::vector<Bernstein> f;
          for (int k = 0; k < 3; ++k) f.push_back(h.N[k] * Do - No[k] * h.D);
          f.push_back(Nw[0] * n[0] + Nw[1] * n[1] + Nw[2] * n[2]);
          if (parallelRun(f[3], Nw, n)) {
            ++st.parallel;
            alongH.push_back({&c, &piece});
            continue;
          }
          Eigen::VectorXd dlo(4), dhi(4);
          dlo << piece.w0, cb.box.u0, cb.box.v0, lo;
          dhi << piece.w1, cb.box.u1, cb.box.v1, hi;
          ++st.systems;
          bool overflow = false;
          const auto roots = solveGrown(f, dlo, dhi, {{}, {&hs, 0}, {&hs, 1}, {}}, o, &overflow);
          if (overflow) alongH.push_back({&c, &piece});
          for (const SolverRoot& root : roots) {
            ++st.roots;
            tangencyRoot(c, piece, root.x, root.certified);
          }
        }
      }
    }
    // An edge lying on the other face at one instant (a pin's rim as it reaches a plate's face,
    // a box's edge as it lands on a table): a contact along a curve, which the tangency system
    // cannot single out (it holds along the whole edge). Five points of the piece (inside it)
    // on H, each by the corner system: where two or more reach H's face at one time, that is
    // the contact's time, reported to the tracker, which seeds the curves afresh after it.
    std::sort(alongH.begin(), alongH.end(), [](const AlongH& x, const AlongH& y) {
      return std::make_pair(x.curve->index, x.piece->w0) < std::make_pair(y.curve->index, y.piece->w0);
    });
    alongH.erase(std::unique(alongH.begin(), alongH.end(),
                             [](const AlongH& x, const AlongH& y) { return x.piece == y.piece; }),
                 alongH.end());
    for (const AlongH& a : alongH) {
      // Each point's times on H (inside H's face), and the times that two or more share: the
      // edge's points reach H at one instant only where the edge lies on H then (the pieces
      // checked are those whose tangency system holds along them). A point outside H's face
      // at that instant (a rim only partly over a plate's face) is no counter-example.
      struct Hit {
        double t;
        Vec2 so, sh;
      };
      std::vector<Hit> hits;
      for (int k = 1; k <= 5; ++k) {
        const double w = a.piece->w0 + (a.piece->w1 - a.piece->w0) * k / 6;
        const Vec2 so = O.base().wrap(a.curve->point(w));
        std::vector<double> own;
        for (const PointOnFace& r : pointOnOtherFace(pair, side, so, cells[1 - side], lo, hi, o, st)) {
          if (!hs.contains(r.sh, 1e-9)) continue;
          if (std::any_of(own.begin(), own.end(), [&](double u) { return std::abs(u - r.t) <= 1e-9 * (hi - lo); }))
            continue;  // one point found from two cells
          own.push_back(r.t);
          hits.push_back({r.t, so, r.sh});
        }
      }
      std::sort(hits.begin(), hits.end(), [](const Hit& x, const Hit& y) { return x.t < y.t; });
      for (size_t i = 0; i < hits.size();) {
        size_t j = i + 1;
        while (j < hits.size() && hits[j].t - hits[i].t <= 1e-9 * (hi - lo)) ++j;
        if (j - i >= 2) {
          EdgeContact contact;
          contact.side = side;
          contact.curve = a.curve->index;
          contact.name = a.curve->name;
          contact.t = hits[i].t;
          contact.s = side == 0 ? hits[i].so : hits[i].sh;
          contact.sh = side == 0 ? hits[i].sh : hits[i].so;
          Vec3 elo = Vec3::Constant(1e300), ehi = Vec3::Constant(-1e300);
          for (size_t k = i; k < j; ++k) {
            const Vec3 x = H.point(hits[k].sh, hits[k].t);
            elo = elo.cwiseMin(x);
            ehi = ehi.cwiseMax(x);
          }
          contact.point = H.point(hits[i].sh, hits[i].t);
          contact.extentLo = elo;
          contact.extentHi = ehi;
          const bool seen = std::any_of(st.edgeContacts.begin(), st.edgeContacts.end(), [&](const EdgeContact& e) {
            return e.side == side && e.curve == contact.curve && std::abs(e.t - contact.t) <= 1e-9 * (hi - lo);
          });
          if (!seen) st.edgeContacts.push_back(contact);
        }
        i = j;
      }
    }
    // Corners and apexes: a point of O, X_O(s, t), on H.
    struct PointOfO {
      BoundaryPointKind kind;
      int index;  // the corner's vertex index, or the apex row's iso index
      Vec2 s;
      std::string name;
    };
    std::vector<PointOfO> targets;
    const std::vector<BoundaryVertex> vertices = boundaryVertices(O.base());
    for (size_t vi = 0; vi < vertices.size(); ++vi)
      targets.push_back({BoundaryPointKind::Corner, static_cast<int>(vi), vertices[vi].s, vertices[vi].name});
    for (int dir = 0; dir < 2; ++dir)
      for (int end = 0; end < 2; ++end) {
        const Surface& os = O.base();
        if (!os.apex(dir, end)) continue;
        Vec2 s;
        s[dir] = end == 0 ? os.box().lower(dir) : os.box().upper(dir);
        s[1 - dir] = os.box().lower(1 - dir);
        // The row must stay one point under the field (limit: a normal offset opens it).
        bool point = true;
        const Vec3 U0 = O.bodyD1(s, 0).U;
        for (int k = 1; k < 8 && point; ++k) {
          Vec2 q = s;
          q[1 - dir] += os.box().extent(1 - dir) * k / 8;
          point = (O.bodyD1(q, 0).U - U0).norm() <= 1e-12 * std::max(U0.norm(), size);
        }
        if (point) targets.push_back({BoundaryPointKind::Apex, 2 * dir + end, s, "apex"});
      }
    for (const PointOfO& v : targets) {
      for (const PointOnFace& r : pointOnOtherFace(pair, side, v.s, cells[1 - side], lo, hi, o, st)) {
        if (!regularOnH(r.sh, r.t)) continue;
        BoundaryPoint p;
        p.kind = v.kind;
        p.side = side;
        p.vertex = v.index;
        p.name = v.name;
        p.t = r.t;
        p.certified = r.certified;
        assign(p, v.s, r.sh);
        add(p);
      }
    }
  }
  // Crossings of A's and B's boundary curves on the intersection.
  for (const CurvePieces& ca : curves[0]) {
    for (const CurvePieces& cb : curves[1]) {
      auto residual = [&](const Eigen::VectorXd& x) {
        Eigen::VectorXd r(3);
        r = pair.a().point(ca.curve.point(x(0)), x(2)) - pair.b().point(cb.curve.point(x(1)), x(2));
        return r;
      };
      for (const EdgePiece& a : ca.pieces) {
        const std::vector<Bernstein> Na = lifted(a.N, 3, {0, 2});
        const Bernstein Da = liftVariables(a.D, 3, {0, 2});
        for (const EdgePiece& b : cb.pieces) {
          if (!boxesOverlap(a.lo, a.hi, b.lo, b.hi, slack)) continue;
          const Bernstein Db = liftVariables(b.D, 3, {1, 2});
          const std::vector<Bernstein> Nb = lifted(b.N, 3, {1, 2});
          std::vector<Bernstein> f;
          for (int k = 0; k < 3; ++k) f.push_back(Nb[k] * Da - Na[k] * Db);
          Eigen::VectorXd dlo(3), dhi(3);
          dlo << a.w0, b.w0, lo;
          dhi << a.w1, b.w1, hi;
          ++st.systems;
          for (const SolverRoot& root : solveGrown(f, dlo, dhi, {{}, {}, {}}, o)) {
            ++st.roots;
            Eigen::VectorXd x = root.x;
            if (!a.exact || !b.exact) {
              Eigen::VectorXd h(3);
              h << 1e-7 * (ca.curve.w1 - ca.curve.w0), 1e-7 * (cb.curve.w1 - cb.curve.w0), 1e-7 * (hi - lo);
              if (!polish(residual, x, h, 1e-13 * size, 1e-8 * size)) continue;
            }
            const double t = x(2);
            if (!inTime(t)) continue;
            const Vec2 s = pair.a().base().wrap(ca.curve.point(x(0)));
            const Vec2 sh = pair.b().base().wrap(cb.curve.point(x(1)));
            if (!pair.a().base().contains(s, 1e-12) || !pair.b().base().contains(sh, 1e-12))
              continue;
            BoundaryPoint p;
            p.kind = BoundaryPointKind::Crossing;
            p.side = 0;
            p.curve = ca.curve.index;
            p.curveB = cb.curve.index;
            p.name = ca.curve.name + "/" + cb.curve.name;
            p.t = t;
            p.s = s;
            p.sh = sh;
            p.certified = root.certified;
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
