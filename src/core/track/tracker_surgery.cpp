// Tracker, event surgery: applying an interior transition (a loop born from the osculating
// quadric, a loop removed, two arcs cut out at a saddle and re-joined across it) or a group of
// boundary points (cut, evolve across, re-join, march segments born at the boundary).
// Scheduling is in tracker.cpp, evolution in tracker_evolution.cpp.
#include <algorithm>
#include <cmath>
#include <sstream>

#include "tracer/core/error.h"
#include "tracer/core/timer.h"
#include "tracer/core/segment_distance.h"
#include "tracer/core/tangent_coordinates.h"
#include "tracer/track/boundary_end.h"
#include "tracer/track/degenerate.h"
#include "tracer/track/events.h"
#include "tracer/track/tracker.h"

namespace tracer {
namespace {

// An event record without its kind.
Event eventAt(double t, const Vec3& point, const Vec2& s, const Vec2& sh, double offset) {
  Event e;
  e.time = t;
  e.point = point;
  e.uvA = s;
  e.uvB = sh;
  e.offset = offset;
  return e;
}

}  // namespace

Event Tracker::applyEvent(const TransitionPoint& p, double offset, std::vector<Loop>& loops, double& t,
                          double& h, TrackStats& st) const {
  const double dir = t1_ > t0_ ? 1 : -1;
  const double after = p.t + dir * offset;
  const double tol = 0.1 * options_.tolerance;
  MarchOptions march;
  march.spacing = options_.spacing;
  march.tolerance = tol;
  Event e = eventAt(p.t, p.point, p.s, p.sh, offset);
  if (p.type == TransitionType::Degenerate) {
    // No local surgery is known to be right here: the curves are seeded afresh just after the
    // point (the topology after it is then the static intersection's, marched whole).
    e.kind = "degenerate";
    e.curvesBefore = static_cast<int>(loops.size());
    {
      const ScopedSeconds timer(st.seedSeconds);
      SeedReport rep;
      loops = seedLoops(*pair_, after, march, options_.seed, &rep);
      st.snapshotFallbacks += rep.looseSnapshots;
    }
    for (Loop& l : seedNearDegenerate(*pair_, p, after, loops, march)) loops.push_back(std::move(l));
    t = after;
    e.curvesAfter = static_cast<int>(loops.size());
    e.branches = p.branches;
    e.dimension = p.dimension;
    e.extentLo = p.dimension > 0 ? p.extentLo : p.point;
    e.extentHi = p.dimension > 0 ? p.extentHi : p.point;
    e.detail = degenerateDetail(p, e.curvesBefore, e.curvesAfter);
    return e;
  }
  const LocalScale scale = localScale(*pair_, p, offset);
  auto fail = [&](const std::string& what) {
    std::ostringstream msg;
    msg << "Tracker: the " << toString(p.type) << " transition at t=" << p.t << " near (" << p.point.x()
        << ", " << p.point.y() << ", " << p.point.z() << "): " << what;
    throw NotConverged(msg.str());
  };
  const bool extremum = p.type == TransitionType::Minimum || p.type == TransitionType::Maximum;
  // A minimum creates a loop when time runs forward, a maximum when it runs backward.
  const bool creates = (p.type == TransitionType::Minimum) == (dir > 0);
  if (extremum && creates) {
    evolve(loops, t, after, h, st, p.t);
    try {
      Loop born = createLoop(*pair_, p, after, march);
      if (!resampleLoop(*pair_, after, options_.spacing, tol, born)) fail("the new loop cannot be resampled");
      loops.push_back(std::move(born));
    } catch (const NotConverged& ex) {
      fail(ex.what());
    }
    e.kind = "create";
    return e;
  }
  if (extremum) {
    if (!removeLoopAround(loops, p.point, 3 * scale.radius)) fail("no loop shrinks into the point");
    evolve(loops, t, after, h, st, p.t);
    e.kind = "annihilate";
    return e;
  }
  // Saddle: cut both arcs out of a disk around the point, evolve the rest across the event, and
  // join the cut ends through the disk along the exact curves.
  const double cut = 2.5 * scale.radius;
  std::vector<Piece> pieces = cutAround(loops, p.point, cut);
  int origins = 0;
  {
    std::vector<int> seen;
    for (const Piece& q : pieces)
      if (std::find(seen.begin(), seen.end(), q.origin) == seen.end()) seen.push_back(q.origin);
    origins = static_cast<int>(seen.size());
  }
  if (pieces.empty()) fail("no loop passes near the point");
  // Two arcs pass through the disk: four cut ends (a cut loop gives one piece per arc, a cut
  // segment one more, which keeps the segment's boundary ends).
  int cutEnds = 0;
  for (const Piece& q : pieces)
    for (const CurveEnd& end : q.curve.ends) cutEnds += end.onBoundary() ? 0 : 1;
  if (cutEnds > 4) fail("more than two arcs pass near the point");
  if (cutEnds < 4) fail("fewer than two arcs pass near the point");
  std::vector<Loop> open;
  for (const Piece& q : pieces) open.push_back(q.curve);
  const size_t kept = loops.size();
  loops.insert(loops.end(), open.begin(), open.end());
  evolve(loops, t, after, h, st, p.t);
  for (size_t k = 0; k < pieces.size(); ++k) pieces[k].curve = loops[kept + k];
  loops.resize(kept);
  MarchOptions local = march;
  local.spacing.maxSpacing = std::min(march.spacing.maxSpacing, scale.minRadius / 3);
  local.spacing.minSpacing = std::min(march.spacing.minSpacing, local.spacing.maxSpacing / 10);
  std::vector<Loop> joined;
  try {
    joined = reconnect(*pair_, after, pieces, local);
  } catch (const NotConverged& ex) {
    fail(ex.what());
  }
  for (Loop& l : joined) {
    if (!resampleLoop(*pair_, after, options_.spacing, tol, l)) fail("a reconnected loop cannot be resampled");
    loops.push_back(std::move(l));
  }
  const int now = static_cast<int>(joined.size());
  e.kind = now > origins ? "split" : now < origins ? "merge" : "switch";
  return e;
}

std::vector<Event> Tracker::applyBoundaryEvents(const std::vector<const BoundaryPoint*>& group,
                                                double offset, std::vector<Loop>& loops, double& t,
                                                double& h, TrackStats& st) const {
  const double dir = t1_ > t0_ ? 1 : -1;
  const double after = group.back()->t + dir * offset;
  const double tol = 0.1 * options_.tolerance;
  auto fail = [&](const BoundaryPoint& p, const std::string& what) {
    std::ostringstream msg;
    msg << "Tracker: the boundary "
        << (p.kind == BoundaryPointKind::Corner     ? "corner"
            : p.kind == BoundaryPointKind::Crossing ? "crossing"
                                                    : "tangency")
        << " point on " << (p.side == 0 ? "A" : "B") << "'s " << p.name << " at t=" << p.t
        << " near (" << p.point.x() << ", " << p.point.y() << ", " << p.point.z() << "): " << what;
    throw NotConverged(msg.str());
  };
  // Per point: the curves near it at +-offset lie within `reach`: the new or vanishing ends
  // along the boundary, and (at a tangency) the arc's depth into the domain.
  std::vector<Disk> disks;
  double smallest = 1e300;
  for (const BoundaryPoint* p : group) {
    const double reach = boundaryReach(*p, offset);
    disks.push_back({p->point, 2.5 * reach});
    smallest = std::min(smallest, reach);
  }
  // Cut every curve around the points, evolve the rest across, re-join the cut ends.
  std::vector<bool> wasClosed;
  std::vector<std::vector<bool>> touches(group.size());  // [point][loop]: the loop enters its disk
  for (const Loop& l : loops) {
    wasClosed.push_back(l.closed);
    for (size_t k = 0; k < group.size(); ++k) {
      bool in = false;
      const size_t n = l.samples.size(), gaps = l.closed ? n : n - 1;
      for (size_t i = 0; i < gaps && !in; ++i)
        in = segmentDistance(l.samples[i].p, l.samples[(i + 1) % n].p, disks[k].centre) <=
             disks[k].radius;
      touches[k].push_back(
          in || (n == 1 && (l.samples[0].p - disks[k].centre).norm() <= disks[k].radius));
    }
  }
  std::vector<Piece> pieces = cutAround(loops, disks);
  // The origins of the pieces cut at each point (for the kind of a split or merge).
  std::vector<std::vector<int>> originsNear(group.size());
  for (size_t k = 0; k < group.size(); ++k) {
    for (const Piece& q : pieces) {
      auto& o = originsNear[k];
      if (std::find(o.begin(), o.end(), q.origin) == o.end() && touches[k][q.origin])
        o.push_back(q.origin);
    }
  }
  const size_t kept = loops.size();
  for (const Piece& q : pieces) loops.push_back(q.curve);
  evolve(loops, t, after, h, st, group.front()->t, group.back()->t);
  for (size_t k = 0; k < pieces.size(); ++k) pieces[k].curve = loops[kept + k];
  loops.resize(kept);
  MarchOptions local;
  local.spacing = options_.spacing;
  local.tolerance = tol;
  local.spacing.maxSpacing = std::min(options_.spacing.maxSpacing, smallest / 3);
  local.spacing.minSpacing = std::min(options_.spacing.minSpacing, local.spacing.maxSpacing / 10);
  std::vector<Loop> joined;
  try {
    joined = reconnect(*pair_, after, pieces, local);
  } catch (const NotConverged& ex) {
    fail(*group.front(), ex.what());
  }
  std::vector<Event> events;
  for (size_t k = 0; k < group.size(); ++k) {
    const BoundaryPoint& p = *group[k];
    Event e = eventAt(p.t, p.point, p.s, p.sh, offset);
    e.side = p.kind == BoundaryPointKind::Crossing ? 2 : p.side;
    e.boundary = p.name;
    const int endsAfter = endsNear(p, after - p.t);
    const bool extreme = p.kind == BoundaryPointKind::Tangency ? p.curvature * p.inwardSlope > 0
                                                               : p.slopes[0] * p.slopes[1] > 0;
    const bool born = extreme && endsAfter == 2;
    if (born) {
      // A segment born at the boundary: march it from one of its new end points.
      const Surface& own = sideSurface(*pair_, p.side).base();
      const Vec2 so = p.side == 0 ? p.s : p.sh;
      Sample q;
      Vec2& sH = sideParameters(q, 1 - p.side);
      sH = p.side == 0 ? p.sh : p.s;
      CurveEnd where{p.side, -1};
      if (p.kind == BoundaryPointKind::Tangency) {
        const BoundaryCurve c = endCurve(*pair_, {p.side, p.curve});
        const double dw = std::sqrt(2 * std::abs(after - p.t) / std::abs(p.curvature));
        const double w = c.parameterOf(so);
        sideParameters(q, p.side) = c.point(w + dw);
        where.curve = p.curve;
        // The other side to first order along I's boundary curve (X_H,a s_H,a' = X_O,w): the
        // end system is singular at p itself, so the start must leave it.
        const DeformedD1 x = sideSurface(*pair_, p.side).d1(so, p.t);
        const DeformedD1 y = sideSurface(*pair_, 1 - p.side).d1(sH, p.t);
        Vec2 a;
        const Vec2 e = c.tangent(w);
        if (tangentCoordinates(y.X0, y.X1, x.X0 * e.x() + x.X1 * e.y(), a))
          sH = sideSurface(*pair_, 1 - p.side).base().wrap(sH + dw * a);
      } else if (p.kind == BoundaryPointKind::Corner) {
        const BoundaryVertex v = boundaryVertices(own)[p.vertex];
        sideParameters(q, p.side) = v.s + ((after - p.t) / p.slopes[0]) * v.along[0];
        where.curve = v.curves[0];
      } else {
        // From the crossing along A's edge of I, by its end velocity.
        where.curve = p.curve;
        q.s = p.s;
        q.sh = p.sh;
        double dw;
        Vec2 dsh;
        if (endVelocity(*pair_, p.t, where, q, dw, dsh)) {
          const BoundaryCurve c = endCurve(*pair_, where);
          q.s = c.point(c.parameterOf(p.s) + (after - p.t) * dw);
          q.sh = pair_->b().base().wrap(p.sh + (after - p.t) * dsh);
        }
      }
      if (!solveEnd(*pair_, after, where, q, tol, 20) || !insideDomains(*pair_, q, 1e-9))
        fail(p, "the new segment's end point cannot be solved on the boundary");
      try {
        Loop seg = marchCurve(*pair_, after, q, local);
        if (seg.closed) fail(p, "the new curve at the boundary is closed");
        joined.push_back(std::move(seg));
      } catch (const NotConverged& ex) {
        fail(p, ex.what());
      }
    }
    const auto& near = originsNear[k];
    const bool fromLoop =
        std::any_of(near.begin(), near.end(), [&](int o) { return wasClosed[o]; });
    if (p.kind != BoundaryPointKind::Tangency) {
      e.kind = !extreme ? "vertex_jump" : born ? "vertex_create" : "vertex_annihilate";
    } else if (extreme) {
      e.kind = born ? "boundary_create" : "boundary_annihilate";
    } else if (endsAfter == 2) {
      e.kind = fromLoop ? "loop_opens" : "boundary_split";
    } else {
      // Two ends of one segment meeting close it; the ends of two segments merge them. The
      // kind comes from the curves before the event, not from what the re-join made: a re-join
      // that lost the curve (its arc through the disk wandering off where the point is close to
      // a saddle outside the face) then leaves a count the kind does not explain, and the
      // surgery is tried again closer to the event (it used to be called a merge, which the
      // lost curve "explained").
      // (The curves that reach the disk, not only those cut there: a segment lying wholly in
      // the disk leaves no piece.)
      int reaching = 0;
      bool loopReaching = false;
      for (size_t o = 0; o < touches[k].size(); ++o)
        if (touches[k][o]) {
          ++reaching;
          loopReaching = loopReaching || wasClosed[o];
        }
      const bool closes = reaching == 1 && !loopReaching;
      e.kind = closes ? "segment_closes" : "boundary_merge";
    }
    events.push_back(e);
  }
  for (Loop& l : joined) {
    if (!resampleLoop(*pair_, after, options_.spacing, tol, l))
      fail(*group.front(), "a re-joined curve cannot be resampled");
    loops.push_back(std::move(l));
  }
  return events;
}

void Tracker::applyApex(const BoundaryPoint& p, double offset, std::vector<Loop>& loops, double& t, double& h,
                        TrackStats& st) const {
  const double dir = t1_ > t0_ ? 1 : -1;
  const double after = p.t + dir * offset;
  const double tol = 0.1 * options_.tolerance;
  const std::string kind = apexKind(p, dir * offset);
  const double gMin = std::min(std::abs(p.slopes[0]), std::abs(p.slopes[1]));
  const double gMax = std::max(std::abs(p.slopes[0]), std::abs(p.slopes[1]));
  // The loop round the apex at offset dt lies between |dt| / gMax and |dt| / gMin from it (the
  // plane's picture; a curved tool bends it a little): 3 times that bounds it.
  const double reach = 3 * offset / std::max(gMin, 1e-300);
  const DeformingSurface& O = sideSurface(*pair_, p.side);
  const Vec2 so = p.side == 0 ? p.s : p.sh;
  auto within = [&](const Loop& l, const Vec3& apex) {
    return l.closed && !l.samples.empty() &&
           std::all_of(l.samples.begin(), l.samples.end(), [&](const Sample& q) { return (q.p - apex).norm() <= reach; });
  };
  auto fail = [&](const std::string& what) {
    std::ostringstream msg;
    msg << "Tracker: the apex point at t=" << p.t << ": " << what;
    throw NotConverged(msg.str());
  };
  if (kind == "annihilate") {
    const Vec3 apex = O.point(so, t);
    long chosen = -1;
    double nearest = 1e300;
    for (size_t i = 0; i < loops.size(); ++i) {
      if (!within(loops[i], apex)) continue;
      double d = 1e300;
      for (const Sample& q : loops[i].samples) d = std::min(d, (q.p - apex).norm());
      if (d < nearest) nearest = d, chosen = static_cast<long>(i);
    }
    if (chosen < 0) fail("no loop round the apex");
    loops.erase(loops.begin() + chosen);
    evolve(loops, t, after, h, st, p.t);
    return;
  }
  if (kind == "apex_pass") {
    // Cut the arcs out of a disk round the apex that holds their near parts on both sides
    // (the farther side's nearest point is |dt| / min(g+, -g-) away), evolve the rest across,
    // and join the cut ends by marching the exact curves on the apex's other side.
    const double gPos = std::max(p.slopes[1], 0.0), gNeg = std::max(-p.slopes[0], 0.0);
    const double nearest = offset / std::max(std::max(gPos, gNeg), 1e-300);
    const double cut = 2.5 * offset / std::max(std::min(gPos, gNeg), 1e-300);
    if (cut > 0.25 * pair_->size()) fail("the arcs' near parts are too wide to cut out");
    std::vector<Piece> pieces = cutAround(loops, O.point(so, t), cut);
    if (pieces.empty()) fail("no arc passes near the apex");
    const size_t kept = loops.size();
    for (const Piece& q : pieces) loops.push_back(q.curve);
    evolve(loops, t, after, h, st, p.t);
    for (size_t k = 0; k < pieces.size(); ++k) pieces[k].curve = loops[kept + k];
    loops.resize(kept);
    MarchOptions local;
    local.tolerance = tol;
    local.spacing = options_.spacing;
    // Steps within the disk; the march shortens them where the arc turns round the apex (at
    // `nearest` from it), and the cut ends may lie well outside the disk (samples far apart).
    double ends = cut;
    for (const Piece& q : pieces)
      for (int k = 0; k < 2; ++k)
        if (!q.curve.ends[k].onBoundary())
          ends = std::max(ends, ((k == 0 ? q.curve.samples.front() : q.curve.samples.back()).p - O.point(so, after)).norm());
    local.spacing.maxSpacing = std::min(options_.spacing.maxSpacing, std::max(nearest, ends / 4));
    local.spacing.minSpacing = std::min(options_.spacing.minSpacing, local.spacing.maxSpacing / 10);
    for (Loop& l : reconnect(*pair_, after, pieces, local)) {
      if (!resampleLoop(*pair_, after, options_.spacing, tol, l)) fail("a re-joined curve cannot be resampled");
      loops.push_back(std::move(l));
    }
    return;
  }
  if (kind != "create") fail("unknown kind " + kind);
  evolve(loops, t, after, h, st, p.t);
  Sample q;
  if (!apexCurvePoint(*pair_, p, after, tol, q)) fail("no point of the new loop refines");
  MarchOptions local;
  local.tolerance = tol;
  local.spacing = options_.spacing;
  local.spacing.maxSpacing = std::min(options_.spacing.maxSpacing, offset / std::max(gMax, 1e-300) / 3);
  local.spacing.minSpacing = std::min(options_.spacing.minSpacing, local.spacing.maxSpacing / 10);
  Loop born = marchCurve(*pair_, after, q, local);
  if (!within(born, O.point(so, after))) fail("the new curve is not a loop round the apex");
  for (const Loop& l : loops)
    if (loopCovers(*pair_, after, l, q.p, 10 * options_.tolerance)) fail("the new loop's point lies on a curve already there");
  if (!resampleLoop(*pair_, after, options_.spacing, tol, born)) fail("the new loop cannot be resampled");
  loops.push_back(std::move(born));
}

bool Tracker::curvesAtEvents(const std::vector<const TransitionPoint*>& interior,
                             const std::vector<const BoundaryPoint*>& boundary, double offset,
                             std::vector<Loop> loops, double t, double te, TrackStats& st, Frame& out) const {
  const double tol = 0.1 * options_.tolerance;
  // Disks round the points that hold the curves near each event on both sides (the surgeries'
  // radii), and whether the event is point-like (its curve at te is the point itself).
  std::vector<Disk> disks;
  double smallest = 1e300;
  for (const TransitionPoint* p : interior) {
    if (p->type == TransitionType::Degenerate) return false;  // no local picture is known
    const LocalScale scale = localScale(*pair_, *p, offset);
    disks.push_back({p->point, 3 * scale.radius});
    smallest = std::min(smallest, scale.minRadius);
    if (p->type != TransitionType::Saddle) out.points.push_back(p->point);
  }
  for (const BoundaryPoint* p : boundary) {
    // A segment born or dying on an edge or at a corner, a loop round an apex: their point.
    // Where a curve touches an edge or runs through a corner at te (a boundary split or merge,
    // an end jumping across a corner, arcs over an apex), the curve through the point.
    const double reach = boundaryReach(*p, offset);
    const bool pointLike = p->kind == BoundaryPointKind::Tangency ? p->curvature * p->inwardSlope > 0
                                                                  : p->slopes[0] * p->slopes[1] > 0;
    disks.push_back({p->point, 2.5 * reach});
    smallest = std::min(smallest, reach);
    if (pointLike) out.points.push_back(p->point);
  }
  const size_t before = loops.size();
  std::vector<Piece> pieces = cutAround(loops, disks);
  const size_t kept = loops.size();
  {
    // A curve wholly inside the disks leaves no piece: only a creation's or an annihilation's
    // may (its point stands for it); any other would vanish from the picture unseen (an arc
    // over an apex whose disk holds all of it: cone_apex:32 of the harness).
    std::vector<int> origins;
    for (const Piece& q : pieces)
      if (std::find(origins.begin(), origins.end(), q.origin) == origins.end()) origins.push_back(q.origin);
    const size_t swallowed = before - kept - origins.size();
    if (swallowed > out.points.size()) return false;
  }
  for (const Piece& q : pieces) loops.push_back(q.curve);
  double h = maxStep_;
  const double first = !interior.empty() ? interior.front()->t : boundary.front()->t;
  const double last = !boundary.empty() ? boundary.back()->t : interior.back()->t;
  evolve(loops, t, te, h, st, first, last);
  for (size_t k = 0; k < pieces.size(); ++k) pieces[k].curve = loops[kept + k];
  loops.resize(kept);
  if (!pieces.empty()) {
    // Marched at te from the cut ends: through a saddle (the arcs cross there), to an edge.
    MarchOptions local;
    local.spacing = options_.spacing;
    local.tolerance = tol;
    local.spacing.maxSpacing = std::min(options_.spacing.maxSpacing, smallest / 3);
    local.spacing.minSpacing = std::min(options_.spacing.minSpacing, local.spacing.maxSpacing / 10);
    std::vector<Loop> joined;
    try {
      joined = reconnect(*pair_, te, pieces, local);
    } catch (const NotConverged&) {
      return false;
    }
    for (Loop& l : joined) {
      if (!resampleLoop(*pair_, te, options_.spacing, tol, l)) return false;
      loops.push_back(std::move(l));
    }
  }
  out.loops = std::move(loops);
  out.sampleTime = te;
  return true;
}

namespace {
// Below this sine of the angle between the normals, a refined sample lies on a tangential
// contact (curvesRefinedBack).
constexpr double kTangentialSine = 1e-3;
// Points a curve drawn back onto a contact set gives the frame at most (curvesRefinedBack).
constexpr size_t kContactPoints = 32;
}  // namespace

bool Tracker::curvesRefinedBack(std::vector<Loop> loops, double te, bool contact, Frame& out) const {
  const double tol = 0.1 * options_.tolerance;
  const double jump = options_.spacing.maxSpacing * pair_->size();
  std::vector<Loop> kept;
  for (Loop& l : loops) {
    bool tangential = false;
    for (size_t k = 0; k < l.samples.size(); ++k) {
      Sample& q = l.samples[k];
      const Vec3 from = q.p;
      const bool end = !l.closed && (k == 0 || k + 1 == l.samples.size());
      const CurveEnd* e = end ? &l.ends[k == 0 ? 0 : 1] : nullptr;
      const bool ok = e && e->onBoundary() ? solveEnd(*pair_, te, *e, q, tol)
                                           : pair_->refine(q, te, tol, 30).converged;
      if (!ok || (q.p - from).norm() > jump) return false;
      // On a tangential contact (the surfaces share their tangent plane there) the sample
      // only reaches the tolerance band, anywhere across the contact: no curve to vouch for.
      const Vec3 na = pair_->a().d1(q.s, te).normal().normalized();
      const Vec3 nb = pair_->b().d1(q.sh, te).normal().normalized();
      tangential = tangential || !(na.cross(nb).norm() > kTangentialSine);
    }
    if (tangential) {
      // A curve after a contact along a curve or an area, drawn back onto the contact: its
      // samples are points of the contact set (on both surfaces), not a curve.
      if (!contact) return false;
      const size_t step = std::max<size_t>(1, l.samples.size() / kContactPoints);
      for (size_t k = 0; k < l.samples.size(); k += step) out.points.push_back(l.samples[k].p);
      continue;
    }
    if (!resampleLoop(*pair_, te, options_.spacing, tol, l)) return false;
    kept.push_back(std::move(l));
  }
  // Two curves on each other: the contact's single curve, seen twice.
  const double apart = 10 * options_.tolerance;
  for (size_t i = 0; i < kept.size(); ++i)
    for (size_t j = i + 1; j < kept.size(); ++j)
      for (const Sample& a : kept[i].samples)
        for (const Sample& b : kept[j].samples)
          if ((a.p - b.p).norm() <= apart) return false;
  out.loops = std::move(kept);
  out.sampleTime = te;
  return true;
}

bool Tracker::curvesNearExtremum(const TransitionPoint& p, double offset, std::vector<Loop> loops, double t,
                                 double tf, TrackStats& st, Frame& out) const {
  const double tol = 0.1 * options_.tolerance;
  removeLoopAround(loops, p.point, 3 * localScale(*pair_, p, offset).radius);  // an annihilation's
  double h = maxStep_;
  evolve(loops, t, tf, h, st, p.t);
  Loop born;
  try {
    born = quadricLoop(*pair_, p, tf, tol);
  } catch (const NotConverged&) {
    return false;
  }
  if (!resampleLoop(*pair_, tf, options_.spacing, tol, born)) return false;
  loops.push_back(std::move(born));
  out.loops = std::move(loops);
  out.sampleTime = tf;
  return true;
}

std::vector<Event> Tracker::eventsWithoutSurgery(const std::vector<const TransitionPoint*>& interior,
                                                 const std::vector<const BoundaryPoint*>& boundary,
                                                 double offset, int before, int after) const {
  const double dir = t1_ > t0_ ? 1 : -1;
  int change = after - before;
  // Where apex points share the group, the saddles' kinds come from the change they leave.
  for (const BoundaryPoint* p : boundary)
    if (p->kind == BoundaryPointKind::Apex) {
      const std::string kind = apexKind(*p, dir * offset);
      change -= kind == "create" ? 1 : kind == "annihilate" ? -1 : 0;
    }
  for (const TransitionPoint* p : interior)
    if (p->type == TransitionType::Minimum || p->type == TransitionType::Maximum)
      if (std::any_of(boundary.begin(), boundary.end(),
                      [](const BoundaryPoint* b) { return b->kind == BoundaryPointKind::Apex; }))
        change -= (p->type == TransitionType::Minimum) == (dir > 0) ? 1 : -1;
  std::vector<Event> out;
  for (const TransitionPoint* p : interior) {
    Event e = eventAt(p->t, p->point, p->s, p->sh, offset);
    if (p->type == TransitionType::Minimum || p->type == TransitionType::Maximum)
      e.kind = (p->type == TransitionType::Minimum) == (dir > 0) ? "create" : "annihilate";
    else if (p->type == TransitionType::Saddle)
      // Which arcs a saddle joins is known only from the curves: the count says it.
      e.kind = change > 0 ? "split" : change < 0 ? "merge" : "switch";
    else
      e.kind = "degenerate";
    out.push_back(e);
  }
  for (const BoundaryPoint* p : boundary) {
    Event e = eventAt(p->t, p->point, p->s, p->sh, offset);
    e.side = p->kind == BoundaryPointKind::Crossing ? 2 : p->side;
    e.boundary = p->name;
    const double after = p->t + dir * offset;
    if (p->kind == BoundaryPointKind::Apex) {
      e.kind = apexKind(*p, after - p->t);
      e.detail = "apex";
      out.push_back(e);
      continue;
    }
    const int endsAfter = endsNear(*p, after - p->t);
    const bool extreme = p->kind == BoundaryPointKind::Tangency ? p->curvature * p->inwardSlope > 0
                                                                : p->slopes[0] * p->slopes[1] > 0;
    const bool born = extreme && endsAfter == 2;
    const bool single = boundary.size() == 1 && interior.empty();
    if (p->kind != BoundaryPointKind::Tangency)
      e.kind = !extreme ? "vertex_jump" : born ? "vertex_create" : "vertex_annihilate";
    else if (extreme)
      e.kind = born ? "boundary_create" : "boundary_annihilate";
    else if (endsAfter == 2)
      // A loop that opens keeps the count; a segment that parts adds one.
      e.kind = single && change == 0 ? "loop_opens" : "boundary_split";
    else
      e.kind = single && change == 0 ? "segment_closes" : "boundary_merge";
    out.push_back(e);
  }
  for (Event& e : out) {
    e.reseeded = true;
    e.curvesBefore = before;
    e.curvesAfter = after;
  }
  return out;
}

}  // namespace tracer
