#include "tracer/track/seed.h"

#include <Geom2d_Curve.hxx>
#include <GeomAPI_IntCS.hxx>
#include <GeomAPI_PointsToBSpline.hxx>
#include <TColStd_Array1OfReal.hxx>
#include <TColgp_Array1OfPnt.hxx>
#include <GeomAPI_ProjectPointOnSurf.hxx>
#include <GeomInt_IntSS.hxx>
#include <Geom_BSplineCurve.hxx>
#include <Geom_Curve.hxx>
#include <Geom_TrimmedCurve.hxx>
#include <Precision.hxx>
#include <algorithm>
#include <cmath>

#include "tracer/core/error.h"
#include "tracer/core/segment_distance.h"
#include "tracer/track/boundary_end.h"

namespace tracer {
namespace {

bool project(const Handle(Geom_BSplineSurface)& s, const gp_Pnt& p, Vec2& uv) {
  GeomAPI_ProjectPointOnSurf proj(p, s);
  if (!proj.IsDone() || proj.NbPoints() == 0) return false;
  double u, v;
  proj.LowerDistanceParameters(u, v);
  uv = Vec2(u, v);
  return true;
}

// Boundary curve c on the frozen surface, parametrised by c's w: the iso-line itself, or for
// a trimming edge a B-spline through its points (a seed only needs to be near; solveEnd then
// puts it exactly on the edge). Null if the fit fails.
Handle(Geom_Curve) curveOnSnapshot(const Surface& own, const BoundaryCurve& c,
                                   const Handle(Geom_BSplineSurface)& snap) {
  if (c.iso()) {
    const Handle(Geom_Curve) iso = c.dir == 0 ? snap->UIso(c.value) : snap->VIso(c.value);
    if (own.periodic(c.running())) return iso;
    return new Geom_TrimmedCurve(iso, c.w0, c.w1);
  }
  constexpr int n = 129;
  TColgp_Array1OfPnt pts(1, n);
  TColStd_Array1OfReal params(1, n);
  for (int i = 1; i <= n; ++i) {
    const double w = c.w0 + (c.w1 - c.w0) * (i - 1) / (n - 1);
    const Vec2 s = own.wrap(c.point(w));
    pts.SetValue(i, snap->Value(s.x(), s.y()));
    params.SetValue(i, w);
  }
  GeomAPI_PointsToBSpline fit(pts, params, 3, 8, GeomAbs_C2, 1e-7 * own.size());
  if (!fit.IsDone()) return nullptr;
  return Handle(Geom_Curve)(fit.Curve());
}

// Points where each boundary curve of either surface meets the other surface at t (OCCT's
// GeomAPI_IntCS on the frozen surfaces), solved exactly onto the boundary. Every segment has
// its ends there, so a short segment across a corner is seeded however small it is.
std::vector<Sample> boundarySeeds(const IntersectionPair& pair, double t,
                                  const Handle(Geom_BSplineSurface) snap[2], double tolerance) {
  std::vector<Sample> out;
  for (int side = 0; side < 2; ++side) {
    const Surface& own = sideSurface(pair, side).base();
    for (const BoundaryCurve& c : boundaryCurves(own)) {
      const Handle(Geom_Curve) piece = curveOnSnapshot(own, c, snap[side]);
      if (piece.IsNull()) continue;
      GeomAPI_IntCS cs(piece, snap[1 - side]);
      if (!cs.IsDone()) continue;
      for (int k = 1; k <= cs.NbPoints(); ++k) {
        double u, v, w;
        cs.Parameters(k, u, v, w);
        Sample q;
        sideParameters(q, side) = c.point(w);
        sideParameters(q, 1 - side) = sideSurface(pair, 1 - side).base().wrap(Vec2(u, v));
        if (!solveEnd(pair, t, {side, c.index}, q, tolerance, 20) || !insideDomains(pair, q, 1e-9))
          continue;
        out.push_back(q);
      }
    }
  }
  return out;
}

}  // namespace

bool loopCovers(const Loop& loop, const Vec3& q, double tolerance) {
  const auto& s = loop.samples;
  const size_t n = s.size();
  if (n == 1) return (s[0].p - q).norm() <= tolerance;
  const size_t gaps = loop.closed ? n : n - 1;
  for (size_t i = 0; i < gaps; ++i) {
    const Sample& a = s[i];
    const Sample& b = s[(i + 1) % n];
    // A chord of length L turning by theta deviates from its arc by about L theta / 8.
    const double sagitta = (b.p - a.p).norm() * turningAngle(a.tangent, b.tangent) / 8;
    if (segmentDistance(a.p, b.p, q) <= 2 * sagitta + tolerance) return true;
  }
  return false;
}

std::vector<Loop> seedLoops(const IntersectionPair& pair, double t, const MarchOptions& march,
                            const SeedOptions& options, SeedReport* report) {
  SeedReport rep;
  const Handle(Geom_BSplineSurface) sa = pair.a().snapshot(t, 0.1 * march.tolerance);
  const Handle(Geom_BSplineSurface) sb = pair.b().snapshot(t, 0.1 * march.tolerance);
  // GeomInt_IntSS is what GeomAPI_IntSS runs; asked for the lines' pcurves as well, it gives
  // the seeds' parameters without projecting points onto the surfaces.
  GeomInt_IntSS intss;
  intss.Perform(sa, sb, options.intssTolerance, true, true, true);
  if (!intss.IsDone()) throw NotConverged("seed: OCCT's GeomAPI_IntSS failed at t=" + std::to_string(t));
  rep.intssLines = intss.NbLines();

  const Handle(Geom_BSplineSurface) snap[2] = {sa, sb};
  std::vector<Sample> seeds = boundarySeeds(pair, t, snap, march.tolerance);
  for (int i = 1; i <= intss.NbLines(); ++i) {
    const Handle(Geom_Curve) c = intss.Line(i);
    double f = c->FirstParameter(), l = c->LastParameter();
    if (Precision::IsInfinite(f) || Precision::IsInfinite(l)) continue;
    for (int k = 0; k < options.pointsPerLine; ++k) {
      const double w = f + (l - f) * (k + 0.5) / options.pointsPerLine;
      const gp_Pnt p = c->Value(w);
      Sample q;
      if (intss.HasLineOnS1(i) && intss.HasLineOnS2(i)) {
        const gp_Pnt2d a = intss.LineOnS1(i)->Value(w), b = intss.LineOnS2(i)->Value(w);
        q.s = Vec2(a.X(), a.Y());
        q.sh = Vec2(b.X(), b.Y());
      } else if (!project(sa, p, q.s) || !project(sb, p, q.sh)) {
        continue;
      }
      q.s = pair.a().base().wrap(q.s);
      q.sh = pair.b().base().wrap(q.sh);
      if (!pair.refine(q, t, march.tolerance, 20).converged) continue;
      if (!pair.a().base().contains(q.s) || !pair.b().base().contains(q.sh)) continue;
      seeds.push_back(q);
    }
  }
  rep.seedPoints = static_cast<int>(seeds.size());

  std::vector<Loop> loops;
  const double coverTol = 1e3 * march.tolerance + 1e-9 * pair.size();
  for (const Sample& q : seeds) {
    const bool covered = std::any_of(loops.begin(), loops.end(),
                                     [&](const Loop& l) { return loopCovers(l, q.p, coverTol); });
    if (covered) continue;
    Loop loop = marchCurve(pair, t, q, march);
    if (!resampleLoop(pair, t, march.spacing, march.tolerance, loop))
      throw NotConverged("seed: a marched curve could not be resampled at t=" + std::to_string(t));
    loops.push_back(std::move(loop));
    ++rep.marched;
  }
  if (report) *report = rep;
  return loops;
}

}  // namespace tracer
