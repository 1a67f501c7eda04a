#include "tracer/track/curve_fit.h"

#include <BRepBuilderAPI_MakeEdge.hxx>
#include <Precision.hxx>
#include <Standard_Failure.hxx>
#include <TopoDS_Edge.hxx>
#include <BRepTools.hxx>
#include <BRep_Builder.hxx>
#include <GeomAPI_Interpolate.hxx>
#include <TColStd_HArray1OfBoolean.hxx>
#include <TColStd_HArray1OfReal.hxx>
#include <TColgp_Array1OfVec.hxx>
#include <TColgp_HArray1OfPnt.hxx>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "tracer/core/error.h"

namespace tracer {
namespace {

Handle(Geom_BSplineCurve) interpolate(const Loop& loop, std::vector<double>& params) {
  const auto& q = loop.samples;
  const int n = static_cast<int>(q.size());
  Handle(TColgp_HArray1OfPnt) pts = new TColgp_HArray1OfPnt(1, n);
  for (int i = 0; i < n; ++i) pts->SetValue(i + 1, gp_Pnt(q[i].p.x(), q[i].p.y(), q[i].p.z()));
  const int np = loop.closed ? n + 1 : n;
  params.assign(np, 0.0);
  for (int i = 1; i < np; ++i) params[i] = params[i - 1] + (q[i % n].p - q[i - 1].p).norm();
  Handle(TColStd_HArray1OfReal) par = new TColStd_HArray1OfReal(1, np);
  for (int i = 0; i < np; ++i) par->SetValue(i + 1, params[i]);
  GeomAPI_Interpolate interp(pts, par, loop.closed, 1e-14);
  // The exact unit tangents N x N^ are known at every sample; with chord-length parameters
  // (close to arc length) they are the derivatives, and Hermite data needs far fewer samples
  // than points alone for the same accuracy.
  TColgp_Array1OfVec tangents(1, n);
  Handle(TColStd_HArray1OfBoolean) flags = new TColStd_HArray1OfBoolean(1, n);
  for (int i = 0; i < n; ++i) {
    const Vec3 along = q[std::min(i + 1, n - 1)].p - q[std::max(i - 1, 0)].p;
    const Vec3 t = q[i].tangent.dot(along) < 0 ? -q[i].tangent : q[i].tangent;
    const bool known = t.norm() > 0.5;
    tangents(i + 1) = gp_Vec(t.x(), t.y(), t.z());
    flags->SetValue(i + 1, known);
  }
  interp.Load(tangents, flags, false);
  interp.Perform();
  if (!interp.IsDone()) throw NotConverged("fitLoop: OCCT's GeomAPI_Interpolate failed");
  return interp.Curve();
}

}  // namespace

CurveFit fitLoop(const IntersectionPair& pair, double t, Loop& loop, double tolerance) {
  if (loop.samples.size() < 2) throw InvalidInput("fitLoop: a curve needs at least two samples");
  CurveFit fit;
  for (int round = 0; round < 12; ++round) {
    // Samples closer than a few tolerances (a march's last step onto its start, a bridge end
    // next to a cut end) are one point: an interpolation span that short only makes a kink.
    {
      auto& q = loop.samples;
      std::vector<Sample> kept;
      for (const Sample& s : q)
        if (kept.empty() || (s.p - kept.back().p).norm() > 50 * tolerance) kept.push_back(s);
      if (loop.closed && kept.size() > 2 && (kept.back().p - kept.front().p).norm() <= 50 * tolerance)
        kept.pop_back();
      if (kept.size() >= 2) q.swap(kept);
    }
    std::vector<double> params;
    fit.curve = interpolate(loop, params);
    fit.maxDeviation = 0;
    std::vector<Sample> out;
    const auto& q = loop.samples;
    const size_t n = q.size();
    bool added = false;
    for (size_t i = 0; i < n; ++i) {
      out.push_back(q[i]);
      if (!loop.closed && i + 1 == n) break;
      const Sample& a = q[i];
      const Sample& b = q[(i + 1) % n];
      // Check inside the span at a quarter, half and three quarters: with tangents imposed the
      // largest error is not always at the midpoint. Insert the worst exact point, if any.
      Sample worst;
      double worstDev = 0;
      for (double f : {0.25, 0.5, 0.75}) {
        const double tau = params[i] + f * (params[i + 1] - params[i]);
        gp_Pnt c;
        gp_Vec d;
        fit.curve->D1(tau, c, d);
        const Vec3 cp(c.X(), c.Y(), c.Z()), cd(d.X(), d.Y(), d.Z());
        Sample m = pair.between(a, b, f, t);
        if (!pair.refineOnPlane(m, t, cp, cd, 0.01 * tolerance, 20).converged)
          throw NotConverged("fitLoop: no exact intersection point near a fitted span");
        const double dev = (m.p - cp).norm();
        fit.maxDeviation = std::max(fit.maxDeviation, dev);
        if (dev > worstDev) {
          worstDev = dev;
          worst = m;
        }
      }
      // A margin below the tolerance covers the parts of the span between the checks.
      if (worstDev > 0.8 * tolerance) {
        out.push_back(worst);
        added = true;
        ++fit.samplesAdded;
      }
    }
    if (!added) return fit;
    loop.samples.swap(out);
  }
  throw NotConverged("fitLoop: the fitted curve did not reach the tolerance");
}

namespace {

// True if the span between two consecutive samples holds an exact intersection point near the
// chord's middle, found on the chord's normal plane: false at a singular span (the curve turns
// a corner there, or the surfaces are tangent) where no smooth fit can pass.
bool spanIsRegular(const IntersectionPair& pair, double t, const Sample& a, const Sample& b, double tolerance) {
  Sample m = pair.between(a, b, 0.5, t);
  const Vec3 mid = 0.5 * (a.p + b.p);
  const Vec3 along = b.p - a.p;
  if (along.norm() <= 0) return true;
  return pair.refineOnPlane(m, t, mid, along, 0.01 * tolerance, 20).converged;
}

// The exact samples joined by straight edges; samples closer than OCCT's confusion distance
// are one vertex (an edge between them would be degenerate, without geometry).
void addPolyline(BRep_Builder& builder, TopoDS_Compound& compound, const std::vector<Vec3>& pts) {
  std::vector<gp_Pnt> kept;
  for (const Vec3& p : pts) {
    const gp_Pnt q(p.x(), p.y(), p.z());
    if (kept.empty() || kept.back().Distance(q) > 2 * Precision::Confusion()) kept.push_back(q);
  }
  if (kept.size() < 2) return;
  for (size_t i = 0; i + 1 < kept.size(); ++i) {
    BRepBuilderAPI_MakeEdge edge(kept[i], kept[i + 1]);
    if (edge.IsDone()) builder.Add(compound, edge.Edge());
  }
}

// Adds fitLoop's curve through `loop` as one edge; false (nothing added) where the fit fails.
bool addFitted(const IntersectionPair& pair, double t, Loop& loop, double tolerance, BRep_Builder& builder,
               TopoDS_Compound& compound) {
  try {
    const CurveFit fit = fitLoop(pair, t, loop, tolerance);
    BRepBuilderAPI_MakeEdge edge(fit.curve);
    if (!edge.IsDone()) return false;
    builder.Add(compound, edge.Edge());
    return true;
  } catch (const std::exception&) {
  } catch (const Standard_Failure&) {
  }
  return false;
}

// A loop that fitLoop could not fit whole: cut at its corners (samples where the chords turn by
// more than 45 degrees: a cone's apex, a node) and at its singular spans; each smooth run is
// fitted alone with its end tangents left free (a polyline if even that fails), each singular
// span is a segment between its two exact samples.
void addPiecewise(const IntersectionPair& pair, double t, const Loop& loop, double tolerance,
                  BRep_Builder& builder, TopoDS_Compound& compound, CompoundReport& rep) {
  // Samples closer than a few tolerances are one (the march crowds them near a singular point).
  std::vector<Sample> q;
  for (const Sample& s : loop.samples)
    if (q.empty() || (s.p - q.back().p).norm() > 50 * tolerance) q.push_back(s);
  if (loop.closed && q.size() > 2 && (q.back().p - q.front().p).norm() <= 50 * tolerance) q.pop_back();
  const size_t n = q.size();
  if (n < 2) return;
  const bool closed = loop.closed && n > 2;
  const size_t spans = closed ? n : n - 1;
  std::vector<bool> regular(spans), corner(n, false);
  for (size_t i = 0; i < spans; ++i) regular[i] = spanIsRegular(pair, t, q[i], q[(i + 1) % n], tolerance);
  for (size_t i = 0; i < n; ++i) {
    if (!closed && (i == 0 || i + 1 == n)) continue;
    const Vec3 in = q[i].p - q[(i + n - 1) % n].p, out = q[(i + 1) % n].p - q[i].p;
    corner[i] = in.dot(out) < std::cos(M_PI / 4) * in.norm() * out.norm();
  }
  auto polyline = [&](const std::vector<Sample>& run) {
    ++rep.polylines;
    std::vector<Vec3> pts;
    for (const Sample& s : run) pts.push_back(s.p);
    addPolyline(builder, compound, pts);
  };
  auto fitRun = [&](std::vector<Sample> run, bool freeStart, bool freeEnd) {
    if (run.size() < 2) return;
    if (freeStart) run.front().tangent = Vec3::Zero();  // no tangent at a corner: let the fit choose
    if (freeEnd) run.back().tangent = Vec3::Zero();
    Loop piece;
    piece.closed = false;
    piece.samples = run;
    if (!addFitted(pair, t, piece, tolerance, builder, compound)) polyline(run);
  };
  auto isCut = [&](size_t i) { return corner[i] || !regular[i] || !regular[(i + n - 1) % n]; };
  // Closed loops are walked from a cut; one without any cut cannot be helped by cutting.
  size_t start = 0;
  if (closed) {
    while (start < n && !isCut(start)) ++start;
    if (start == n) {
      std::vector<Sample> all = q;
      all.push_back(q.front());
      polyline(all);
      return;
    }
  }
  std::vector<Sample> run{q[start]};
  bool freeStart = corner[start];
  for (size_t k = 0; k < spans; ++k) {
    const size_t i = (start + k) % n, j = (i + 1) % n;
    if (!regular[i]) {
      fitRun(run, freeStart, false);
      addPolyline(builder, compound, {q[i].p, q[j].p});
      run.assign(1, q[j]);
      freeStart = corner[j];
      continue;
    }
    run.push_back(q[j]);
    if (corner[j]) {
      fitRun(run, freeStart, true);
      run.assign(1, q[j]);
      freeStart = true;
    }
  }
  fitRun(run, freeStart, false);
}

}  // namespace

TopoDS_Compound loopsToCompound(const IntersectionPair& pair, double t, const std::vector<Loop>& loops,
                                double tolerance, CompoundReport* report) {
  BRep_Builder builder;
  TopoDS_Compound compound;
  builder.MakeCompound(compound);
  CompoundReport rep;
  for (const Loop& l : loops) {
    if (l.samples.size() < 2) continue;
    ++rep.loops;
    Loop copy = l;
    if (addFitted(pair, t, copy, tolerance, builder, compound)) continue;
    ++rep.piecewise;
    addPiecewise(pair, t, l, tolerance, builder, compound, rep);
  }
  if (report) *report = rep;
  return compound;
}

std::string toBrepString(const TopoDS_Shape& shape) {
  std::ostringstream out;
  BRepTools::Write(shape, out);
  return out.str();
}

}  // namespace tracer
