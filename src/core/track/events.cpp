#include "tracer/track/events.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "tracer/core/error.h"
#include "tracer/core/segment_distance.h"
#include "tracer/core/tangent_coordinates.h"
#include "tracer/track/boundary_end.h"
#include "tracer/track/pole_transition.h"

namespace tracer {
namespace {

// The 3D offset of a parameter offset ds on A at p (A's tangent map); at a pole point, of the
// offset ds in p's tangent frame.
Vec3 tangentImage(const IntersectionPair& pair, const TransitionPoint& p, const Vec2& ds) {
  if (p.poleSide >= 0) return p.frame * ds;
  const DeformedD1 x = pair.a().d1(p.s, p.t);
  return x.X0 * ds.x() + x.X1 * ds.y();
}

// Its length (first fundamental form).
double metricLength(const IntersectionPair& pair, const TransitionPoint& p, const Vec2& ds) {
  return tangentImage(pair, p, ds).norm();
}

// The start, to be refined at time t, of the contour point at parameter offset v from p
// (Algorithm 3's map: ds = v, ds^ = sigma v; at a pole point, v in its tangent frame, in 3D).
Sample contourStart(const IntersectionPair& pair, const TransitionPoint& p, const Vec2& v, double t) {
  if (p.poleSide >= 0) return poleOffsetSample(pair, p, p.frame * v, t);
  Sample q;
  q.s = pair.a().base().wrap(p.s + v);
  q.sh = pair.b().base().wrap(p.sh + p.sigma * v);
  return q;
}

// +1 if the sample's tangent points into the face whose boundary curve `end` the sample lies on,
// else -1: the sign of the tangent's component along the boundary's inward normal, in that
// face's parameters.
double intoFace(const IntersectionPair& pair, double t, const CurveEnd& end, const Sample& q) {
  const BoundaryCurve c = endCurve(pair, end);
  const Vec2& s = sideParameters(q, end.side);
  const DeformedD1 x = sideSurface(pair, end.side).d1(s, t);
  Vec2 ds = Vec2::Zero();
  if (!tangentCoordinates(x.X0, x.X1, q.tangent, ds)) return 1.0;
  return c.inward(c.parameterOf(s)).dot(ds) >= 0 ? 1.0 : -1.0;
}

}  // namespace

LocalScale localScale(const IntersectionPair& pair, const TransitionPoint& p, double dt) {
  // The contour 1/2 v^T H v = dt reaches sqrt(2 dt / |lambda|) along each eigenvector.
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(0.5 * (p.hessian + p.hessian.transpose()));
  LocalScale r;
  r.minRadius = 1e300;
  for (int k = 0; k < 2; ++k) {
    const double lambda = std::abs(eig.eigenvalues()(k));
    const double a = std::sqrt(2 * std::abs(dt) / std::max(lambda, 1e-300));
    const double len = metricLength(pair, p, a * eig.eigenvectors().col(k));
    r.radius = std::max(r.radius, len);
    r.minRadius = std::min(r.minRadius, len);
  }
  return r;
}

double timeOffsetForRadius(const IntersectionPair& pair, const TransitionPoint& p, double radius) {
  // radius scales with sqrt(dt): measure at dt = 1 and scale.
  const double r1 = localScale(pair, p, 1.0).radius;
  return (radius / r1) * (radius / r1);
}

Loop createLoop(const IntersectionPair& pair, const TransitionPoint& p, double t, const MarchOptions& march) {
  const double dt = t - p.t;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(0.5 * (p.hessian + p.hessian.transpose()));
  // The eigenvector whose eigenvalue has the sign of dt carries the contour at height dt.
  int k = eig.eigenvalues()(0) * dt > 0 ? 0 : 1;
  const double lambda = eig.eigenvalues()(k);
  if (!(lambda * dt > 0)) throw NotConverged("createLoop: no loop on this side of the transition point");
  const Vec2 v = std::sqrt(2 * dt / lambda) * eig.eigenvectors().col(k);
  Sample q = contourStart(pair, p, v, t);
  if (!pair.refine(q, t, march.tolerance, 20).converged)
    throw NotConverged("createLoop: the new loop's first sample does not refine onto the intersection");
  // Steps small against the loop (its radius is about |v| in parameters).
  MarchOptions local = march;
  const LocalScale sc = localScale(pair, p, dt);
  local.spacing.maxSpacing = std::min(march.spacing.maxSpacing, sc.minRadius / 3);
  local.spacing.minSpacing = std::min(march.spacing.minSpacing, local.spacing.maxSpacing / 10);
  // The new loop stays within a few radii of its contour round p: a march that went further
  // (its first sample refined onto another curve nearby) traced that curve, which would be
  // tracked twice (obj_revolved_sphere:37 of the harness: a create beside a long loop).
  const double reach = 4 * sc.radius + 10 * march.tolerance;
  auto nearP = [&](const Loop& l) {
    return std::all_of(l.samples.begin(), l.samples.end(),
                       [&](const Sample& x) { return (x.p - p.point).norm() <= reach; });
  };
  try {
    Loop loop = marchCurve(pair, t, q, local);
    if (loop.closed && nearP(loop)) return loop;
  } catch (const NotConverged&) {
  }
  // Too close to the transition for a march (its predictor along N x N^ is ill-conditioned
  // where the surfaces are nearly tangent all along the loop): the contour point by point.
  return quadricLoop(pair, p, t, march.tolerance);
}

Loop quadricLoop(const IntersectionPair& pair, const TransitionPoint& p, double t, double tolerance,
                 int samples) {
  // Written here: no library refines a contour of an osculating quadric onto an intersection.
  const double dt = t - p.t;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(0.5 * (p.hessian + p.hessian.transpose()));
  const Vec2 l = eig.eigenvalues();
  if (!(l(0) * dt > 0 && l(1) * dt > 0))
    throw NotConverged("quadricLoop: the transition's contour at this time is not an ellipse");
  const Vec2 a(std::sqrt(2 * dt / l(0)), std::sqrt(2 * dt / l(1)));
  // 3D images of the semi-axes.
  const Vec3 w0 = tangentImage(pair, p, a(0) * eig.eigenvectors().col(0));
  const Vec3 w1 = tangentImage(pair, p, a(1) * eig.eigenvectors().col(1));
  const Vec3 n = w0.cross(w1).normalized();
  Loop loop;
  loop.closed = true;
  for (int k = 0; k < samples; ++k) {
    const double th = 2 * M_PI * k / samples;
    const Vec2 v = a(0) * std::cos(th) * eig.eigenvectors().col(0) + a(1) * std::sin(th) * eig.eigenvectors().col(1);
    const Vec3 w = tangentImage(pair, p, v);
    Sample q = contourStart(pair, p, v, t);
    // On the half-plane through the point that holds the normal and w: one crossing of the loop.
    const Vec3 across = n.cross(w).normalized();
    if (!pair.refineOnPlane(q, t, p.point, across, tolerance, 30).converged || !((q.p - p.point).dot(w) > 0) ||
        (q.p - p.point).norm() > 4 * w.norm() + 10 * tolerance)
      throw NotConverged("quadricLoop: a point of the new loop does not refine onto the intersection near it");
    if (q.tangent.dot(across) < 0) q.tangent = -q.tangent;  // along increasing angle
    loop.samples.push_back(q);
  }
  return loop;
}

bool removeLoopAround(std::vector<Loop>& loops, const Vec3& centre, double radius) {
  for (size_t i = 0; i < loops.size(); ++i) {
    const auto& q = loops[i].samples;
    const bool inside = std::all_of(q.begin(), q.end(), [&](const Sample& s) { return (s.p - centre).norm() <= radius; });
    if (inside && !q.empty()) {
      loops.erase(loops.begin() + static_cast<long>(i));
      return true;
    }
  }
  return false;
}


std::vector<Piece> cutAround(std::vector<Loop>& loops, const Vec3& centre, double radius) {
  return cutAround(loops, std::vector<Disk>{{centre, radius}});
}

std::vector<Piece> cutAround(std::vector<Loop>& loops, const std::vector<Disk>& disks) {
  auto within = [&](const Vec3& p) {
    return std::any_of(disks.begin(), disks.end(),
                       [&](const Disk& d) { return (p - d.centre).norm() <= d.radius; });
  };
  auto crossing = [&](const Vec3& a, const Vec3& b) {
    return std::any_of(disks.begin(), disks.end(),
                       [&](const Disk& d) { return segmentDistance(a, b, d.centre) <= d.radius; });
  };
  std::vector<Piece> pieces;
  std::vector<Loop> kept;
  for (size_t li = 0; li < loops.size(); ++li) {
    const Loop& l = loops[li];
    const size_t n = l.samples.size();
    const size_t gaps = l.closed ? n : n - 1;
    // A sample inside the disk is removed; a chord that crosses the disk breaks the curve there
    // (no refined samples are added near the point, where a refined midpoint could land on the
    // other branch).
    std::vector<bool> inside(n), breakAfter(n, false);
    bool any = false;
    for (size_t i = 0; i < n; ++i) any |= inside[i] = within(l.samples[i].p);
    for (size_t i = 0; i < gaps; ++i) {
      const bool crosses = crossing(l.samples[i].p, l.samples[(i + 1) % n].p);
      breakAfter[i] = crosses;
      any |= crosses;
    }
    if (!any) {
      kept.push_back(l);
      continue;
    }
    // For a closed loop start just after a break, so that its pieces come out whole.
    size_t start = 0;
    if (l.closed) {
      for (size_t k = 0; k < n; ++k) {
        const size_t prev = (k + n - 1) % n;
        if (!inside[k] && (inside[prev] || breakAfter[prev])) {
          start = k;
          break;
        }
      }
    }
    Loop cur;
    cur.closed = false;
    // A piece of an open segment keeps the segment's boundary end where it starts or ends at
    // one; every other end of a piece is a cut end.
    size_t first = 0, last = 0;
    auto flush = [&] {
      if (!cur.samples.empty()) {
        if (!l.closed && first == 0) cur.ends[0] = l.ends[0];
        if (!l.closed && last == n - 1) cur.ends[1] = l.ends[1];
        pieces.push_back({cur, static_cast<int>(li)});
      }
      cur.samples.clear();
      cur.ends[0] = cur.ends[1] = CurveEnd{};
    };
    for (size_t k = 0; k < n; ++k) {
      const size_t i = (start + k) % n;
      if (inside[i]) {
        flush();
        continue;
      }
      if (cur.samples.empty()) first = i;
      last = i;
      cur.samples.push_back(l.samples[i]);
      if (breakAfter[i]) flush();
    }
    flush();
  }
  loops.swap(kept);
  return pieces;
}

std::vector<Loop> reconnect(const IntersectionPair& pair, double t, std::vector<Piece> pieces,
                            const MarchOptions& march) {
  // Ends: node 2 i + e is piece i's first (e = 0) or last (e = 1) sample. A node is a boundary
  // end (the piece's own, or reached by marching out of a face) or is joined to a partner node
  // by a bridge of marched samples. March outwards from each unmatched cut end.
  const int np = static_cast<int>(pieces.size());
  struct Node {
    Sample sample;
    double outward = 1;  // sign of the tangent that points away from the piece
    int partner = -1;
    bool boundary = false;
    CurveEnd where;
    std::vector<Sample> bridge;  // from the node outwards (to the partner, or to the boundary)
  };
  std::vector<Node> nodes;
  for (const Piece& p : pieces) {
    const auto& q = p.curve.samples;
    for (int e = 0; e < 2; ++e) {
      Node n;
      n.sample = e == 0 ? q.front() : q.back();
      if (q.size() >= 2) {
        const Vec3 away = e == 0 ? q[0].p - q[1].p : q[q.size() - 1].p - q[q.size() - 2].p;
        n.outward = n.sample.tangent.dot(away) >= 0 ? 1.0 : -1.0;
      } else {
        // A piece of one sample has no direction of its own: its first end marches backwards
        // along the tangent, its last forwards; where its other end is a boundary end (a
        // segment cut down to its end on a face's edge), the cut end marches into the face.
        // (Marching it out of the face gave a segment of two samples at one point, and lost
        // the curve it should have joined.)
        n.outward = e == 0 ? -1.0 : 1.0;
        if (const CurveEnd& other = p.curve.ends[1 - e]; other.onBoundary() && !p.curve.ends[e].onBoundary())
          n.outward = intoFace(pair, t, other, n.sample);
      }
      n.boundary = p.curve.ends[e].onBoundary();
      n.where = p.curve.ends[e];
      nodes.push_back(n);
    }
  }
  for (size_t e = 0; e < nodes.size(); ++e) {
    if (nodes[e].partner >= 0 || nodes[e].boundary) continue;
    std::vector<Sample> targets;
    std::vector<size_t> index;
    for (size_t f = 0; f < nodes.size(); ++f) {
      if (f != e && nodes[f].partner < 0 && !nodes[f].boundary) {
        targets.push_back(nodes[f].sample);
        index.push_back(f);
      }
    }
    std::vector<Sample> path;
    CurveEnd exit;
    const int hit =
        marchToTargets(pair, t, nodes[e].sample, nodes[e].outward, targets, march, path, &exit);
    if (hit < 0) {
      if (!exit.onBoundary()) throw NotConverged("reconnect: a cut end leads to no other end");
      nodes[e].boundary = true;
      nodes[e].where = exit;
      nodes[e].bridge = path;
      continue;
    }
    const size_t f = index[hit];
    nodes[e].partner = static_cast<int>(f);
    nodes[f].partner = static_cast<int>(e);
    nodes[e].bridge = path;
    nodes[f].bridge.assign(path.rbegin(), path.rend());
  }
  // Walk: along a piece from one end to its other end, across the bridge to the partner end,
  // along that piece, ... until a boundary (an open segment) or back at the start (a loop).
  std::vector<bool> used(np, false);
  std::vector<Loop> loops;
  auto walk = [&](int piece, int entry, Loop& loop) {
    while (!used[piece]) {
      used[piece] = true;
      const auto& q = pieces[piece].curve.samples;
      if (entry == 0)
        loop.samples.insert(loop.samples.end(), q.begin(), q.end());
      else
        loop.samples.insert(loop.samples.end(), q.rbegin(), q.rend());
      const Node& out = nodes[2 * piece + (1 - entry)];
      loop.samples.insert(loop.samples.end(), out.bridge.begin(), out.bridge.end());
      if (out.boundary) {
        loop.ends[1] = out.where;
        return;
      }
      piece = out.partner / 2;
      entry = out.partner % 2;
    }
  };
  // Open segments first: from every boundary node of an unused piece.
  for (size_t n = 0; n < nodes.size(); ++n) {
    const int piece = static_cast<int>(n / 2);
    if (used[piece] || !nodes[n].boundary) continue;
    Loop loop;
    loop.closed = false;
    loop.ends[0] = nodes[n].where;
    loop.samples.assign(nodes[n].bridge.rbegin(), nodes[n].bridge.rend());
    walk(piece, static_cast<int>(n % 2), loop);
    loops.push_back(std::move(loop));
  }
  for (int start = 0; start < np; ++start) {
    if (used[start]) continue;
    Loop loop;
    loop.closed = true;
    walk(start, 0, loop);
    loops.push_back(std::move(loop));
  }
  return loops;
}

}  // namespace tracer
