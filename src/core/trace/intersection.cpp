#include "tracer/trace/intersection.h"

#include "tracer/core/error.h"
#include "tracer/trace/constrained_curve.h"
#include "tracer/trace/gradient.h"
#include "tracer/trace/initial_points.h"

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
  PairCurve curve(a, b);
  if (start) {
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
  // Seeds: every node of a grid on a whose nearest node of a grid on b is within about a cell
  // (Newton in R^4 takes them onto the curve, traceComponents skips those already traced).
  const int n = std::max(options.grid, 2);
  auto grid = [n](const Surface& s, std::vector<Vec2>& uv, std::vector<Vec3>& p) {
    const ParamBox& box = s.box();
    for (int i = 0; i <= n; ++i)
      for (int j = 0; j <= n; ++j) {
        uv.emplace_back(box.u0 + box.extent(0) * i / n, box.v0 + box.extent(1) * j / n);
        p.push_back(s.point(uv.back()));
      }
  };
  std::vector<Vec2> uvA, uvB;
  std::vector<Vec3> pA, pB;
  grid(a, uvA, pA);
  grid(b, uvB, pB);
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
  return traceComponents(curve, seeds, cell / 2, options);
}

}  // namespace tracer
