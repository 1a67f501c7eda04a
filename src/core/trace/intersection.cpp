#include "tracer/trace/intersection.h"

#include <algorithm>

#include "tracer/core/error.h"
#include "tracer/core/segment_distance.h"
#include "tracer/trace/constrained_curve.h"
#include "tracer/trace/gradient.h"
#include "tracer/trace/initial_points.h"
#include "tracer/trace/surface_cells.h"

namespace tracer {
namespace {

void checkRegular(const ConstrainedCurve& curve, const VecX& x) {
  VecX v(curve.dim());
  if (!curve.velocity(x, v))
    throw DegenerateGeometry("intersection: the surfaces are tangent at the start point");
}

}  // namespace

std::vector<TracedCurve> intersect(const ImplicitPtr& a, const ImplicitPtr& b,
                                   const TraceOptions& options,
                                   const std::optional<IntersectionStart>& start) {
  if (!a || !b) throw InvalidInput("intersection: null implicit surface");
  Vec3 lo, hi;
  implicitBox({a.get(), b.get()}, options, "implicit/implicit intersection", lo, hi);
  SpaceCurve curve(a, b, (hi - lo).norm());
  curve.setBox(lo, hi);
  if (start) {
    if (!start->point)
      throw InvalidInput("implicit/implicit intersection: the start must be a 3D point");
    const VecX x = implicitInitialPoint(*a, *b, *start->point, options);
    checkRegular(curve, x);
    return {traceCurve(curve, x, options)};
  }
  return traceComponents(curve, spaceSeeds(curve, lo, hi, options.grid),
                         curve.size() / options.grid, options);
}

std::vector<TracedCurve> intersect(const Surface& a, const ImplicitPtr& b,
                                   const TraceOptions& options,
                                   const std::optional<IntersectionStart>& start) {
  if (!b) throw InvalidInput("intersection: null implicit surface");
  UvEquation eq;
  eq.g = [b](const SurfaceD2& d, Vec2& grad) {
    Vec3 gf;
    const double v = b->evaluate(d.p, gf);
    grad = Vec2(gf.dot(d.du), gf.dot(d.dv));
    return v;
  };
  UvCurve curve(a, eq);
  if (start) {
    Vec2 uv;
    if (start->uv) {
      uv = *start->uv;
    } else if (start->point) {
      uv = closestPoint(a, *start->point).uv;
    } else {
      throw InvalidInput("surface/implicit intersection: the start needs a point or uv");
    }
    const VecX x = surfaceImplicitInitialPoint(a, *b, uv, options);
    checkRegular(curve, x);
    return {traceCurve(curve, x, options)};
  }
  return traceComponents(curve, uvSeeds(curve, options.grid), a.size() / options.grid, options);
}

std::vector<TracedCurve> intersect(const Surface& a, const Surface& b, const TraceOptions& options,
                                   const std::optional<IntersectionStart>& start) {
  if (!start) return intersectFaces(a, b, options).curves;
  PairCurve curve(a, b);
  VecX x(4);
  if (start->uv) {
    x.head<2>() = *start->uv;
    x.tail<2>() = start->uvB ? *start->uvB : closestPoint(b, a.point(*start->uv)).uv;
  } else if (start->point) {
    x.head<2>() = closestPoint(a, *start->point).uv;
    x.tail<2>() = closestPoint(b, *start->point).uv;
  } else {
    throw InvalidInput("surface/surface intersection: the start needs a point or uv");
  }
  x = pairInitialPoint(a, b, x, options);
  checkRegular(curve, x);
  return {traceCurve(curve, x, options)};
}

namespace {

// Seeds: every node of a grid on a whose nearest node of a grid on b is within about a cell
// (Newton in R^4 takes them onto the curve).
std::vector<VecX> gridSeeds(const Surface& a, const Surface& b, int grid) {
  const int n = std::max(grid, 2);
  auto nodes = [n](const Surface& s, std::vector<Vec2>& uv, std::vector<Vec3>& p) {
    const ParamBox& box = s.box();
    for (int i = 0; i <= n; ++i)
      for (int j = 0; j <= n; ++j) {
        uv.emplace_back(box.u0 + box.extent(0) * i / n, box.v0 + box.extent(1) * j / n);
        p.push_back(s.point(uv.back()));
      }
  };
  std::vector<Vec2> uvA, uvB;
  std::vector<Vec3> pA, pB;
  nodes(a, uvA, pA);
  nodes(b, uvB, pB);
  const double cell = (a.size() + b.size()) / n;
  std::vector<VecX> seeds;
  for (size_t i = 0; i < pA.size(); ++i) {
    size_t best = 0;
    double bestD = std::numeric_limits<double>::infinity();
    for (size_t j = 0; j < pB.size(); ++j) {
      const double d = (pA[i] - pB[j]).squaredNorm();
      if (d < bestD) {
        bestD = d;
        best = j;
      }
    }
    if (std::sqrt(bestD) > cell) continue;
    VecX x(4);
    x << uvA[i], uvB[best];
    seeds.push_back(x);
  }
  return seeds;
}

// True if p lies on one of the curves: within a chord's sag of it (plus 5% of the chord and
// rounding). The sag of a chord of length l whose ends turn the curve by theta is about
// l theta / 8; theta is taken as the larger turn at the chord's two ends, and doubled, so that a
// point of a curved stretch between two samples is not taken for a new curve.
bool onTraced(const std::vector<TracedCurve>& curves, const Vec3& p, double eps) {
  auto turn = [](const Vec3& d0, const Vec3& d1) {
    const double n = d0.norm() * d1.norm();
    return n > 0 ? std::acos(std::clamp(d0.dot(d1) / n, -1.0, 1.0)) : 0.0;
  };
  for (const TracedCurve& c : curves) {
    const auto& q = c.points;
    const size_t n = q.size();
    if (n == 1 && (q[0] - p).norm() <= eps) return true;
    for (size_t i = 0; i + 1 < n; ++i) {
      const Vec3 d = q[i + 1] - q[i];
      double theta = 0;
      if (i > 0) theta = std::max(theta, turn(q[i] - q[i - 1], d));
      else if (c.closed && n > 2) theta = std::max(theta, turn(q[n - 1] - q[n - 2], d));
      if (i + 2 < n) theta = std::max(theta, turn(d, q[i + 2] - q[i + 1]));
      else if (c.closed && n > 2) theta = std::max(theta, turn(d, q[1] - q[0]));
      const double len = d.norm();
      if (segmentDistance(q[i], q[i + 1], p) <= len * (0.05 + theta / 4) + eps) return true;
    }
  }
  return false;
}

// Within `radius` of a pole point of s.
bool nearPole(const Surface& s, const Vec3& p, double radius) {
  for (int dir = 0; dir < 2; ++dir)
    for (int end = 0; end < 2; ++end) {
      if (!s.pole(dir, end)) continue;
      Vec2 uv;
      uv[dir] = end == 0 ? s.box().lower(dir) : s.box().upper(dir);
      uv[1 - dir] = s.box().lower(1 - dir);
      if ((s.point(uv) - p).norm() <= radius) return true;
    }
  return false;
}

}  // namespace

StaticIntersection intersectFaces(const Surface& a, const Surface& b, const TraceOptions& options,
                                  const ContactOptions& contactOptions) {
  StaticIntersection out;
  const SurfaceForms fa(a), fb(b);
  const std::vector<ContactPoint> contacts = findContactPoints(fa, fb, contactOptions, &out.contacts);
  std::vector<VecX> seeds = intersectionSeeds(fa, fb, SeedOptions{}, &out.seeds);
  for (const ContactPoint& c : contacts) seeds.insert(seeds.end(), c.branches.begin(), c.branches.end());
  const std::vector<VecX> grid = gridSeeds(a, b, options.grid);
  seeds.insert(seeds.end(), grid.begin(), grid.end());

  const PairCurve curve(a, b);
  const double size = std::max(a.size(), b.size()), eps = 1e-9 * size;
  const double slackA = 1e-9 * std::max(a.box().extent(0), a.box().extent(1));
  const double slackB = 1e-9 * std::max(b.box().extent(0), b.box().extent(1));
  VecX v(4);
  for (const VecX& seed : seeds) {
    VecX x = seed;
    if (!curve.project(x)) continue;
    curve.wrap(x);
    if (!a.contains(x.head<2>(), slackA) || !b.contains(x.tail<2>(), slackB)) continue;
    const Vec3 p = curve.point(x);
    if (onTraced(out.curves, p, eps)) continue;
    if (nearPole(a, p, 1e-6 * size) || nearPole(b, p, 1e-6 * size)) continue;
    if (!curve.velocity(x, v)) continue;  // a singular point: its branches have other seeds
    TracedCurve c = traceCurve(curve, x, options);
    if (!c.closed && c.length <= eps) continue;
    out.curves.push_back(std::move(c));
  }
  // Around an isolated contact the faces stay within the trace's tolerance of each other on a
  // small disk (their gap grows as the square of the distance), and a seed there traces a tiny
  // curve that stops as Singular, or dithers there until its step budget runs out: that is the
  // contact point, not a curve. (An isolated contact has no real curve through it; a real curve
  // passing within 1e-3 of the size of it without ever leaving that ball is not told apart.)
  std::vector<const ContactPoint*> isolated;
  for (const ContactPoint& c : contacts)
    if (c.isolated && !c.unresolved) isolated.push_back(&c);
  auto aroundContact = [&](const TracedCurve& c) {
    for (const ContactPoint* k : isolated) {
      double far = 0;
      for (const Vec3& p : c.points) far = std::max(far, (p - k->point).norm());
      if (far <= 1e-3 * size) return true;
    }
    return false;
  };
  out.curves.erase(std::remove_if(out.curves.begin(), out.curves.end(), aroundContact), out.curves.end());
  for (const ContactPoint* c : isolated)
    if (!onTraced(out.curves, c->point, 1e-7 * size)) out.points.push_back(*c);
  return out;
}

}  // namespace tracer
