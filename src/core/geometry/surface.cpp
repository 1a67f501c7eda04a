#include "tracer/geometry/surface.h"

#include <BRepTools.hxx>
#include <BRep_Builder.hxx>
#include <BRep_Tool.hxx>
#include <Geom2d_Curve.hxx>
#include <GeomConvert.hxx>
#include <GeomLib_Tool.hxx>
#include <Geom_RectangularTrimmedSurface.hxx>
#include <Precision.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Edge.hxx>
#include <TopoDS_Shape.hxx>
#include <Standard_Failure.hxx>
#include <cmath>
#include <gp_Pnt.hxx>
#include <gp_Vec.hxx>
#include <sstream>

#include "tracer/core/error.h"

namespace tracer {
namespace {

// True if the first and last pole rows across direction dir (u: rows of constant u index) are
// the same poles with the same weights, to rounding: the B-spline (clamped: its ends
// interpolate those rows) then closes on itself, and dropping the last row of a periodic
// B-spline on the same knots leaves every point where it was (Geom_BSplineSurface::SetUPeriodic).
// Stricter than OCCT's IsUClosed (poles within Precision::Confusion, 1e-7 absolute).
bool closesOnItself(const Handle(Geom_BSplineSurface)& s, int dir) {
  const int nu = s->NbUPoles(), nv = s->NbVPoles();
  const int n = dir == 0 ? nv : nu;
  double size = 0;
  for (int i = 1; i <= nu; ++i)
    for (int j = 1; j <= nv; ++j) size = std::max(size, s->Pole(i, j).XYZ().Modulus());
  const double tol = 1e-12 * std::max(size, 1e-300);
  for (int k = 1; k <= n; ++k) {
    const int i0 = dir == 0 ? 1 : k, j0 = dir == 0 ? k : 1;
    const int i1 = dir == 0 ? nu : k, j1 = dir == 0 ? k : nv;
    if (s->Pole(i0, j0).Distance(s->Pole(i1, j1)) > tol) return false;
    if (std::abs(s->Weight(i0, j0) - s->Weight(i1, j1)) > 1e-12 * s->Weight(i0, j0)) return false;
  }
  // Clamped ends (the end knots of full multiplicity): the surface interpolates the end rows;
  // and poles enough that the periodic B-spline (one row fewer) still has degree + 1.
  const int deg = dir == 0 ? s->UDegree() : s->VDegree();
  if ((dir == 0 ? nu : nv) < deg + 2) return false;
  const int first = dir == 0 ? s->UMultiplicity(1) : s->VMultiplicity(1);
  const int last = dir == 0 ? s->UMultiplicity(s->NbUKnots()) : s->VMultiplicity(s->NbVKnots());
  return first == deg + 1 && last == deg + 1;
}

// Converts any OCCT surface restricted to [u0,u1] x [v0,v1] to an exact B-spline, keeping
// full periods periodic so that loops may cross the seam.
Handle(Geom_BSplineSurface) toBSpline(const Handle(Geom_Surface)& surface, ParamBox& box) {
  constexpr double kPeriodTol = 1e-9;
  const bool fullU = surface->IsUPeriodic() &&
                     std::abs(box.extent(0) - surface->UPeriod()) < kPeriodTol * surface->UPeriod();
  const bool fullV = surface->IsVPeriodic() &&
                     std::abs(box.extent(1) - surface->VPeriod()) < kPeriodTol * surface->VPeriod();

  Handle(Geom_BSplineSurface) result = Handle(Geom_BSplineSurface)::DownCast(surface);
  if (!result.IsNull()) {
    result = Handle(Geom_BSplineSurface)::DownCast(result->Copy());
    // A B-spline face may be a sub-patch of its surface, possibly across a periodic seam:
    // cut the surface to the face (a full period stays periodic, on the surface's own bounds).
    double su0, su1, sv0, sv1;
    result->Bounds(su0, su1, sv0, sv1);
    const bool cutU = !fullU && (box.u0 > su0 || box.u1 < su1 || result->IsUPeriodic());
    const bool cutV = !fullV && (box.v0 > sv0 || box.v1 < sv1 || result->IsVPeriodic());
    if (cutU || cutV) {
      result->Segment(cutU ? box.u0 : su0, cutU ? box.u1 : su1, cutV ? box.v0 : sv0, cutV ? box.v1 : sv1);
    }
    // A clamped B-spline that closes on itself (a surface of revolution built over a
    // non-periodic circle) has a seam, not two boundaries: made periodic, exactly the same
    // surface, so that curves cross it as they cross an analytic face's seam.
    // Unclamped ends (knots beyond the bounds, as FreeCAD's setNotPeriodic leaves a circle):
    // clamped first, the same surface on its bounds, so that its end rows are its edges.
    const bool clampedU = result->IsUPeriodic() || (result->UMultiplicity(1) == result->UDegree() + 1 &&
                                                    result->UMultiplicity(result->NbUKnots()) == result->UDegree() + 1);
    const bool clampedV = result->IsVPeriodic() || (result->VMultiplicity(1) == result->VDegree() + 1 &&
                                                    result->VMultiplicity(result->NbVKnots()) == result->VDegree() + 1);
    if (!clampedU || !clampedV) {
      double u0, u1, v0, v1;
      result->Bounds(u0, u1, v0, v1);
      Handle(Geom_BSplineSurface) clamped = Handle(Geom_BSplineSurface)::DownCast(result->Copy());
      clamped->Segment(u0, u1, v0, v1);
      for (int dir = 0; dir < 2; ++dir)
        if (!(dir == 0 ? clampedU : clampedV) && closesOnItself(clamped, dir)) result = clamped;
    }
    for (int dir = 0; dir < 2; ++dir) {
      if (!(dir == 0 ? result->IsUPeriodic() : result->IsVPeriodic()) && closesOnItself(result, dir))
        dir == 0 ? result->SetUPeriodic() : result->SetVPeriodic();
    }
    result->Bounds(box.u0, box.u1, box.v0, box.v1);
    return result;
  }
  Handle(Geom_Surface) restricted = surface;
  if (!fullU || !fullV) {
    restricted = new Geom_RectangularTrimmedSurface(surface, box.u0, box.u1, box.v0, box.v1);
  }
  result = GeomConvert::SurfaceToBSplineSurface(restricted);
  if (result.IsNull()) throw DegenerateGeometry("OCCT could not convert the face to a B-spline");
  if (fullU && !result->IsUPeriodic() && result->IsUClosed()) result->SetUPeriodic();
  if (fullV && !result->IsVPeriodic() && result->IsVClosed()) result->SetVPeriodic();
  // The conversion keeps the end parameters but not the interior parametrisation: the
  // B-spline's own bounds are the box from now on.
  result->Bounds(box.u0, box.u1, box.v0, box.v1);
  return result;
}

// True if every edge of the face lies, in the face's parameter plane, on one side of its UV box
// (checked at a few points of each pcurve): the face is then exactly its box.
bool edgesOnBox(const TopoDS_Face& face, const ParamBox& box) {
  for (TopExp_Explorer it(face, TopAbs_EDGE); it.More(); it.Next()) {
    const TopoDS_Edge edge = TopoDS::Edge(it.Current());
    double f = 0, l = 0;
    const Handle(Geom2d_Curve) pc = BRep_Tool::CurveOnSurface(edge, face, f, l);
    if (pc.IsNull()) return false;
    bool side[4] = {true, true, true, true};  // u = u0, u = u1, v = v0, v = v1
    for (int k = 0; k <= 4; ++k) {
      const gp_Pnt2d q = pc->Value(f + (l - f) * k / 4);
      const double eu = 1e-9 * box.extent(0), ev = 1e-9 * box.extent(1);
      side[0] &= std::abs(q.X() - box.u0) <= eu;
      side[1] &= std::abs(q.X() - box.u1) <= eu;
      side[2] &= std::abs(q.Y() - box.v0) <= ev;
      side[3] &= std::abs(q.Y() - box.v1) <= ev;
    }
    if (!(side[0] || side[1] || side[2] || side[3])) return false;
  }
  return true;
}

// True if the face has a seam edge (one edge used twice, BRep_Tool::IsClosed) along the bounds
// of its box in direction dir (0: the iso-lines u = u0 and u = u1).
bool hasSeam(const TopoDS_Face& face, const ParamBox& box, int dir) {
  for (TopExp_Explorer it(face, TopAbs_EDGE); it.More(); it.Next()) {
    const TopoDS_Edge edge = TopoDS::Edge(it.Current());
    if (!BRep_Tool::IsClosed(edge, face)) continue;
    double f = 0, l = 0;
    const Handle(Geom2d_Curve) pc = BRep_Tool::CurveOnSurface(edge, face, f, l);
    if (pc.IsNull()) continue;
    const gp_Pnt2d q = pc->Value(0.5 * (f + l));
    const double x = dir == 0 ? q.X() : q.Y();
    const double eps = 1e-9 * box.extent(dir);
    if (std::abs(x - box.lower(dir)) <= eps || std::abs(x - box.upper(dir)) <= eps) return true;
  }
  return false;
}

}  // namespace

Surface::Surface(Handle(Geom_BSplineSurface) bspline, const ParamBox& box)
    : bspline_(std::move(bspline)), box_(box) {
  if (bspline_.IsNull()) throw InvalidInput("Surface: null B-spline");
  patches_ = std::make_shared<BezierPatches>(bspline_);
  for (int dir = 0; dir < 2; ++dir) {
    if (!(box_.extent(dir) > 1e-12) || !std::isfinite(box_.extent(dir)))
      throw DegenerateGeometry("Surface: the face has a parameter range of zero extent");
  }
  double su0, su1, sv0, sv1;
  bspline_->Bounds(su0, su1, sv0, sv1);
  constexpr double kTol = 1e-9;
  periodic_[0] = bspline_->IsUPeriodic() && std::abs(box_.extent(0) - (su1 - su0)) < kTol;
  periodic_[1] = bspline_->IsVPeriodic() && std::abs(box_.extent(1) - (sv1 - sv0)) < kTol;

  // Sample a grid for scales and to reject degenerate faces.
  constexpr int n = 9;
  double maxNormal = 0;
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  speed_[0] = speed_[1] = 0;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const Vec2 s(box_.u0 + box_.extent(0) * i / (n - 1), box_.v0 + box_.extent(1) * j / (n - 1));
      const SurfaceD1 d = d1(s);
      if (!d.p.allFinite()) throw DegenerateGeometry("Surface: evaluation gives NaN");
      maxNormal = std::max(maxNormal, d.normal().norm());
      speed_[0] = std::max(speed_[0], d.du.norm());
      speed_[1] = std::max(speed_[1], d.dv.norm());
      lo = lo.cwiseMin(d.p);
      hi = hi.cwiseMax(d.p);
    }
  }
  size_ = (hi - lo).norm();
  // Creases: interior knots of multiplicity at least the degree (a periodic B-spline's first
  // knot is a knot like any other) across which the normal turns. The knots of an analytic
  // face's conversion (a circle's double knots) are smooth: no crease.
  for (int dir = 0; dir < 2; ++dir) {
    const int degree = dir == 0 ? bspline_->UDegree() : bspline_->VDegree();
    const int nk = dir == 0 ? bspline_->NbUKnots() : bspline_->NbVKnots();
    const bool wraps = dir == 0 ? bspline_->IsUPeriodic() : bspline_->IsVPeriodic();
    for (int i = wraps ? 1 : 2; i <= (wraps ? nk : nk - 1); ++i) {
      const int mult = dir == 0 ? bspline_->UMultiplicity(i) : bspline_->VMultiplicity(i);
      const double k = dir == 0 ? bspline_->UKnot(i) : bspline_->VKnot(i);
      if (mult < degree || !(periodic_[dir] || (k > box_.lower(dir) && k < box_.upper(dir)))) continue;
      const double eps = 1e-9 * box_.extent(dir);
      bool kinked = false;
      for (int j = 0; j < n && !kinked; ++j) {
        Vec2 lo, hi;
        lo[dir] = k - eps, hi[dir] = k + eps;
        lo[1 - dir] = hi[1 - dir] = box_.lower(1 - dir) + box_.extent(1 - dir) * (j + 0.5) / n;
        const Vec3 a = d1(lo).normal(), b = d1(hi).normal();
        kinked = a.norm() > 0 && b.norm() > 0 && a.normalized().cross(b.normalized()).norm() > 1e-6;
      }
      if (kinked) creases_[dir].push_back(k);
    }
  }
  // Poles: a boundary iso-line that is one point, across a periodic direction.
  for (int dir = 0; dir < 2; ++dir) {
    const int other = 1 - dir;
    if (!periodic_[other] || periodic_[dir]) continue;
    for (int end = 0; end < 2; ++end) {
      const double c = end == 0 ? box_.lower(dir) : box_.upper(dir);
      Vec3 first = Vec3::Zero();
      double spread = 0;
      for (int k = 0; k < 8; ++k) {
        Vec2 s;
        s[dir] = c;
        s[other] = box_.lower(other) + box_.extent(other) * k / 8;
        const Vec3 q = d1(s).p;
        if (k == 0) first = q;
        spread = std::max(spread, (q - first).norm());
      }
      pole_[dir][end] = spread <= 1e-12 * size_;
      if (!pole_[dir][end]) continue;
      // An apex: the unit normals just inside the row turn along it (a cone's by twice its
      // complement of the half-angle); a sphere's differ by O(eps) only.
      Vec3 n0 = Vec3::Zero();
      for (int k = 0; k < 16 && !apex_[dir][end]; ++k) {
        Vec2 s;
        s[dir] = c + (end == 0 ? 1e-6 : -1e-6) * box_.extent(dir);
        s[other] = box_.lower(other) + box_.extent(other) * (k + 0.5) / 16;
        const Vec3 n = d1(s).normal();
        if (!(n.norm() > 0)) continue;
        if (n0.isZero()) n0 = n.normalized();
        apex_[dir][end] = n0.cross(n.normalized()).norm() > 1e-3 || n0.dot(n) < 0;
      }
    }
  }
  if (!(size_ > 0) || !(maxNormal > 1e-14 * speed_[0] * speed_[1]) || !(speed_[0] > 0) ||
      !(speed_[1] > 0))
    throw DegenerateGeometry("Surface: the face is degenerate (its normal vanishes everywhere)");
}

Surface Surface::fromFace(const TopoDS_Face& face) {
  if (face.IsNull()) throw InvalidInput("Surface: null face");
  Handle(Geom_Surface) surface = BRep_Tool::Surface(face);
  if (surface.IsNull()) throw InvalidInput("Surface: the face has no underlying surface");
  ParamBox box;
  BRepTools::UVBounds(face, box.u0, box.u1, box.v0, box.v1);
  for (double b : {box.u0, box.u1, box.v0, box.v1}) {
    if (Precision::IsInfinite(b) || !std::isfinite(b))
      throw InvalidInput("Surface: the face is unbounded; bound it first");
  }
  const ParamBox faceBox = box;
  Handle(Geom_BSplineSurface) bspline = toBSpline(surface, box);
  // A closed, non-periodic B-spline (a loft of closed sections, a sweep of a circle) whose face
  // has a seam edge along its bounds wraps there: made periodic, so curves cross the seam
  // instead of ending on it.
  for (int dir = 0; dir < 2; ++dir) {
    const bool periodic = dir == 0 ? bspline->IsUPeriodic() : bspline->IsVPeriodic();
    const bool closed = dir == 0 ? bspline->IsUClosed() : bspline->IsVClosed();
    // (Made periodic, the closed surface loses one row of poles: at least two must stay, else
    // it is a degenerate one-pole surface that OCCT still makes.)
    const int poles = dir == 0 ? bspline->NbUPoles() : bspline->NbVPoles();
    if (periodic || !closed || poles < 3 || !hasSeam(face, faceBox, dir)) continue;
    double su0, su1, sv0, sv1;
    bspline->Bounds(su0, su1, sv0, sv1);
    const double lo = dir == 0 ? su0 : sv0, hi = dir == 0 ? su1 : sv1;
    if (std::abs(box.lower(dir) - lo) > 1e-9 * (hi - lo) || std::abs(box.upper(dir) - hi) > 1e-9 * (hi - lo))
      continue;
    Handle(Geom_BSplineSurface) wrapped = Handle(Geom_BSplineSurface)::DownCast(bspline->Copy());
    try {
      if (dir == 0)
        wrapped->SetUPeriodic();
      else
        wrapped->SetVPeriodic();
    } catch (const Standard_Failure&) {
      continue;  // OCCT cannot make it periodic (too few poles): the seam stays a boundary
    }
    bspline = wrapped;
    bspline->Bounds(box.u0, box.u1, box.v0, box.v1);
  }
  Surface result(bspline, box);
  if (Handle(Geom_BSplineSurface)::DownCast(surface).IsNull()) result.setOriginal(surface, faceBox);
  if (!edgesOnBox(face, faceBox)) result.trim_ = std::make_shared<const TrimmedDomain>(face, result);
  return result;
}

Surface Surface::fromBrep(const std::string& brep) {
  if (brep.empty()) throw InvalidInput("Surface: empty BREP string");
  std::istringstream in(brep);
  TopoDS_Shape shape;
  BRep_Builder builder;
  BRepTools::Read(shape, in, builder);
  if (shape.IsNull()) throw InvalidInput("Surface: the BREP string holds no shape");
  TopoDS_Face face;
  int faces = 0;
  for (TopExp_Explorer it(shape, TopAbs_FACE); it.More(); it.Next()) {
    if (faces++ == 0) face = TopoDS::Face(it.Current());
  }
  if (faces == 0) throw InvalidInput("Surface: the shape holds no face (select a face, not an edge)");
  if (faces > 1)
    throw InvalidInput("Surface: the shape holds " + std::to_string(faces) +
                       " faces; pass exactly one face");
  return fromFace(face);
}

Vec2 Surface::wrapOutside(const Vec2& s) const {
  Vec2 r = s;
  // Over a pole: reflect across it and turn half a period in the other direction, once per
  // reflection. With poles at both ends the reflections unfold the direction into one of
  // period 2 L (L its extent): an odd number of them leaves the point in the mirrored half.
  for (int dir = 0; dir < 2; ++dir) {
    const int other = 1 - dir;
    const double lo = box_.lower(dir), hi = box_.upper(dir), L = hi - lo;
    bool turn = false;
    if (pole_[dir][0] && pole_[dir][1]) {
      if (r[dir] < lo || r[dir] > hi) {
        double w = std::fmod(r[dir] - lo, 2 * L);
        if (w < 0) w += 2 * L;
        turn = w > L;
        r[dir] = turn ? lo + (2 * L - w) : lo + w;
      }
    } else if (pole_[dir][0] && r[dir] < lo) {
      r[dir] = 2 * lo - r[dir];
      turn = true;
    } else if (pole_[dir][1] && r[dir] > hi) {
      r[dir] = 2 * hi - r[dir];
      turn = true;
    }
    if (turn) r[other] += 0.5 * period(other);
  }
  for (int dir = 0; dir < 2; ++dir) {
    if (!periodic_[dir]) continue;
    const double p = period(dir), lo = box_.lower(dir);
    if (r[dir] >= lo && r[dir] < lo + p) continue;  // the common case, kept to the bit
    r[dir] = lo + (r[dir] - lo) - p * std::floor((r[dir] - lo) / p);
    if (r[dir] >= lo + p) r[dir] = lo;  // rounding can land on the upper end
  }
  return r;
}

Vec2 Surface::delta(const Vec2& a, const Vec2& b) const {
  Vec2 d = b - a;
  for (int dir = 0; dir < 2; ++dir) {
    if (!periodic_[dir]) continue;
    const double p = period(dir);
    d[dir] -= p * std::ceil(d[dir] / p - 0.5);  // into (-p/2, p/2]
  }
  return d;
}

bool Surface::crossesCrease(const Vec2& a, const Vec2& b) const {
  if (creases_[0].empty() && creases_[1].empty()) return false;
  const Vec2 d = delta(a, b);
  for (int dir = 0; dir < 2; ++dir) {
    const double x0 = a[dir], x1 = a[dir] + d[dir], lo = std::min(x0, x1), hi = std::max(x0, x1);
    for (double c : creases_[dir]) {
      // In a periodic direction, the copy of the crease nearest the path.
      if (periodic_[dir]) c += period(dir) * std::round((0.5 * (lo + hi) - c) / period(dir));
      if (c >= lo && c <= hi) return true;
    }
  }
  return false;
}

bool Surface::contains(const Vec2& s, double slack) const {
  for (int dir = 0; dir < 2; ++dir) {
    if (periodic_[dir]) continue;
    if (s[dir] < box_.lower(dir) - slack || s[dir] > box_.upper(dir) + slack) return false;
  }
  return !trim_ || trim_->contains(s, slack);
}

Vec2 Surface::faceParameters(const Vec2& s) const {
  if (original_.IsNull()) return wrap(s);
  const Vec3 p = point(s);
  double u = 0, v = 0;
  if (!GeomLib_Tool::Parameters(original_, gp_Pnt(p.x(), p.y(), p.z()), 1e-6 * size_ + 1e-9, u, v))
    return Vec2(std::nan(""), std::nan(""));
  // Periodic parameters into the face's range.
  const double lo[2] = {faceBox_.u0, faceBox_.v0};
  double r[2] = {u, v};
  for (int dir = 0; dir < 2; ++dir) {
    const bool per = dir == 0 ? original_->IsUPeriodic() : original_->IsVPeriodic();
    if (!per) continue;
    const double period = dir == 0 ? original_->UPeriod() : original_->VPeriod();
    r[dir] = lo[dir] + std::fmod(std::fmod(r[dir] - lo[dir], period) + period, period);
  }
  return Vec2(r[0], r[1]);
}

Vec3 Surface::point(const Vec2& s) const {
  const Vec2 w = wrap(s);
  PatchJet j;
  patches_->evaluate(w.x(), w.y(), 0, j);
  return j.p;
}

SurfaceD1 Surface::d1(const Vec2& s) const {
  const Vec2 w = wrap(s);
  PatchJet j;
  patches_->evaluate(w.x(), w.y(), 1, j);
  return {j.p, j.du, j.dv};
}

SurfaceD2 Surface::d2(const Vec2& s) const {
  const Vec2 w = wrap(s);
  PatchJet j;
  patches_->evaluate(w.x(), w.y(), 2, j);
  SurfaceD2 r;
  r.p = j.p;
  r.du = j.du;
  r.dv = j.dv;
  r.duu = j.duu;
  r.duv = j.duv;
  r.dvv = j.dvv;
  return r;
}

}  // namespace tracer
