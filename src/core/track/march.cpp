#include "tracer/track/march.h"

#include <algorithm>
#include <sstream>

#include "tracer/core/error.h"
#include "tracer/core/tangent_coordinates.h"
#include "tracer/track/boundary_end.h"

namespace tracer {
namespace {

// One predictor-corrector step of length h along direction T from q.
bool step(const IntersectionPair& pair, double t, const Sample& q, const Vec3& T, double h,
          double tolerance, Sample& next) {
  const DeformedD1 x = pair.a().d1(q.s, t), y = pair.b().d1(q.sh, t);
  Vec2 ds, dsh;
  if (!tangentCoordinates(x.X0, x.X1, h * T, ds) || !tangentCoordinates(y.X0, y.X1, h * T, dsh))
    return false;
  next.s = q.s + ds;
  next.sh = q.sh + dsh;
  const Vec3 c = q.p + h * T;
  return pair.refineOnPlane(next, t, c, T, tolerance, 10).converged;
}

bool inside(const IntersectionPair& pair, const Sample& q) {
  return pair.a().base().contains(q.s) && pair.b().base().contains(q.sh);
}

}  // namespace

int marchToTargets(const IntersectionPair& pair, double t, const Sample& start, double sign,
                   const std::vector<Sample>& targets, const MarchOptions& o,
                   std::vector<Sample>& out, CurveEnd* exit) {
  const SpacingOptions& sp = o.spacing;
  const double hMin = 1e-9 * pair.size();
  Sample cur = start;
  double h = 0.5 * sp.maxSpacing;
  for (int steps = 0; steps < o.maxSteps; ++steps) {
    const Vec3 T = sign * cur.tangent;
    // Arrived when a target lies just ahead, on a curve running the same way.
    for (size_t k = 0; k < targets.size(); ++k) {
      const Vec3 to = targets[k].p - cur.p;
      const bool isStart = (targets[k].p - start.p).norm() == 0;
      if (out.size() >= (isStart ? 2u : 0u) && to.norm() <= std::max(h, 1.2 * sp.minSpacing) &&
          to.dot(T) > 0 && std::abs(T.dot(targets[k].tangent)) >= std::cos(2 * sp.maxTurning))
        return static_cast<int>(k);
    }

    Sample next;
    bool ok = step(pair, t, cur, T, h, o.tolerance, next);
    if (ok) {
      const double gap = (next.p - cur.p).norm();
      // A turn larger than the bound is a kink where it persists as the step shrinks to a
      // sliver: the curve crosses a crease of a face (a C0 knot line), and goes on past it.
      const bool kink = h <= kKinkGap * pair.size();
      ok = gap > 0.3 * h && gap < 2 * h && (next.p - cur.p).dot(T) > 0 &&
           (kink || turningAngle(cur.tangent, next.tangent) <= sp.maxTurning);
    }
    if (!ok) {
      h *= 0.5;
      if (h < hMin) {
        std::ostringstream msg;
        msg << "march: the intersection curve cannot be followed near (" << cur.p.x() << ", "
            << cur.p.y() << ", " << cur.p.z() << ") at t=" << t
            << " (tangent planes nearly coincide?)";
        throw NotConverged(msg.str());
      }
      continue;
    }
    if (!inside(pair, next)) {
      // The exact end point on the boundary curve the step crosses.
      Sample end;
      CurveEnd where;
      if (!exitPoint(pair, t, cur, next, o.tolerance, end, where)) {
        std::ostringstream msg;
        msg << "march: the end point where the curve leaves the face near (" << cur.p.x() << ", "
            << cur.p.y() << ", " << cur.p.z() << ") at t=" << t
            << " cannot be solved on the boundary";
        throw NotConverged(msg.str());
      }
      // A last sample closer to the end than a tiny gap is dropped (the end replaces it).
      if (!out.empty() && (out.back().p - end.p).norm() < 1e-3 * sp.minSpacing) out.pop_back();
      out.push_back(end);
      if (exit) *exit = where;
      return -1;
    }
    out.push_back(next);
    cur = next;
    h = std::min(1.5 * h, sp.maxSpacing);
  }
  throw NotConverged("march: the curve did not close within " + std::to_string(o.maxSteps) + " steps");
}

Loop marchCurve(const IntersectionPair& pair, double t, const Sample& start, const MarchOptions& o) {
  Loop loop;
  std::vector<Sample> forward;
  CurveEnd forwardEnd;
  if (marchToTargets(pair, t, start, +1, {start}, o, forward, &forwardEnd) == 0) {
    loop.closed = true;
    loop.samples.push_back(start);
    loop.samples.insert(loop.samples.end(), forward.begin(), forward.end());
    return loop;
  }
  std::vector<Sample> backward;
  marchToTargets(pair, t, start, -1, {}, o, backward, &loop.ends[0]);
  loop.closed = false;
  // A start on the boundary itself (a seed from a boundary curve) gives an end point within a
  // rounding gap of it: keep only the end.
  const double tiny = 1e-3 * o.spacing.minSpacing;
  loop.samples.assign(backward.rbegin(), backward.rend());
  const bool startIsEnd = (!backward.empty() && (backward.back().p - start.p).norm() < tiny) ||
                          (!forward.empty() && (forward.back().p - start.p).norm() < tiny);
  if (!startIsEnd) loop.samples.push_back(start);
  loop.samples.insert(loop.samples.end(), forward.begin(), forward.end());
  loop.ends[1] = forwardEnd;
  return loop;
}

}  // namespace tracer
