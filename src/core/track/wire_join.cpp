#include "tracer/track/wire_join.h"

#include <algorithm>
#include <map>
#include <tuple>

namespace tracer {
namespace {

struct End {
  int piece = -1;   // index into the open pieces
  int which = 0;    // 0: the segment's first sample, 1: its last
  int side = -1;    // whose boundary (0: A, 1: B)
  int face = -1;    // the face of that side
  int other = -1;   // the pair's face of the other side
  Vec3 point = Vec3::Zero();
  double time = 0;
  double speed = 0;       // |U| of both faces there: a bound of its motion per unit time
  std::vector<int> edges;  // edges of `face` through its rest point
};

}  // namespace

std::vector<Wire> joinWires(const std::vector<PairCurves>& pairs, const ShapeSide& a, const ShapeSide& b,
                            double distance, JoinReport* report, double eventSlack) {
  JoinReport local;
  JoinReport& rep = report ? *report : local;
  std::vector<Wire> wires;
  std::vector<WirePiece> open;
  std::vector<End> ends;
  const ShapeSide* sides[2] = {&a, &b};
  for (int p = 0; p < static_cast<int>(pairs.size()); ++p) {
    const PairCurves& pc = pairs[p];
    if (!pc.loops) continue;
    for (int l = 0; l < static_cast<int>(pc.loops->size()); ++l) {
      const Loop& loop = (*pc.loops)[l];
      if (loop.samples.empty()) continue;
      if (loop.closed) {
        wires.push_back({{{p, l, false}}, true});
        continue;
      }
      const int piece = static_cast<int>(open.size());
      open.push_back({p, l, false});
      for (int w = 0; w < 2; ++w) {
        End e;
        e.piece = piece;
        e.which = w;
        e.side = loop.ends[w].side;
        const Sample& q = w == 0 ? loop.samples.front() : loop.samples.back();
        e.point = q.p;
        e.time = pc.sampleTime;
        if (e.side == 0 || e.side == 1) {
          e.face = e.side == 0 ? pc.faceA : pc.faceB;
          e.other = e.side == 0 ? pc.faceB : pc.faceA;
          const DeformingSurface& own = *sides[e.side]->surface(e.face);
          const DeformingSurface& oth = *sides[1 - e.side]->surface(e.other);
          const Vec2& s = e.side == 0 ? q.s : q.sh;
          const Vec2& so = e.side == 0 ? q.sh : q.s;
          e.speed = own.d1(s, pc.sampleTime).U.norm() + oth.d1(so, pc.sampleTime).U.norm();  // |X_t|
          e.edges = sides[e.side]->edgesAt(e.face, own.base().point(s), distance);
        }
        ends.push_back(std::move(e));
      }
    }
  }

  // Candidate joins: ends of the same side, on faces sharing an edge both lie on, in pairs with
  // the same face of the other side, close enough at the frame's time.
  std::map<std::pair<int, int>, std::vector<int>> bySideOther;
  for (int k = 0; k < static_cast<int>(ends.size()); ++k)
    if (ends[k].face >= 0) bySideOther[{ends[k].side, ends[k].other}].push_back(k);
  std::vector<std::tuple<double, int, int>> candidates;
  for (const auto& [key, group] : bySideOther) {
    const ShapeSide& side = *sides[key.first];
    for (size_t x = 0; x < group.size(); ++x)
      for (size_t y = x + 1; y < group.size(); ++y) {
        const End &e1 = ends[group[x]], &e2 = ends[group[y]];
        if (e1.face == e2.face) continue;
        bool shared = false;
        for (int k : e1.edges) {
          const std::vector<int>& f = side.edges()[k].faces;
          if (std::find(e2.edges.begin(), e2.edges.end(), k) != e2.edges.end() &&
              std::find(f.begin(), f.end(), e1.face) != f.end() && std::find(f.begin(), f.end(), e2.face) != f.end())
            shared = true;
        }
        if (!shared) continue;
        const double d = (e1.point - e2.point).norm();
        const double dt = std::abs(e1.time - e2.time);
        const double slack = dt > 0 ? std::max(dt * 2 * std::max(e1.speed, e2.speed), eventSlack) : 0;
        if (d <= distance + slack) candidates.emplace_back(d, group[x], group[y]);
      }
  }
  std::sort(candidates.begin(), candidates.end());
  std::vector<int> partner(ends.size(), -1);
  for (const auto& [d, x, y] : candidates) {
    if (partner[x] >= 0 || partner[y] >= 0) continue;
    partner[x] = y;
    partner[y] = x;
    ++rep.joins;
  }
  for (int k = 0; k < static_cast<int>(ends.size()); ++k) {
    if (partner[k] >= 0 || ends[k].face < 0) continue;
    for (int e : ends[k].edges)
      if (sides[ends[k].side]->edges()[e].faces.size() > 1) {
        ++rep.unjoined;
        break;
      }
  }

  // Chains: end 2 k is piece k's first sample, 2 k + 1 its last.
  std::vector<bool> used(open.size(), false);
  for (int k = 0; k < static_cast<int>(open.size()); ++k) {
    if (used[k]) continue;
    // Walk back from k's first end to the chain's start (or round a cycle back to k).
    int start = 2 * k;  // the end the chain enters its first piece by
    bool cycle = false;
    for (int e = 2 * k, steps = 0; steps <= static_cast<int>(open.size()); ++steps) {
      const int q = partner[e];
      if (q < 0) break;
      if (q / 2 == k) {
        cycle = true;
        break;
      }
      start = q ^ 1;  // piece q / 2 is entered by its other end
      e = start;
    }
    if (cycle) start = 2 * k;
    Wire w;
    for (int e = start;;) {
      const int piece = e / 2;
      if (used[piece]) break;
      used[piece] = true;
      w.pieces.push_back({open[piece].pair, open[piece].loop, e % 2 == 1});
      const int q = partner[e ^ 1];
      if (q < 0) break;
      if (q == start) {
        w.closed = true;
        break;
      }
      e = q;
    }
    wires.push_back(std::move(w));
  }
  return wires;
}

std::vector<Sample> wireSamples(const std::vector<PairCurves>& pairs, const Wire& wire) {
  std::vector<Sample> out;
  for (const WirePiece& piece : wire.pieces) {
    const std::vector<Sample>& s = (*pairs[piece.pair].loops)[piece.loop].samples;
    const size_t first = out.empty() ? 0 : 1;  // a join's point is the previous piece's last
    for (size_t i = first; i < s.size(); ++i) out.push_back(piece.reversed ? s[s.size() - 1 - i] : s[i]);
  }
  // A closed wire of pieces ends where it began.
  if (wire.closed && wire.pieces.size() > 1 && !out.empty()) out.pop_back();
  return out;
}

}  // namespace tracer
