#include "tracer/track/curve_fit.h"

#include <BRepBuilderAPI_MakeEdge.hxx>
#include <TopoDS_Edge.hxx>
#include <BRepTools.hxx>
#include <BRep_Builder.hxx>
#include <GeomAPI_Interpolate.hxx>
#include <TColStd_HArray1OfBoolean.hxx>
#include <TColStd_HArray1OfReal.hxx>
#include <TColgp_Array1OfVec.hxx>
#include <TColgp_HArray1OfPnt.hxx>

#include <algorithm>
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

TopoDS_Compound loopsToCompound(const IntersectionPair& pair, double t, const std::vector<Loop>& loops,
                                double tolerance) {
  BRep_Builder builder;
  TopoDS_Compound compound;
  builder.MakeCompound(compound);
  for (const Loop& l : loops) {
    Loop copy = l;
    const CurveFit fit = fitLoop(pair, t, copy, tolerance);
    BRepBuilderAPI_MakeEdge edge(fit.curve);
    if (!edge.IsDone()) throw NotConverged("loopsToCompound: OCCT could not make an edge");
    builder.Add(compound, edge.Edge());
  }
  return compound;
}

std::string toBrepString(const TopoDS_Shape& shape) {
  std::ostringstream out;
  BRepTools::Write(shape, out);
  return out.str();
}

}  // namespace tracer
