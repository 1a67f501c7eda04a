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
#include <Geom_ConicalSurface.hxx>
#include <Geom_OffsetSurface.hxx>
#include <Geom_RectangularTrimmedSurface.hxx>
#include <Geom_TrimmedCurve.hxx>
#include <Precision.hxx>
#include <Standard_Failure.hxx>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>

#include "tracer/core/error.h"
#include "tracer/core/segment_distance.h"
#include "tracer/track/boundary_end.h"
#include "tracer/track/solver_seeds.h"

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

// Nodes of an n x n grid of cell centres on `side`'s surface at time t, inside its domain.
void gridNodes(const IntersectionPair& pair, int side, double t, int n, std::vector<Vec2>& uv,
               std::vector<Vec3>& p, double& spacing) {
  const DeformingSurface& d = sideSurface(pair, side);
  const Surface& s = d.base();
  const ParamBox& box = s.box();
  std::vector<Vec3> all(size_t(n) * n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      all[size_t(i) * n + j] =
          d.point(Vec2(box.u0 + box.extent(0) * (i + 0.5) / n, box.v0 + box.extent(1) * (j + 0.5) / n), t);
  spacing = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const Vec3& q = all[size_t(i) * n + j];
      if (i + 1 < n) spacing = std::max(spacing, (all[size_t(i + 1) * n + j] - q).norm());
      if (j + 1 < n) spacing = std::max(spacing, (all[size_t(i) * n + j + 1] - q).norm());
      const Vec2 st(box.u0 + box.extent(0) * (i + 0.5) / n, box.v0 + box.extent(1) * (j + 0.5) / n);
      if (!s.contains(st)) continue;
      uv.push_back(st);
      p.push_back(q);
    }
}

// Grid resolution of a surface: a few nodes per Bezier patch, within bounds.
int gridResolution(const Surface& s, int dir, int least, int most) {
  const BezierPatches& b = s.patches();
  return std::clamp(4 * (dir == 0 ? b.countU() : b.countV()), least, most);
}

// Seeds by sampling, the backstop for the curves GeomAPI_IntSS misses (a small loop between
// its sampling points, a piece of a loop): the nodes of a grid on A whose nearest node of a
// grid on B is within a node spacing, refined onto the intersection by Gauss-Newton. Written
// here because neither OCCT nor the solver gives a cheap complete answer. Limit: a loop
// narrower than about a grid spacing on both faces can still be missed by both sources.
std::vector<Sample> gridSeeds(const IntersectionPair& pair, double t, double tolerance, int least,
                              int most) {
  std::vector<Vec2> uvA, uvB;
  std::vector<Vec3> pA, pB;
  double hA = 0, hB = 0;
  const auto res = [&](int side) {
    const Surface& s = sideSurface(pair, side).base();
    return std::max(gridResolution(s, 0, least, most), gridResolution(s, 1, least, most));
  };
  gridNodes(pair, 0, t, res(0), uvA, pA, hA);
  gridNodes(pair, 1, t, res(1), uvB, pB, hB);
  const double reach = hA + hB;
  if (!(reach > 0) || pA.empty() || pB.empty()) return {};
  // B's nodes hashed into cubes of side `reach`: the candidates of an A node are in the 27
  // cubes around its own.
  auto key = [reach](const Vec3& q, int dx, int dy, int dz) {
    const auto c = [reach](double x, int d) { return int64_t(std::floor(x / reach)) + d; };
    return (c(q.x(), dx) * 73856093) ^ (c(q.y(), dy) * 19349663) ^ (c(q.z(), dz) * 83492791);
  };
  std::unordered_map<int64_t, std::vector<int>> cubes;
  for (size_t j = 0; j < pB.size(); ++j) cubes[key(pB[j], 0, 0, 0)].push_back(int(j));
  std::vector<Sample> out;
  for (size_t i = 0; i < pA.size(); ++i) {
    int best = -1;
    double bestD = reach * reach;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const auto it = cubes.find(key(pA[i], dx, dy, dz));
          if (it == cubes.end()) continue;
          for (int j : it->second) {
            const double d = (pA[i] - pB[j]).squaredNorm();
            if (d < bestD) bestD = d, best = j;
          }
        }
    if (best < 0) continue;
    Sample q;
    q.s = uvA[i];
    q.sh = uvB[best];
    if (!pair.refine(q, t, tolerance, 20).converged) continue;
    if (!pair.a().base().contains(q.s) || !pair.b().base().contains(q.sh)) continue;
    out.push_back(q);
  }
  return out;
}

// The face's own surface (analytic, an offset) on its UV box, moved to t, where the field moves
// it rigidly; null where there is none (a B-spline face) or it deforms.
Handle(Geom_Surface) ownSurface(const DeformingSurface& d, double t) {
  const Surface& s = d.base();
  const FieldKind kind = d.field().kind();
  if (s.original().IsNull() || d.motion() || (kind != FieldKind::Static && kind != FieldKind::Translation))
    return nullptr;
  const ParamBox& b = s.faceBox();
  Handle(Geom_Surface) own = new Geom_RectangularTrimmedSurface(s.original(), b.u0, b.u1, b.v0, b.v1);
  const Vec3 v = t * d.field().constant();
  if (v.norm() > 0) own->Translate(gp_Vec(v.x(), v.y(), v.z()));
  return own;
}

// True for a face whose B-spline form OCCT intersects much slower than its own surface: an
// offset (its B-spline form is an approximation of high degree and many knots) or a cone (on
// the B-spline form IntSS spends most of its time checking the apex, CheckSingularPoints).
bool slowAsBSpline(const Surface& s) {
  Handle(Geom_Surface) own = s.original();
  if (const auto trimmed = Handle(Geom_RectangularTrimmedSurface)::DownCast(own)) own = trimmed->BasisSurface();
  return !Handle(Geom_OffsetSurface)::DownCast(own).IsNull() || !Handle(Geom_ConicalSurface)::DownCast(own).IsNull();
}

}  // namespace

bool loopCovers(const IntersectionPair& pair, double t, const Loop& loop, const Vec3& q, double tolerance) {
  const auto& s = loop.samples;
  const size_t n = s.size();
  if (n == 0) return false;
  for (const Sample& a : s)
    if ((a.p - q).norm() <= tolerance) return true;
  if (n == 1) return false;
  const size_t gaps = loop.closed ? n : n - 1;
  for (size_t i = 0; i < gaps; ++i) {
    const Sample& a = s[i];
    const Sample& b = s[(i + 1) % n];
    const Vec3 ab = b.p - a.p;
    const double gap = ab.norm();
    // Between two samples whose tangents turn by at most the spacing's bound (0.2 rad by
    // default) the curve stays well within half a gap of the chord: farther chords are not
    // candidates.
    if (!(gap > 0) || segmentDistance(a.p, b.p, q) > 0.5 * gap + tolerance) continue;
    const double w = std::clamp((q - a.p).dot(ab) / (gap * gap), 0.0, 1.0);
    Sample m = pair.between(a, b, w, t);
    if (pair.refineOnPlane(m, t, q, ab / gap, 1e-3 * tolerance, 12).converged) {
      // The curve's point across the chord through q, if it lies between a and b.
      if ((m.p - a.p).norm() <= gap && (m.p - b.p).norm() <= gap && (m.p - q).norm() <= tolerance) return true;
      continue;
    }
    // A chord length L turning by theta deviates from its arc by about L theta / 8.
    const double sagitta = gap * turningAngle(a.tangent, b.tangent) / 8;
    if (segmentDistance(a.p, b.p, q) <= 2 * sagitta + tolerance) return true;
  }
  return false;
}

std::vector<Loop> seedLoops(const IntersectionPair& pair, double t, const MarchOptions& march,
                            const SeedOptions& options, SeedReport* report) {
  SeedReport rep;
  SnapshotReport snapA, snapB;
  const Handle(Geom_BSplineSurface) sa = pair.a().snapshot(t, 0.1 * march.tolerance, &snapA);
  const Handle(Geom_BSplineSurface) sb = pair.b().snapshot(t, 0.1 * march.tolerance, &snapB);
  rep.looseSnapshots = (snapA.reached ? 0 : 1) + (snapB.reached ? 0 : 1);
  // GeomInt_IntSS is what GeomAPI_IntSS runs; asked for the lines' pcurves as well, it gives
  // the seeds' parameters without projecting points onto the surfaces.
  // Where it fails (it raises on some rational faces), the grid's and the boundaries' seeds
  // are what there is, and the report says so.
  GeomInt_IntSS intss;
  auto perform = [&](const Handle(Geom_Surface)& a, const Handle(Geom_Surface)& b) {
    try {
      intss.Perform(a, b, options.intssTolerance, true, true, true);
      return intss.IsDone();
    } catch (const Standard_Failure&) {
      return false;
    }
  };
  // Where one face's B-spline form is slow to intersect (slowAsBSpline), IntSS works on the
  // faces' own surfaces where they have them (as the user's IntSS does, and as fast), whose
  // parameters then only start the refinement onto the B-splines (the conversion keeps the
  // bounds, not the interior parametrisation). Elsewhere the B-spline snapshots, exact and as
  // fast, are intersected: the seeds, and so the marched curves' samples, stay as they were.
  Handle(Geom_Surface) ia(sa), ib(sb);
  if (slowAsBSpline(pair.a().base()) || slowAsBSpline(pair.b().base())) {
    if (const Handle(Geom_Surface) own = ownSurface(pair.a(), t)) ia = own;
    if (const Handle(Geom_Surface) own = ownSurface(pair.b(), t)) ib = own;
  }
  rep.intssFailed = !perform(ia, ib);
  // Where the faces' own surfaces fail, their B-spline forms may not.
  if (rep.intssFailed && (ia != sa || ib != sb)) rep.intssFailed = !perform(sa, sb);
  rep.intssLines = rep.intssFailed ? 0 : intss.NbLines();

  const Handle(Geom_BSplineSurface) snap[2] = {sa, sb};
  std::vector<Sample> seeds;
  try {
    seeds = boundarySeeds(pair, t, snap, march.tolerance);
  } catch (const Standard_Failure&) {
    rep.intssFailed = true;
  }
  for (int i = 1; i <= rep.intssLines; ++i) {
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
  // Where IntSS (or the boundaries' seeds) failed, the subdivision solver's seeds stand in:
  // they reach every component, so the seeding is complete again if they are found.
  if (rep.intssFailed) {
    try {
      const std::vector<Sample> backup = solverSeeds(pair, t, march.tolerance);
      seeds.insert(seeds.end(), backup.begin(), backup.end());
      rep.solverBackup = true;
      rep.solverPoints = static_cast<int>(backup.size());
    } catch (const Standard_Failure&) {
    } catch (const Error&) {
    }
  }
  const size_t fromOcct = seeds.size();
  if (options.grid) {
    const std::vector<Sample> g =
        gridSeeds(pair, t, march.tolerance, options.gridLeast, options.gridMost);
    seeds.insert(seeds.end(), g.begin(), g.end());
    rep.gridPoints = static_cast<int>(g.size());
  }
  rep.seedPoints = static_cast<int>(seeds.size());

  std::vector<Loop> loops;
  std::vector<Vec3> failed;  // seeds whose curve could not be marched
  const double coverTol = 1e3 * march.tolerance + 1e-9 * pair.size();
  for (size_t k = 0; k < seeds.size(); ++k) {
    const Sample& q = seeds[k];
    const bool covered = std::any_of(loops.begin(), loops.end(),
                                     [&](const Loop& l) { return loopCovers(pair, t, l, q.p, coverTol); });
    if (covered) continue;
    // A seed whose curve cannot be marched is skipped (another seed of the same curve may
    // march it); the report counts it, and the tracker then does not vouch for the curves.
    Loop loop;
    bool marched = false;
    try {
      loop = marchCurve(pair, t, q, march);
      marched = resampleLoop(pair, t, march.spacing, march.tolerance, loop);
    } catch (const NotConverged&) {
    } catch (const Standard_Failure&) {
    }
    if (!marched) {
      failed.push_back(q.p);
      continue;
    }
    loops.push_back(std::move(loop));
    ++rep.marched;
    if (k >= fromOcct) ++rep.gridCurves;
  }
  for (const Vec3& p : failed)
    if (std::none_of(loops.begin(), loops.end(), [&](const Loop& l) { return loopCovers(pair, t, l, p, coverTol); }))
      ++rep.failedMarches;
  // Where the faces touch (tangent at a point), they stay within the march's tolerance of each
  // other on a small disk around the contact, and seeds there march tiny curves: specks, not
  // curves. A loop of radius rho whose normals turn by at most theta across it is a cap of depth
  // about theta rho / 2 (the gap grows as the square of the distance); one no deeper than the
  // tracking tolerance cannot be told from a contact point, and is dropped.
  const double depthTol = 10 * march.tolerance;
  auto speck = [&](const Loop& l) {
    Vec3 c = Vec3::Zero();
    for (const Sample& q : l.samples) c += q.p;
    c /= static_cast<double>(std::max<size_t>(1, l.samples.size()));
    double rho = 0, theta = 0;
    for (const Sample& q : l.samples) {
      rho = std::max(rho, (q.p - c).norm());
      const Vec3 na = pair.a().d1(q.s, t).normal().normalized(), nb = pair.b().d1(q.sh, t).normal().normalized();
      theta = std::max(theta, std::asin(std::min(1.0, na.cross(nb).norm())));
    }
    return rho <= 1e-3 * pair.size() && 0.5 * theta * rho <= depthTol;
  };
  const size_t before = loops.size();
  loops.erase(std::remove_if(loops.begin(), loops.end(), speck), loops.end());
  rep.specks = static_cast<int>(before - loops.size());
  if (report) *report = rep;
  return loops;
}

}  // namespace tracer
