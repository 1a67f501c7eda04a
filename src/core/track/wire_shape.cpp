#include "tracer/track/wire_shape.h"

#include <BRepBuilderAPI_MakeEdge.hxx>
#include <BRepBuilderAPI_MakeWire.hxx>
#include <BRep_Builder.hxx>
#include <Precision.hxx>
#include <Standard_Failure.hxx>
#include <TColStd_Array1OfInteger.hxx>
#include <TColStd_Array1OfReal.hxx>
#include <TColgp_Array1OfPnt.hxx>
#include <TopoDS_Vertex.hxx>
#include <TopoDS_Wire.hxx>
#include <gp_Pnt.hxx>

#include "tracer/core/error.h"
#include "tracer/track/curve_fit.h"

namespace tracer {
namespace {

gp_Pnt pnt(const Vec3& p) { return gp_Pnt(p.x(), p.y(), p.z()); }

// The piece's exact samples joined by straight spans: a degree-1 B-spline through them (points
// closer than OCCT's confusion distance are one), parametrised by chord length. Null with fewer
// than two distinct points.
Handle(Geom_BSplineCurve) polyline(const Loop& loop) {
  std::vector<gp_Pnt> pts;
  for (const Sample& q : loop.samples)
    if (pts.empty() || pts.back().Distance(pnt(q.p)) > 2 * Precision::Confusion()) pts.push_back(pnt(q.p));
  if (loop.closed && pts.size() > 2 && pts.front().Distance(pts.back()) > 2 * Precision::Confusion())
    pts.push_back(pts.front());
  const int n = static_cast<int>(pts.size());
  if (n < 2) return nullptr;
  TColgp_Array1OfPnt poles(1, n);
  TColStd_Array1OfReal knots(1, n);
  TColStd_Array1OfInteger mults(1, n);
  double u = 0;
  for (int i = 1; i <= n; ++i) {
    if (i > 1) u += pts[i - 1].Distance(pts[i - 2]);
    poles(i) = pts[i - 1];
    knots(i) = u;
    mults(i) = (i == 1 || i == n) ? 2 : 1;
  }
  return new Geom_BSplineCurve(poles, knots, mults, 1);
}

}  // namespace

TopoDS_Compound wiresToCompound(const ShapeTrackResult& result, size_t frame, double tolerance, int* loose,
                                int* polylines) {
  BRep_Builder builder;
  TopoDS_Compound compound;
  builder.MakeCompound(compound);
  if (frame >= result.frames.size()) throw InvalidInput("wiresToCompound: frame index out of range");
  const std::vector<PairCurves> curves = result.curves(frame);
  int looseEdges = 0, polylinePieces = 0;
  for (const Wire& w : result.frames[frame].wires) {
    // The pieces' curves, and their first and last points in the wire's order.
    std::vector<Handle(Geom_BSplineCurve)> fitted;
    std::vector<Vec3> starts, ends;
    std::vector<bool> reversed;
    for (const WirePiece& p : w.pieces) {
      Loop copy = (*curves[p.pair].loops)[p.loop];
      Handle(Geom_BSplineCurve) curve;
      try {
        curve = fitLoop(*result.pairGeometry[p.pair], curves[p.pair].sampleTime, copy, tolerance).curve;
      } catch (const Error&) {
      } catch (const Standard_Failure&) {
      }
      if (curve.IsNull()) {
        // No smooth fit within the tolerance (a corner the loop does not mark, a sample next to
        // a singular point): the exact samples joined by straight spans, counted.
        copy = (*curves[p.pair].loops)[p.loop];
        curve = polyline(copy);
        // A piece of no length (the tracker drops such pieces from its frames, so only a
        // result put together by hand has one) is a point of the wire: its neighbours' vertex.
        if (curve.IsNull()) continue;
        ++polylinePieces;
      }
      fitted.push_back(curve);
      reversed.push_back(p.reversed);
      const Vec3 a = copy.samples.front().p, b = copy.samples.back().p;
      starts.push_back(p.reversed ? b : a);
      ends.push_back(p.reversed ? a : b);
    }
    if (fitted.empty()) continue;
    if (fitted.size() == 1 && w.closed) {
      BRepBuilderAPI_MakeEdge edge(fitted[0]);
      if (!edge.IsDone()) throw NotConverged("wiresToCompound: OCCT could not make an edge");
      builder.Add(compound, BRepBuilderAPI_MakeWire(edge.Edge()).Wire());
      continue;
    }
    const size_t n = fitted.size();
    // Vertex k lies between piece k - 1's end and piece k's start (0: the wire's start, n: its
    // end, which is vertex 0 for a closed wire).
    std::vector<TopoDS_Vertex> vertices(n + 1);
    auto vertexAt = [&](const Vec3& x, const Vec3& y) {
      TopoDS_Vertex v;
      builder.MakeVertex(v, pnt(0.5 * (x + y)), std::max(0.5 * (x - y).norm() * 1.01, Precision::Confusion()));
      return v;
    };
    vertices[0] = w.closed ? vertexAt(ends[n - 1], starts[0]) : vertexAt(starts[0], starts[0]);
    for (size_t k = 1; k < n; ++k) vertices[k] = vertexAt(ends[k - 1], starts[k]);
    vertices[n] = w.closed ? vertices[0] : vertexAt(ends[n - 1], ends[n - 1]);
    BRepBuilderAPI_MakeWire wire;
    std::vector<TopoDS_Edge> edges;
    bool ok = true;
    for (size_t k = 0; k < n && ok; ++k) {
      const bool rev = reversed[k];
      const TopoDS_Vertex& first = rev ? vertices[k + 1] : vertices[k];
      const TopoDS_Vertex& last = rev ? vertices[k] : vertices[k + 1];
      BRepBuilderAPI_MakeEdge edge(fitted[k], first, last);
      if (!edge.IsDone()) {
        ok = false;
        break;
      }
      TopoDS_Edge e = edge.Edge();
      if (rev) e.Reverse();
      edges.push_back(e);
      wire.Add(e);
      ok = wire.IsDone();
    }
    if (ok) {
      builder.Add(compound, wire.Wire());
      continue;
    }
    // The pieces loose, as fitted.
    for (const Handle(Geom_BSplineCurve)& c : fitted) {
      BRepBuilderAPI_MakeEdge edge(c);
      if (!edge.IsDone()) throw NotConverged("wiresToCompound: OCCT could not make an edge");
      builder.Add(compound, edge.Edge());
      ++looseEdges;
    }
  }
  if (loose) *loose = looseEdges;
  if (polylines) *polylines = polylinePieces;
  return compound;
}

}  // namespace tracer
