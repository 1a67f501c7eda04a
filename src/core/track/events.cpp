#include "tracer/track/events.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "tracer/core/error.h"
#include "tracer/core/segment_distance.h"

namespace tracer {
namespace {

// 3D length of a parameter offset ds on A at p (first fundamental form).
double metricLength(const IntersectionPair& pair, const TransitionPoint& p, const Vec2& ds) {
  const DeformedD1 x = pair.a().d1(p.s, p.t);
  return (x.X0 * ds.x() + x.X1 * ds.y()).norm();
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
  Sample q;
  q.s = pair.a().base().wrap(p.s + v);  // Algorithm 3: ds = v, ds^ = sigma v
  q.sh = pair.b().base().wrap(p.sh + p.sigma * v);
  if (!pair.refine(q, t, march.tolerance, 20).converged)
    throw NotConverged("createLoop: the new loop's first sample does not refine onto the intersection");
  // Steps small against the loop (its radius is about |v| in parameters).
  MarchOptions local = march;
  const LocalScale sc = localScale(pair, p, dt);
  local.spacing.maxSpacing = std::min(march.spacing.maxSpacing, sc.minRadius / 3);
  local.spacing.minSpacing = std::min(march.spacing.minSpacing, local.spacing.maxSpacing / 10);
  Loop loop = marchCurve(pair, t, q, local);
  if (!loop.closed) throw NotConverged("createLoop: the new curve is not closed");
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
    for (size_t i = 0; i < n; ++i) any |= inside[i] = (l.samples[i].p - centre).norm() <= radius;
    for (size_t i = 0; i < gaps; ++i) {
      const bool crosses = segmentDistance(l.samples[i].p, l.samples[(i + 1) % n].p, centre) <= radius;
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
    auto flush = [&] {
      if (!cur.samples.empty()) pieces.push_back({cur, static_cast<int>(li)});
      cur.samples.clear();
    };
    for (size_t k = 0; k < n; ++k) {
      const size_t i = (start + k) % n;
      if (inside[i]) {
        flush();
        continue;
      }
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
  // Ends: (piece, 0 = first sample, 1 = last sample). March outwards from each unmatched end.
  const int np = static_cast<int>(pieces.size());
  std::vector<Sample> ends;
  std::vector<double> outward;  // sign of the tangent that points away from the piece
  for (const Piece& p : pieces) {
    const auto& q = p.curve.samples;
    for (int e = 0; e < 2; ++e) {
      const Sample& s = e == 0 ? q.front() : q.back();
      Vec3 away = q.size() >= 2 ? (e == 0 ? q[0].p - q[1].p : q[q.size() - 1].p - q[q.size() - 2].p) : s.tangent;
      ends.push_back(s);
      outward.push_back(s.tangent.dot(away) >= 0 ? 1.0 : -1.0);
    }
  }
  std::vector<int> partner(ends.size(), -1);
  std::vector<std::vector<Sample>> bridge(ends.size());
  for (size_t e = 0; e < ends.size(); ++e) {
    if (partner[e] >= 0) continue;
    std::vector<Sample> targets;
    std::vector<size_t> index;
    for (size_t f = 0; f < ends.size(); ++f) {
      if (f != e && partner[f] < 0) {
        targets.push_back(ends[f]);
        index.push_back(f);
      }
    }
    std::vector<Sample> path;
    const int hit = marchToTargets(pair, t, ends[e], outward[e], targets, march, path);
    if (hit < 0) throw NotConverged("reconnect: a cut end leads to no other end");
    const size_t f = index[hit];
    partner[e] = static_cast<int>(f);
    partner[f] = static_cast<int>(e);
    bridge[e] = path;
    bridge[f].assign(path.rbegin(), path.rend());
  }
  // Walk: along a piece from one end to its other end, across the bridge to the partner end,
  // along that piece, ... until back at the start.
  std::vector<bool> used(np, false);
  std::vector<Loop> loops;
  for (int start = 0; start < np; ++start) {
    if (used[start]) continue;
    Loop loop;
    loop.closed = true;
    int piece = start, entry = 0;  // enter the piece at its first sample
    while (!used[piece]) {
      used[piece] = true;
      const auto& q = pieces[piece].curve.samples;
      if (entry == 0)
        loop.samples.insert(loop.samples.end(), q.begin(), q.end());
      else
        loop.samples.insert(loop.samples.end(), q.rbegin(), q.rend());
      const int exitEnd = 2 * piece + (1 - entry);
      const auto& b = bridge[exitEnd];
      loop.samples.insert(loop.samples.end(), b.begin(), b.end());
      const int next = partner[exitEnd];
      piece = next / 2;
      entry = next % 2;
    }
    loops.push_back(std::move(loop));
  }
  return loops;
}

}  // namespace tracer
