#include "tracer/trace/surface_cells.h"

#include <algorithm>
#include <cmath>

#include "tracer/track/transition_system.h"

namespace tracer {
namespace {

// Component c (0..3: w x, w y, w z, w) of a Bezier patch as a 2-variable polynomial.
Bernstein component(const BezierPatch& p, int c) {
  Bernstein r({p.degreeU, p.degreeV});
  for (int i = 0; i <= p.degreeU; ++i)
    for (int j = 0; j <= p.degreeV; ++j) r.at({i, j}) = p.pole(i, j)[c];
  return r;
}

// Cell boundaries in [lo, hi]: the knots inside, and the ends.
std::vector<double> breaks(const std::vector<double>& knots, double lo, double hi) {
  std::vector<double> r = {lo};
  for (double k : knots)
    if (k > lo + 1e-12 * (hi - lo) && k < hi - 1e-12 * (hi - lo)) r.push_back(k);
  r.push_back(hi);
  return r;
}

}  // namespace

std::vector<SurfaceCell> surfaceCells(const Surface& s) {
  const BezierPatches& patches = s.patches();
  const ParamBox& box = s.box();
  const std::vector<double> us = breaks(patches.knots(0), box.u0, box.u1);
  const std::vector<double> vs = breaks(patches.knots(1), box.v0, box.v1);
  std::vector<SurfaceCell> cells;
  for (size_t i = 0; i + 1 < us.size(); ++i) {
    for (size_t j = 0; j + 1 < vs.size(); ++j) {
      SurfaceCell c;
      c.box = {us[i], us[i + 1], vs[j], vs[j + 1]};
      const BezierPatch& p = patches.patch(patches.locateU(0.5 * (c.box.u0 + c.box.u1)),
                                           patches.locateV(0.5 * (c.box.v0 + c.box.v1)));
      const double a0 = (c.box.u0 - p.u0) / (p.u1 - p.u0), a1 = (c.box.u1 - p.u0) / (p.u1 - p.u0);
      const double b0 = (c.box.v0 - p.v0) / (p.v1 - p.v0), b1 = (c.box.v1 - p.v0) / (p.v1 - p.v0);
      auto cut = [&](int k) { return component(p, k).restricted(0, a0, a1).restricted(1, b0, b1); };
      for (int k = 0; k < 3; ++k) c.P[k] = cut(k);
      c.w = patches.rational() ? cut(3) : Bernstein({0, 0}, 1.0);
      // Bounding box: the hull of the control points P / w (positive weights).
      const Bernstein wf = c.w.elevated(c.P[0].degrees());
      c.lo = Vec3::Constant(1e300);
      c.hi = Vec3::Constant(-1e300);
      for (size_t f = 0; f < wf.size(); ++f) {
        Vec3 q;
        for (int k = 0; k < 3; ++k) q[k] = c.P[k].coeffs()[f] / wf.coeffs()[f];
        c.lo = c.lo.cwiseMin(q);
        c.hi = c.hi.cwiseMax(q);
      }
      for (int dir = 0; dir < 2; ++dir)
        for (int end = 0; end < 2; ++end) {
          const double side = end == 0 ? (dir == 0 ? c.box.u0 : c.box.v0) : (dir == 0 ? c.box.u1 : c.box.v1);
          const double bound = end == 0 ? box.lower(dir) : box.upper(dir);
          c.pole[dir][end] = s.pole(dir, end) && std::abs(side - bound) <= 1e-12 * box.extent(dir);
        }
      cells.push_back(std::move(c));
    }
  }
  return cells;
}

Form3 tangentForm(const SurfaceCell& c, int dir) {
  const Bernstein wd = c.w.derivative(dir);
  std::vector<Bernstein> t;
  for (int k = 0; k < 3; ++k) t.push_back(c.P[k].derivative(dir) * c.w - c.P[k] * wd);
  for (int k : {0, 1}) divideBoundaryFactors(t, k);
  return {t[0], t[1], t[2]};
}

Form3 normalForm(const SurfaceCell& c) {
  Bernstein Pu[3], Pv[3];
  for (int k = 0; k < 3; ++k) {
    Pu[k] = c.P[k].derivative(0);
    Pv[k] = c.P[k].derivative(1);
  }
  auto cross = [](const Bernstein (&a)[3], const Bernstein (&b)[3], int k) {
    const int i = (k + 1) % 3, j = (k + 2) % 3;
    return a[i] * b[j] - a[j] * b[i];
  };
  const Bernstein wu = c.w.derivative(0), wv = c.w.derivative(1);
  const bool rational = c.w.degree(0) > 0 || c.w.degree(1) > 0;
  std::vector<Bernstein> n;
  for (int k = 0; k < 3; ++k) {
    if (!rational) {
      n.push_back(cross(Pu, Pv, k));
      continue;
    }
    n.push_back(c.w * cross(Pu, Pv, k) - wv * cross(Pu, c.P, k) - wu * cross(c.P, Pv, k));
  }
  for (int k : {0, 1}) divideBoundaryFactors(n, k);
  return {n[0], n[1], n[2]};
}

DirectionCone directionCone(const Form3& f) {
  DirectionCone cone;
  const size_t m = f[0].size();
  if (f[1].size() != m || f[2].size() != m) {
    // Mixed degrees: raise to common ones.
    std::vector<int> deg = f[0].degrees();
    for (const Bernstein& p : f)
      for (size_t k = 0; k < deg.size(); ++k) deg[k] = std::max(deg[k], p.degree(static_cast<int>(k)));
    return directionCone({f[0].elevated(deg), f[1].elevated(deg), f[2].elevated(deg)});
  }
  std::vector<Vec3> v(m);
  Vec3 sum = Vec3::Zero();
  for (size_t i = 0; i < m; ++i) {
    v[i] = Vec3(f[0].coeffs()[i], f[1].coeffs()[i], f[2].coeffs()[i]);
    const double len = v[i].norm();
    if (!(len > 0)) return cone;  // a zero coefficient: no bound
    v[i] /= len;
    sum += v[i];
  }
  if (!(sum.norm() > 1e-12 * m)) return cone;
  cone.axis = sum.normalized();
  double worst = 0;
  for (const Vec3& d : v) worst = std::max(worst, std::acos(std::clamp(d.dot(cone.axis), -1.0, 1.0)));
  // The circular cone holds the positive combinations only when it is convex.
  cone.halfAngle = worst < 0.5 * M_PI ? worst : M_PI;
  return cone;
}

bool parallelPossible(const DirectionCone& a, const DirectionCone& b) {
  if (a.halfAngle >= 0.5 * M_PI || b.halfAngle >= 0.5 * M_PI) return true;
  const double angle = std::acos(std::min(1.0, std::abs(a.axis.dot(b.axis))));
  return angle <= a.halfAngle + b.halfAngle + 1e-9;
}

bool perpendicularPossible(const DirectionCone& a, const DirectionCone& b) {
  if (a.halfAngle >= 0.5 * M_PI || b.halfAngle >= 0.5 * M_PI) return true;
  const double angle = std::acos(std::clamp(a.axis.dot(b.axis), -1.0, 1.0));
  return std::abs(angle - 0.5 * M_PI) <= a.halfAngle + b.halfAngle + 1e-9;
}

Bernstein sideForm(const Bernstein& p, int dir, int end) { return sliceVariable(p, dir, end); }

Bernstein outer(const Bernstein& a, const Bernstein& b) {
  std::vector<int> deg = a.degrees();
  deg.insert(deg.end(), b.degrees().begin(), b.degrees().end());
  Bernstein r(deg);
  const std::vector<double>& ca = a.coeffs();
  const std::vector<double>& cb = b.coeffs();
  std::vector<double>& cr = r.coeffs();
  const size_t nb = cb.size();
  for (size_t i = 0; i < ca.size(); ++i)
    for (size_t j = 0; j < nb; ++j) cr[i * nb + j] = ca[i] * cb[j];
  return r;
}

Bernstein outerDot(const Form3& a, const Form3& b) {
  Bernstein r = outer(a[0], b[0]);
  for (int k = 1; k < 3; ++k) r.axpy(1.0, outer(a[k], b[k]));
  return r;
}

Bernstein minusWindow(const Bernstein& base, const Bernstein& X, double m) {
  std::vector<int> deg = base.degrees();
  deg.push_back(1);
  Bernstein r(deg);
  std::vector<double>& c = r.coeffs();
  for (size_t i = 0; i < base.size(); ++i) {
    c[2 * i] = base.coeffs()[i] + m * X.coeffs()[i];      // mu = -m
    c[2 * i + 1] = base.coeffs()[i] - m * X.coeffs()[i];  // mu = +m
  }
  return r;
}

const SurfaceForms::Derived& SurfaceForms::derived(size_t cell) const {
  std::unique_ptr<Derived>& d = derived_[cell];
  if (!d) {
    d = std::make_unique<Derived>();
    for (int dir = 0; dir < 2; ++dir) {
      d->tangent[dir] = tangentForm(cells_[cell], dir);
      d->tangentCone[dir] = directionCone(d->tangent[dir]);
    }
    d->normal = normalForm(cells_[cell]);
    d->normalCone = directionCone(d->normal);
  }
  return *d;
}

CellPart SurfaceForms::part(size_t cell) const {
  const SurfaceCell& c = cells_[cell];
  CellPart p;
  p.cell = cell;
  p.box = c.box;
  for (int k = 0; k < 3; ++k) p.P[k] = c.P[k];
  p.w = c.w;
  for (int dir = 0; dir < 2; ++dir) {
    p.tangent[dir] = tangent(dir, cell);
    p.tangentCone[dir] = tangentCone(dir, cell);
  }
  p.normal = normal(cell);
  p.normalCone = normalCone(cell);
  p.lo = c.lo;
  p.hi = c.hi;
  for (int dir = 0; dir < 2; ++dir)
    for (int end = 0; end < 2; ++end) p.pole[dir][end] = c.pole[dir][end];
  return p;
}

std::array<CellPart, 4> SurfaceForms::quarters(const CellPart& p) {
  std::array<CellPart, 4> out;
  for (int q = 0; q < 4; ++q) {
    const int iu = q & 1, iv = q >> 1;
    CellPart& r = out[q];
    r.cell = p.cell;
    const double um = 0.5 * (p.box.u0 + p.box.u1), vm = 0.5 * (p.box.v0 + p.box.v1);
    r.box = {iu ? um : p.box.u0, iu ? p.box.u1 : um, iv ? vm : p.box.v0, iv ? p.box.v1 : vm};
    auto cut = [&](const Bernstein& b) {
      return b.restricted(0, 0.5 * iu, 0.5 + 0.5 * iu).restricted(1, 0.5 * iv, 0.5 + 0.5 * iv);
    };
    for (int k = 0; k < 3; ++k) {
      r.P[k] = cut(p.P[k]);
      r.normal[k] = cut(p.normal[k]);
      for (int dir = 0; dir < 2; ++dir) r.tangent[dir][k] = cut(p.tangent[dir][k]);
    }
    r.w = cut(p.w);
    for (int dir = 0; dir < 2; ++dir) r.tangentCone[dir] = directionCone(r.tangent[dir]);
    r.normalCone = directionCone(r.normal);
    const Bernstein wf = r.w.elevated(r.P[0].degrees());
    r.lo = Vec3::Constant(1e300);
    r.hi = Vec3::Constant(-1e300);
    for (size_t f = 0; f < wf.size(); ++f) {
      Vec3 x;
      for (int k = 0; k < 3; ++k) x[k] = r.P[k].coeffs()[f] / wf.coeffs()[f];
      r.lo = r.lo.cwiseMin(x);
      r.hi = r.hi.cwiseMax(x);
    }
    const int idx[2] = {iu, iv};
    for (int dir = 0; dir < 2; ++dir)
      for (int end = 0; end < 2; ++end) r.pole[dir][end] = p.pole[dir][end] && idx[dir] == end;
  }
  return out;
}

void refinePairs(const CellPart& a, const CellPart& b, double slack, int depth,
                 const std::function<bool(const CellPart&, const CellPart&)>& possible,
                 const std::function<void(const CellPart&, const CellPart&)>& solve) {
  if (((a.lo.array() - slack) > b.hi.array()).any() || ((b.lo.array() - slack) > a.hi.array()).any()) return;
  if (!possible(a, b)) return;
  constexpr double kNarrow = 0.1;
  if (depth <= 0 || (a.normalCone.halfAngle < kNarrow && b.normalCone.halfAngle < kNarrow)) {
    solve(a, b);
    return;
  }
  if ((a.hi - a.lo).norm() >= (b.hi - b.lo).norm()) {
    for (const CellPart& q : SurfaceForms::quarters(a)) refinePairs(q, b, slack, depth - 1, possible, solve);
  } else {
    for (const CellPart& q : SurfaceForms::quarters(b)) refinePairs(a, q, slack, depth - 1, possible, solve);
  }
}

SurfaceForms::SurfaceForms(const Surface& s, bool boundary) : surface_(&s), cells_(surfaceCells(s)) {
  derived_.resize(cells_.size());
  if (!boundary) return;
  const ParamBox& box = s.box();
  const char names[2] = {'u', 'v'};
  for (int dir = 0; dir < 2; ++dir) {
    for (int end = 0; end < 2; ++end) {
      if (s.pole(dir, end)) continue;
      if (s.periodic(dir) && end == 1) continue;  // the seam once
      const double value = end == 0 ? box.lower(dir) : box.upper(dir);
      for (size_t i = 0; i < cells_.size(); ++i) {
        const SurfaceCell& c = cells_[i];
        const double side = end == 0 ? c.box.lower(dir) : c.box.upper(dir);
        if (std::abs(side - value) > 1e-12 * box.extent(dir)) continue;
        CellEdge e;
        e.cell = static_cast<int>(i);
        e.dir = dir;
        e.end = end;
        e.value = value;
        e.w0 = c.box.lower(1 - dir);
        e.w1 = c.box.upper(1 - dir);
        for (int k = 0; k < 3; ++k) {
          e.P[k] = sideForm(c.P[k], dir, end);
          e.T[k] = sideForm(tangent(1 - dir, i)[k], dir, end);
        }
        e.w = sideForm(c.w, dir, end);
        e.cone = directionCone(e.T);
        e.name = std::string(1, names[dir]) + (end == 0 ? "0" : "1");
        e.seam = s.periodic(dir);
        edges_.push_back(std::move(e));
      }
    }
  }
  if (!s.periodic(0) && !s.periodic(1)) {
    for (int eu = 0; eu < 2; ++eu)
      for (int ev = 0; ev < 2; ++ev) {
        SurfaceCorner k;
        k.uv = Vec2(eu == 0 ? box.u0 : box.u1, ev == 0 ? box.v0 : box.v1);
        k.point = s.point(k.uv);
        k.name = std::string("u") + (eu == 0 ? "0" : "1") + "v" + (ev == 0 ? "0" : "1");
        corners_.push_back(k);
      }
  }
  for (int dir = 0; dir < 2; ++dir)
    for (int end = 0; end < 2; ++end) {
      if (!s.pole(dir, end)) continue;
      SurfaceCorner k;
      k.uv[dir] = end == 0 ? box.lower(dir) : box.upper(dir);
      k.uv[1 - dir] = box.lower(1 - dir);
      k.point = s.point(k.uv);
      k.name = std::string(1, names[dir]) + (end == 0 ? "0" : "1");
      k.pole = true;
      corners_.push_back(k);
    }
}

}  // namespace tracer
