#include "tracer/track/loop.h"

#include "tracer/geometry/deforming_surface.h"

#include <algorithm>
#include <cmath>

namespace tracer {

double Loop::polygonLength() const {
  double length = 0;
  const size_t n = samples.size();
  for (size_t i = 0; i + 1 < n; ++i) length += (samples[i + 1].p - samples[i].p).norm();
  if (closed && n > 1) length += (samples.front().p - samples.back().p).norm();
  return length;
}

double turningAngle(const Vec3& a, const Vec3& b) {
  // atan2 of |a x b| and a.b is accurate for small angles, unlike acos.
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

bool acrossCrease(const IntersectionPair& pair, const Sample& a, const Sample& b) {
  return pair.a().base().crossesCrease(a.s, b.s) || pair.b().base().crossesCrease(a.sh, b.sh);
}

namespace {

// True if the gap a-b ends within `reach` (3D) of a pole or an apex of either face at time t:
// a row of the parametrisation collapsed to one point, where the samples' tangents, made from
// the faces' parametric derivatives, turn. (A curve through a sphere's pole keeps its sample
// at the pole, which the curve fit needs.)
bool nearPoleOrApex(const IntersectionPair& pair, double t, const Sample& a, const Sample& b, double reach) {
  for (int face = 0; face < 2; ++face) {
    const DeformingSurface& d = face == 0 ? pair.a() : pair.b();
    const Surface& base = d.base();
    const Vec2& sa = face == 0 ? a.s : a.sh;
    for (int dir = 0; dir < 2; ++dir)
      for (int end = 0; end < 2; ++end) {
        if (!base.apex(dir, end) && !base.pole(dir, end)) continue;
        Vec2 at = sa;
        at[dir] = end == 0 ? base.box().lower(dir) : base.box().upper(dir);
        const Vec3 point = d.point(at, t);
        if ((a.p - point).norm() <= reach || (b.p - point).norm() <= reach) return true;
      }
  }
  return false;
}

bool needsInsertion(const IntersectionPair& pair, double t, const Sample& a, const Sample& b,
                    const SpacingOptions& o, double cosTurning, double kink, double floor) {
  const double gap = (b.p - a.p).norm();
  if (gap > o.maxSpacing) return true;
  if (turnsAtMost(a.tangent, b.tangent, cosTurning)) return false;
  // A gap below the floor (a kink's length) is not refined for turning. Where a face has no
  // normal (a cuspidal edge, a line where a partial derivative vanishes) the tangent is noise
  // there, and samples differing only in their parameters would be inserted at one 3D point
  // until the passes run out; a tiny loop next to such a line would be given thousands. Only
  // next to a pole or a cone's apex is a gap refined further: the curve fit needs the sample
  // found there (it cuts the loop at an apex).
  if (gap <= floor && !nearPoleOrApex(pair, t, a, b, 1e3 * floor)) return false;
  // A kink (a gap this short across a crease) may turn by any angle; a corner elsewhere (a cone's
  // apex) is refined, so that the curve fit finds it.
  return gap > kink || !acrossCrease(pair, a, b);
}

// The refined midpoint of a and b, or false if refinement fails or lands off the arc a-b.
bool midpoint(const IntersectionPair& pair, double t, double tolerance, const Sample& a,
              const Sample& b, Sample& m) {
  m = pair.between(a, b, 0.5, t);
  // Constrain to the bisecting plane of the chord so the new sample lands between a and b.
  const Vec3 c = 0.5 * (a.p + b.p), n = b.p - a.p;
  if (n.norm() == 0) return false;
  if (!pair.refineOnPlane(m, t, c, n, tolerance, 12).converged) return false;
  const double gap = n.norm();
  return (m.p - a.p).norm() < gap && (m.p - b.p).norm() < gap;
}

}  // namespace

bool resampleLoop(const IntersectionPair& pair, double t, const SpacingOptions& o, double tolerance,
                  Loop& loop, ResampleStats* stats) {
  auto& q = loop.samples;
  const double kink = kKinkGap * pair.size();
  // Gaps below the floor are not refined for turning (see needsInsertion): a kink's length, or
  // two tolerances where that is longer.
  const double floor = std::max(kink, 2 * tolerance);
  const double cosTurning = std::cos(o.maxTurning);
  // Insertion: repeat until no gap violates a bound (each pass halves offending gaps). A pass
  // collects its midpoints first and rebuilds the loop only if there are any.
  std::vector<std::pair<size_t, Sample>> inserts;  // (gap, midpoint)
  for (int pass = 0; pass < 30; ++pass) {
    inserts.clear();
    const size_t n = q.size();
    const size_t gaps = loop.closed ? n : (n == 0 ? 0 : n - 1);
    for (size_t i = 0; i < gaps; ++i) {
      const Sample& a = q[i];
      const Sample& b = q[(i + 1) % n];
      if (!needsInsertion(pair, t, a, b, o, cosTurning, kink, floor)) continue;
      Sample m;
      if (!midpoint(pair, t, tolerance, a, b, m)) {
        // Across a crease (a kink of the curve) Newton on the bisecting plane can cycle between
        // the two branches: a short gap there is left as it is.
        if ((b.p - a.p).norm() <= o.maxSpacing && acrossCrease(pair, a, b))
          continue;
        return false;
      }
      inserts.emplace_back(i, m);
    }
    if (inserts.empty()) break;
    if (stats) stats->inserted += static_cast<int>(inserts.size());
    std::vector<Sample> out;
    out.reserve(n + inserts.size());
    size_t next = 0;
    for (size_t i = 0; i < n; ++i) {
      out.push_back(q[i]);
      if (next < inserts.size() && inserts[next].first == i) out.push_back(inserts[next++].second);
    }
    q.swap(out);
  }
  // Closed loops keep a minimal number of samples: split the longest gaps.
  while (loop.closed && q.size() >= 2 && static_cast<int>(q.size()) < o.minSamples) {
    size_t longest = 0;
    for (size_t i = 0; i < q.size(); ++i) {
      if ((q[(i + 1) % q.size()].p - q[i].p).norm() > (q[(longest + 1) % q.size()].p - q[longest].p).norm())
        longest = i;
    }
    Sample m;
    if (!midpoint(pair, t, tolerance, q[longest], q[(longest + 1) % q.size()], m)) return false;
    q.insert(q.begin() + static_cast<long>(longest) + 1, m);
    if (stats) ++stats->inserted;
  }
  // Deletion: drop a sample whose neighbours are close and whose removal keeps the bounds. One
  // pass, compacting in place: the previous neighbour of a sample is the last one kept, the
  // next one the following input sample (around a closed loop: the last input sample before
  // anything is kept, the first kept one after the last).
  const size_t n = q.size();
  const double cosDeletion = std::cos(0.75 * o.maxTurning);
  size_t kept = 0;
  for (size_t i = 0; i < n; ++i) {
    const size_t remaining = kept + (n - i);
    const bool interior = loop.closed || (i > 0 && i + 1 < n);
    bool drop = false;
    if (remaining > static_cast<size_t>(o.minSamples) && interior) {
      const Sample& prev = kept == 0 ? q[n - 1] : q[kept - 1];
      const Sample& next = i + 1 < n ? q[i + 1] : q[0];
      const bool crowded = std::min((q[i].p - prev.p).norm(), (next.p - q[i].p).norm()) < o.minSpacing;
      // Keep a margin below the bounds so that deletion and insertion do not alternate. Where
      // the neighbours are within two kink gaps of each other across a crease, the sample is
      // one of a pile at a kink (samples drift into a crease from both sides and cross it to
      // and fro): any turning goes. Neighbours within the floor are one point (where a face has
      // no normal, see needsInsertion). Not at other corners: a curve through a cone's apex
      // or a sphere's pole keeps its sample there.
      const double span = (next.p - prev.p).norm();
      drop = crowded && span <= 0.75 * o.maxSpacing &&
             ((span <= floor && !nearPoleOrApex(pair, t, prev, next, 1e3 * floor)) ||
              (span <= 2 * kink && acrossCrease(pair, prev, next)) ||
              turnsAtMost(prev.tangent, next.tangent, cosDeletion));
    }
    if (drop) {
      if (stats) ++stats->deleted;
    } else {
      if (kept != i) q[kept] = q[i];
      ++kept;
    }
  }
  q.resize(kept);
  return true;
}

}  // namespace tracer
