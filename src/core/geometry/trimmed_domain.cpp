#include "tracer/geometry/trimmed_domain.h"

#include <BRepTools_WireExplorer.hxx>
#include <BRep_Tool.hxx>
#include <GeomAPI_ProjectPointOnSurf.hxx>
#include <Geom2d_BSplineCurve.hxx>
#include <Geom_Surface.hxx>
#include <TColStd_Array1OfInteger.hxx>
#include <TColStd_Array1OfReal.hxx>
#include <TColgp_Array1OfPnt2d.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Edge.hxx>
#include <TopoDS_Wire.hxx>
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <functional>

#include "tracer/core/error.h"
#include "tracer/geometry/piecewise_fit.h"
#include "tracer/geometry/surface.h"

namespace tracer {
namespace {

Vec2 toVec(const gp_Pnt2d& p) { return Vec2(p.X(), p.Y()); }
Vec2 toVec(const gp_Vec2d& v) { return Vec2(v.X(), v.Y()); }

double segmentDistance(const Vec2& p, const Vec2& a, const Vec2& b, double& fraction) {
  const Vec2 d = b - a;
  const double l2 = d.squaredNorm();
  fraction = l2 > 0 ? std::clamp((p - a).dot(d) / l2, 0.0, 1.0) : 0.0;
  return (a + fraction * d - p).norm();
}

// Samples c on [w0, w1] so that no chord is farther than `tol` from the curve at its midpoint.
void samplePolygon(const Handle(Geom2d_Curve)& c, double w0, double w1, double tol,
                   std::vector<Vec2>& pts, std::vector<double>& ws) {
  constexpr int kStart = 32, kDepth = 10;
  ws.clear();
  pts.clear();
  auto value = [&](double w) { return toVec(c->Value(w)); };
  std::function<void(double, double, const Vec2&, const Vec2&, int)> refine =
      [&](double a, double b, const Vec2& pa, const Vec2& pb, int depth) {
        const double m = 0.5 * (a + b);
        const Vec2 pm = value(m);
        double f;
        if (depth < kDepth && segmentDistance(pm, pa, pb, f) > tol) {
          refine(a, m, pa, pm, depth + 1);
          refine(m, b, pm, pb, depth + 1);
          return;
        }
        ws.push_back(b);
        pts.push_back(pb);
      };
  ws.push_back(w0);
  pts.push_back(value(w0));
  for (int i = 0; i < kStart; ++i) {
    const double a = w0 + (w1 - w0) * i / kStart, b = w0 + (w1 - w0) * (i + 1) / kStart;
    refine(a, b, value(a), value(b), 0);
  }
}

// The face's pcurve of `edge`, in the parameters of surface's B-spline. For a B-spline or
// plane face that is the pcurve itself; otherwise points of the face's own surface are
// located on the B-spline and fitted.
Handle(Geom2d_Curve) pcurveOnBSpline(const TopoDS_Edge& edge, const TopoDS_Face& face,
                                     const Surface& surface, bool identity, double& w0,
                                     double& w1) {
  Handle(Geom2d_Curve) pc = BRep_Tool::CurveOnSurface(edge, face, w0, w1);
  if (pc.IsNull()) throw InvalidInput("Surface: an edge of the face has no curve on the face");
  if (identity) return pc;
  const Handle(Geom_Surface) own = BRep_Tool::Surface(face);
  const ParamBox& box = surface.box();
  GeomAPI_ProjectPointOnSurf project;
  project.Init(surface.bspline(), box.u0, box.u1, box.v0, box.v1);
  // The B-spline's parameters of the face's own surface point at its parameters uv.
  const auto gaussNewton = [&](Vec2& s, const Vec3& q, int iterations) {
    for (int it = 0; it < iterations; ++it) {
      const SurfaceD1 d = surface.d1(s);
      Eigen::Matrix<double, 3, 2> J;
      J << d.du, d.dv;
      const Vec2 step = (J.transpose() * J).ldlt().solve(J.transpose() * (q - d.p));
      if (!step.allFinite()) return;
      s += step;
      for (int dir = 0; dir < 2; ++dir)
        if (!surface.periodic(dir)) s[dir] = std::clamp(s[dir], box.lower(dir), box.upper(dir));
    }
  };
  const double located3d = 1e-10 * surface.size();
  const auto locatedAt = [&](const gp_Pnt2d& uv) {
    const gp_Pnt target = own->Value(uv.X(), uv.Y());
    const Vec3 q(target.X(), target.Y(), target.Z());
    // The conversion to a B-spline keeps the box and reparametrises each direction mildly, so
    // Gauss-Newton from the own parameters mostly lands at once; OCCT's projection (slow: it
    // grids the surface) only where it does not.
    Vec2 s(std::clamp(uv.X(), box.u0, box.u1), std::clamp(uv.Y(), box.v0, box.v1));
    gaussNewton(s, q, 12);
    if (!((surface.point(s) - q).norm() <= located3d)) {
      project.Perform(target);
      if (!project.IsDone() || project.NbPoints() == 0)
        throw DegenerateGeometry("Surface: a trimming curve cannot be located on the face's B-spline");
      double u, v;
      project.LowerDistanceParameters(u, v);
      s = Vec2(u, v);
      gaussNewton(s, q, 4);  // to full precision (the projection stops at its own tolerance)
    }
    // On a periodic direction the projection may land a period away (on the seam, either
    // side): the conversion keeps the box's ends, so the right value is the one nearest to
    // the face's own parameter.
    for (int dir = 0; dir < 2; ++dir) {
      if (!surface.periodic(dir)) continue;
      const double p = surface.period(dir), ownValue = dir == 0 ? uv.X() : uv.Y();
      s[dir] -= p * std::round((s[dir] - ownValue) / p);
    }
    return s;
  };
  // On a pole row of the B-spline (a sphere's pole) the other parameter is arbitrary, and the
  // projection picks any, so that an edge running from the pole (or the degenerate edge along
  // it) would jump there. The conversion to the B-spline keeps the directions of the face's own
  // parameters and changes the angle along the pole row only as a function of itself, so that
  // parameter is the one of the own surface's point a little off the pole (1e-4 of the box
  // inward, where the projection fixes it to within rounding over that distance).
  const auto located = [&](double w) {
    const gp_Pnt2d uv = pc->Value(w);
    Vec2 s = locatedAt(uv);
    for (int dir = 0; dir < 2; ++dir)
      for (int end = 0; end < 2; ++end) {
        const double bound = end == 0 ? box.lower(dir) : box.upper(dir);
        if (!surface.pole(dir, end) || std::abs(s[dir] - bound) > 1e-7 * box.extent(dir)) continue;
        gp_Pnt2d off = uv;
        const double shift = (end == 0 ? 1 : -1) * 1e-4 * box.extent(dir);
        if (dir == 0) off.SetX(uv.X() + shift);
        else off.SetY(uv.Y() + shift);
        s[1 - dir] = locatedAt(off)[1 - dir];
      }
    Eigen::VectorXd r(2);
    r << s.x(), s.y();
    return r;
  };
  const double tol = 1e-11 * std::max(box.extent(0), box.extent(1));
  const std::vector<BezierPiece> pieces = fitPiecewise(located, w0, w1, Eigen::Vector2d::Constant(tol));
  // One C0 B-spline of the pieces: interior knots of multiplicity `degree`.
  const int d = static_cast<int>(pieces.front().poles.rows()) - 1;
  const int np = static_cast<int>(pieces.size());
  TColgp_Array1OfPnt2d poles(1, np * d + 1);
  TColStd_Array1OfReal knots(1, np + 1);
  TColStd_Array1OfInteger mults(1, np + 1);
  for (int i = 0; i < np; ++i) {
    for (int j = 0; j < d; ++j) poles.SetValue(i * d + j + 1, gp_Pnt2d(pieces[i].poles(j, 0), pieces[i].poles(j, 1)));
    knots.SetValue(i + 1, pieces[i].a);
    mults.SetValue(i + 1, i == 0 ? d + 1 : d);
  }
  poles.SetValue(np * d + 1, gp_Pnt2d(pieces.back().poles(d, 0), pieces.back().poles(d, 1)));
  knots.SetValue(np + 1, pieces.back().b);
  mults.SetValue(np + 1, d + 1);
  return new Geom2d_BSplineCurve(poles, knots, mults, d);
}

}  // namespace

double TrimEdge::wrapParameter(double w) const {
  if (!closed) return w;
  const double p = w1 - w0;
  return w0 + (w - w0) - p * std::floor((w - w0) / p);
}

Vec2 TrimEdge::point(double w) const { return toVec(curve->Value(wrapParameter(w))); }

Vec2 TrimEdge::tangent(double w) const {
  gp_Pnt2d p;
  gp_Vec2d d;
  curve->D1(wrapParameter(w), p, d);
  return toVec(d);
}

Vec2 TrimEdge::second(double w) const {
  gp_Pnt2d p;
  gp_Vec2d d1, d2;
  curve->D2(wrapParameter(w), p, d1, d2);
  return toVec(d2);
}

Vec2 TrimEdge::inward(double w) const {
  const Vec2 t = tangent(w).normalized();
  return side * Vec2(-t.y(), t.x());
}

double TrimEdge::project(const Vec2& s) const {
  // Start from the nearest polygon point.
  double best = 1e300, w = w0;
  for (size_t i = 0; i + 1 < polygon.size(); ++i) {
    double f;
    const double d = segmentDistance(s, polygon[i], polygon[i + 1], f);
    if (d < best) {
      best = d;
      w = polygonW[i] + f * (polygonW[i + 1] - polygonW[i]);
    }
  }
  return projectFrom(s, w);
}

double TrimEdge::projectFrom(const Vec2& s, double w) const {
  // Newton on (c(w) - s) . c'(w) = 0.
  for (int it = 0; it < 12; ++it) {
    gp_Pnt2d p;
    gp_Vec2d d1, d2;
    curve->D2(wrapParameter(w), p, d1, d2);
    const Vec2 r = toVec(p) - s, c1 = toVec(d1), c2 = toVec(d2);
    const double f = r.dot(c1), df = c1.squaredNorm() + r.dot(c2);
    if (!(df > 0)) break;
    const double step = f / df;
    w -= step;
    if (!closed) w = std::clamp(w, w0, w1);
    if (std::abs(step) <= 1e-15 * (std::abs(w) + (w1 - w0))) break;
  }
  return closed ? wrapParameter(w) : w;
}

TrimmedDomain::TrimmedDomain(const TopoDS_Face& face, const Surface& surface) {
  const ParamBox& box = surface.box();
  for (int dir = 0; dir < 2; ++dir) {
    periods_[dir] = surface.periodic(dir) ? surface.period(dir) : 0;
    lower_[dir] = box.lower(dir);
  }
  const double diag = std::hypot(box.extent(0), box.extent(1));
  // Polygons within 1e-5 of the diagonal; nearer than the band, the exact edge decides.
  const double chordTol = 1e-5 * diag;
  band_ = 4 * chordTol;
  onEdge_ = 1e-12 * diag;

  // Do the face's pcurves live in the B-spline's parameters? (B-spline and plane faces.)
  bool identity = true;
  {
    const Handle(Geom_Surface) own = BRep_Tool::Surface(face);
    for (TopExp_Explorer it(face, TopAbs_EDGE); it.More() && identity; it.Next()) {
      double f, l;
      const Handle(Geom2d_Curve) pc = BRep_Tool::CurveOnSurface(TopoDS::Edge(it.Current()), face, f, l);
      if (pc.IsNull()) continue;
      for (int k = 0; k <= 8 && identity; ++k) {
        const gp_Pnt2d uv = pc->Value(f + (l - f) * k / 8);
        const gp_Pnt a = own->Value(uv.X(), uv.Y());
        const Vec3 b = surface.point(Vec2(uv.X(), uv.Y()));
        identity = (Vec3(a.X(), a.Y(), a.Z()) - b).norm() <= 1e-9 * surface.size();
      }
    }
  }

  TopTools_IndexedMapOfShape numbering;
  TopExp::MapShapes(face, TopAbs_EDGE, numbering);
  struct Occurrence {
    int edge = -1;  // into edges_, -1 for a seam or degenerate edge
    double start = 0, end = 0;  // parameters where the wire enters and leaves it
  };
  for (TopExp_Explorer wires(face, TopAbs_WIRE); wires.More(); wires.Next()) {
    const TopoDS_Wire wire = TopoDS::Wire(wires.Current());
    std::vector<Occurrence> order;
    for (BRepTools_WireExplorer it(wire, face); it.More(); it.Next()) {
      const TopoDS_Edge edge = it.Current();
      double w0, w1;
      const Handle(Geom2d_Curve) pc = pcurveOnBSpline(edge, face, surface, identity, w0, w1);
      const bool forward = edge.Orientation() != TopAbs_REVERSED;
      Occurrence occ;
      occ.start = forward ? w0 : w1;
      occ.end = forward ? w1 : w0;
      std::vector<Vec2> pts;
      std::vector<double> ws;
      samplePolygon(pc, w0, w1, chordTol, pts, ws);
      rings_.push_back(pts);
      const bool boundary = !BRep_Tool::Degenerated(edge) && !BRep_Tool::IsClosed(edge, face) &&
                            edge.Orientation() != TopAbs_INTERNAL &&
                            edge.Orientation() != TopAbs_EXTERNAL;
      if (boundary) {
        TrimEdge e;
        e.curve = pc;
        e.w0 = w0;
        e.w1 = w1;
        e.name = "edge" + std::to_string(numbering.FindIndex(edge));
        e.polygon = std::move(pts);
        e.polygonW = std::move(ws);
        e.boxLo = e.boxHi = e.polygon.front();
        for (const Vec2& q : e.polygon) {
          e.boxLo = e.boxLo.cwiseMin(q);
          e.boxHi = e.boxHi.cwiseMax(q);
        }
        for (size_t j = 0; j + 1 < e.polygon.size(); j += TrimEdge::kChunk) {
          Vec2 lo = e.polygon[j], hi = e.polygon[j];
          for (size_t i = j + 1; i <= std::min(j + TrimEdge::kChunk, e.polygon.size() - 1); ++i) {
            lo = lo.cwiseMin(e.polygon[i]);
            hi = hi.cwiseMax(e.polygon[i]);
          }
          e.chunkLo.push_back(lo);
          e.chunkHi.push_back(hi);
        }
        occ.edge = static_cast<int>(edges_.size());
        edges_.push_back(std::move(e));
      }
      order.push_back(occ);
    }
    // An edge that closes its wire alone (a circular hole) has no vertex: its parameter wraps.
    if (order.size() == 1 && order[0].edge >= 0) edges_[order[0].edge].closed = true;
    for (size_t i = 0; order.size() > 1 && i < order.size(); ++i) {
      const Occurrence& a = order[i];
      const Occurrence& b = order[(i + 1) % order.size()];
      if (a.edge < 0 || b.edge < 0 || a.edge == b.edge) continue;
      TrimVertex v;
      v.edges[0] = a.edge;
      v.edges[1] = b.edge;
      v.w[0] = a.end;
      v.w[1] = b.start;
      v.s = edges_[b.edge].point(b.start);
      vertices_.push_back(v);
    }
  }
  buildBands();
  // Which side of each edge the domain is on, from the parity test a little off its middle.
  // Edges with the domain on both sides (inside the face) are no boundary.
  std::vector<TrimEdge> kept;
  std::vector<int> renumber(edges_.size(), -1);
  const double eps = std::max(20 * band_, 1e-6 * diag);
  for (size_t k = 0; k < edges_.size(); ++k) {
    TrimEdge& e = edges_[k];
    const double w = 0.5 * (e.w0 + e.w1);
    const Vec2 t = e.tangent(w);
    if (!(t.norm() > 0)) continue;
    const Vec2 left = Vec2(-t.y(), t.x()).normalized();
    const bool inLeft = parityInside(e.point(w) + eps * left);
    const bool inRight = parityInside(e.point(w) - eps * left);
    if (inLeft == inRight) continue;
    e.side = inLeft ? 1 : -1;
    renumber[k] = static_cast<int>(kept.size());
    kept.push_back(e);
  }
  edges_.swap(kept);
  std::vector<TrimVertex> vs;
  for (TrimVertex v : vertices_) {
    v.edges[0] = renumber[v.edges[0]];
    v.edges[1] = renumber[v.edges[1]];
    if (v.edges[0] >= 0 && v.edges[1] >= 0) vs.push_back(v);
  }
  vertices_.swap(vs);
}

void TrimmedDomain::buildBands() {
  double lo = 1e300, hi = -1e300;
  size_t sides = 0;
  for (const std::vector<Vec2>& ring : rings_)
    for (const Vec2& p : ring) {
      lo = std::min(lo, p.y());
      hi = std::max(hi, p.y());
      ++sides;
    }
  // About 8 sides a band on an even spread.
  const int count = static_cast<int>(std::clamp<size_t>(sides / 8, 1, 4096));
  bandLo_ = lo;
  bandStep_ = hi > lo ? (hi - lo) / count : 1.0;
  bands_.assign(count, {});
  for (const std::vector<Vec2>& ring : rings_)
    for (size_t i = 0; i + 1 < ring.size(); ++i) {
      const Vec2& p = ring[i];
      const Vec2& q = ring[i + 1];
      const int b0 = bandOf(std::min(p.y(), q.y())), b1 = bandOf(std::max(p.y(), q.y()));
      for (int b = b0; b <= b1; ++b) bands_[b].emplace_back(p, q);
    }
}

int TrimmedDomain::bandOf(double y) const {
  // Monotone in y: a side from y0 to y1 lies in every band from bandOf(y0) to bandOf(y1), the band
  // of any y between them included.
  const double f = std::floor((y - bandLo_) / bandStep_);
  return static_cast<int>(std::clamp(f, 0.0, static_cast<double>(bands_.size() - 1)));
}

bool TrimmedDomain::parityInside(const Vec2& s) const {
  bool inside = false;
  if (bands_.empty() || !std::isfinite(s.y())) return false;
  for (const auto& [p, q] : bands_[bandOf(s.y())]) {
    if ((p.y() > s.y()) == (q.y() > s.y())) continue;
    const double x = p.x() + (s.y() - p.y()) * (q.x() - p.x()) / (q.y() - p.y());
    if (x > s.x()) inside = !inside;
  }
  return inside;
}

int TrimmedDomain::nearestPolygon(const Vec2& s, double& w, double& distance) const {
  int best = -1;
  distance = 1e300;
  for (size_t k = 0; k < edges_.size(); ++k) {
    const TrimEdge& e = edges_[k];
    // The polygon's box is no nearer than the best so far: skip it.
    const Vec2 outside = (e.boxLo - s).cwiseMax(s - e.boxHi).cwiseMax(Vec2::Zero());
    if (outside.norm() >= distance) continue;
    // The same sides in the same order, a run skipped as the edge is when its box is no nearer.
    for (size_t c = 0; c < e.chunkLo.size(); ++c) {
      const Vec2 off = (e.chunkLo[c] - s).cwiseMax(s - e.chunkHi[c]).cwiseMax(Vec2::Zero());
      if (off.norm() >= distance) continue;
      const size_t end = std::min((c + 1) * TrimEdge::kChunk, e.polygon.size() - 1);
      for (size_t i = c * TrimEdge::kChunk; i < end; ++i) {
        double f;
        const double d = segmentDistance(s, e.polygon[i], e.polygon[i + 1], f);
        if (d < distance) {
          distance = d;
          best = static_cast<int>(k);
          w = e.polygonW[i] + f * (e.polygonW[i + 1] - e.polygonW[i]);
        }
      }
    }
  }
  return best;
}

int TrimmedDomain::nearestEdge(const Vec2& s, double& w, double& distance) const {
  const int best = nearestPolygon(s, w, distance);
  if (best < 0) return best;
  w = edges_[best].projectFrom(s, w);
  distance = (edges_[best].point(w) - s).norm();
  return best;
}

bool TrimmedDomain::contains(const Vec2& s, double slack) const {
  Vec2 r = s;
  for (int dir = 0; dir < 2; ++dir) {
    if (periods_[dir] <= 0) continue;
    const double p = periods_[dir];
    r[dir] = lower_[dir] + (r[dir] - lower_[dir]) - p * std::floor((r[dir] - lower_[dir]) / p);
  }
  double w, d;
  const int k = nearestPolygon(r, w, d);
  if (k < 0 || d > band_ + slack) return parityInside(r);
  const TrimEdge& e = edges_[k];
  w = e.projectFrom(r, w);
  if ((e.point(w) - r).norm() <= slack + onEdge_) return true;
  // Near a vertex the nearest point's normal does not tell the side of a corner.
  const double span = e.w1 - e.w0;
  if (!e.closed && (w <= e.w0 + 1e-9 * span || w >= e.w1 - 1e-9 * span)) return parityInside(r);
  return (r - e.point(w)).dot(e.inward(w)) >= -slack;
}

std::vector<TrimmedDomain::ChordCrossing> TrimmedDomain::chordCrossings(const Vec2& a,
                                                                        const Vec2& b) const {
  std::vector<ChordCrossing> out;
  const Vec2 d = b - a;
  for (size_t k = 0; k < edges_.size(); ++k) {
    const TrimEdge& e = edges_[k];
    ChordCrossing best;
    best.fraction = 2;
    for (size_t i = 0; i + 1 < e.polygon.size(); ++i) {
      const Vec2 p = e.polygon[i], q = e.polygon[i + 1], g = q - p;
      const double den = d.x() * g.y() - d.y() * g.x();
      if (den == 0) continue;
      const Vec2 ap = p - a;
      const double f = (ap.x() * g.y() - ap.y() * g.x()) / den;  // along the chord
      const double h = (ap.x() * d.y() - ap.y() * d.x()) / den;  // along the polygon side
      if (f < 0 || f > 1 || h < 0 || h > 1 || f >= best.fraction) continue;
      best.edge = static_cast<int>(k);
      best.fraction = f;
      best.w = e.polygonW[i] + h * (e.polygonW[i + 1] - e.polygonW[i]);
    }
    if (best.edge >= 0) out.push_back(best);
  }
  std::sort(out.begin(), out.end(),
            [](const ChordCrossing& x, const ChordCrossing& y) { return x.fraction < y.fraction; });
  return out;
}

}  // namespace tracer
