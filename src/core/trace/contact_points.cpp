#include "tracer/trace/contact_points.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <ctime>
#include <tuple>

#include "tracer/core/tangent_coordinates.h"
#include "tracer/trace/cell_solve.h"
#include "tracer/trace/constrained_curve.h"
#include "tracer/trace/surface_cells.h"
#include "tracer/track/transition_system.h"

namespace tracer {

const char* contactPlaceName(ContactPlace place) {
  switch (place) {
    case ContactPlace::Interior: return "interior";
    case ContactPlace::EdgeA: return "edge_a";
    case ContactPlace::EdgeB: return "edge_b";
    case ContactPlace::CornerA: return "corner_a";
    case ContactPlace::CornerB: return "corner_b";
    case ContactPlace::Edges: return "edges";
  }
  return "?";
}

namespace {

// --- forms ---------------------------------------------------------------------------------

Bernstein lift(const Bernstein& p, int vars, const std::vector<int>& map) { return liftVariables(p, vars, map); }

Form3 lift3(const Form3& f, int vars, const std::vector<int>& map) {
  return {lift(f[0], vars, map), lift(f[1], vars, map), lift(f[2], vars, map)};
}

Bernstein dot(const Form3& a, const Form3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

Form3 cross(const Form3& a, const Form3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

// The largest norm of a vector form's coefficient vectors (the forms raised to common degrees):
// a bound on its values.
double maxNorm(const Form3& f) {
  std::vector<int> deg = f[0].degrees();
  for (const Bernstein& p : f)
    for (size_t k = 0; k < deg.size(); ++k) deg[k] = std::max(deg[k], p.degree(static_cast<int>(k)));
  const Form3 e = {f[0].elevated(deg), f[1].elevated(deg), f[2].elevated(deg)};
  double m = 0;
  for (size_t i = 0; i < e[0].size(); ++i)
    m = std::max(m, Vec3(e[0].coeffs()[i], e[1].coeffs()[i], e[2].coeffs()[i]).norm());
  return m;
}

bool boxesMeet(const Vec3& lo1, const Vec3& hi1, const Vec3& lo2, const Vec3& hi2, double slack) {
  return !(((lo1.array() - slack) > hi2.array()).any() || ((lo2.array() - slack) > hi1.array()).any());
}

// Can a vector of cone a be parallel (or opposite) to one of cone b?
bool parallelPossible(const DirectionCone& a, const DirectionCone& b) {
  if (a.halfAngle >= 0.5 * M_PI || b.halfAngle >= 0.5 * M_PI) return true;
  const double angle = std::acos(std::min(1.0, std::abs(a.axis.dot(b.axis))));
  return angle <= a.halfAngle + b.halfAngle + 1e-9;
}

// Can a vector of cone a be perpendicular to one of cone b?
bool perpendicularPossible(const DirectionCone& a, const DirectionCone& b) {
  if (a.halfAngle >= 0.5 * M_PI || b.halfAngle >= 0.5 * M_PI) return true;
  const double angle = std::acos(std::clamp(a.axis.dot(b.axis), -1.0, 1.0));
  return std::abs(angle - 0.5 * M_PI) <= a.halfAngle + b.halfAngle + 1e-9;
}

// The cell variables of a cell (u, v), pole sides shrunk.
void cellVariables(const SurfaceCell& c, std::vector<CellVariable>& vars) {
  for (int dir = 0; dir < 2; ++dir) {
    CellVariable v;
    v.lo = c.box.lower(dir);
    v.hi = c.box.upper(dir);
    v.shrinkLo = c.pole[dir][0];
    v.shrinkHi = c.pole[dir][1];
    vars.push_back(v);
  }
}

CellVariable edgeVariable(const CellEdge& e) {
  CellVariable v;
  v.lo = e.w0;
  v.hi = e.w1;
  return v;
}

CellVariable muVariable(double m) {
  CellVariable v;
  v.lo = -m;
  v.hi = m;
  return v;
}

// --- candidates ----------------------------------------------------------------------------

struct Candidate {
  Vec2 uvA, uvB;
  bool certified = true;
};

// --- classification ------------------------------------------------------------------------

// The unit normal at uv, also at a pole (from two meridians' tangents a quarter turn apart).
bool unitNormal(const Surface& s, const Vec2& uv, Vec3& n) {
  const SurfaceD1 d = s.d1(uv);
  const Vec3 c = d.du.cross(d.dv);
  if (c.norm() > 1e-8 * s.speed(0) * s.speed(1)) {
    n = c.normalized();
    return true;
  }
  for (int dir = 0; dir < 2; ++dir)
    for (int end = 0; end < 2; ++end) {
      if (!s.pole(dir, end)) continue;
      const double bound = end == 0 ? s.box().lower(dir) : s.box().upper(dir);
      if (std::abs(uv[dir] - bound) > 1e-6 * s.box().extent(dir)) continue;
      Vec2 p = uv, q = uv;
      p[dir] = q[dir] = bound;
      q[1 - dir] += 0.25 * s.period(1 - dir);
      const SurfaceD1 a = s.d1(p), b = s.d1(q);
      const Vec3 m = (dir == 0 ? a.du : a.dv).cross(dir == 0 ? b.du : b.dv);
      if (!(m.norm() > 0)) return false;
      n = m.normalized();
      return true;
    }
  return false;
}

// Parameters of the point about r along the 3D direction t from uv (first order): the tangent
// coordinates of t, or at a pole the meridian that leaves along t.
Vec2 offsetParameters(const Surface& s, const Vec2& uv, const Vec3& t, double r) {
  const SurfaceD1 d = s.d1(uv);
  Vec2 ab;
  if (tangentCoordinates(d.du, d.dv, t, ab)) return s.wrap(uv + r * ab);
  for (int dir = 0; dir < 2; ++dir)
    for (int end = 0; end < 2; ++end) {
      if (!s.pole(dir, end)) continue;
      const double bound = end == 0 ? s.box().lower(dir) : s.box().upper(dir);
      if (std::abs(uv[dir] - bound) > 1e-6 * s.box().extent(dir)) continue;
      const int other = 1 - dir;
      double best = -2, bestW = s.box().lower(other), speed = 1;
      for (int i = 0; i < 64; ++i) {
        Vec2 q;
        q[dir] = bound;
        q[other] = s.box().lower(other) + s.period(other) * i / 64;
        const SurfaceD1 e = s.d1(q);
        const Vec3 m = (dir == 0 ? e.du : e.dv) * (end == 0 ? 1.0 : -1.0);
        const double score = m.normalized().dot(t);
        if (score > best) best = score, bestW = q[other], speed = m.norm();
      }
      Vec2 q;
      q[dir] = end == 0 ? bound + r / speed : bound - r / speed;
      q[other] = bestW;
      return s.wrap(q);
    }
  return uv;
}

struct Classification {
  bool tangent = false, isolated = true, degenerate = false;
  std::vector<VecX> branches;
};

// The intersection point on the plane r along t from p, from the first-order parameters, and
// whether it lies in both domains (false when Newton fails or lands elsewhere).
bool probe(const PairCurve& pair, const Surface& a, const Surface& b, const Vec2& uvA, const Vec2& uvB,
           const Vec3& p, const Vec3& t, double r, VecX& out) {
  VecX x(4);
  x << offsetParameters(a, uvA, t, r), offsetParameters(b, uvB, t, r);
  const Vec3 target = p + r * t;
  if (!pair.projectOnPlane(x, target, t)) return false;
  if ((pair.point(x) - target).norm() > 0.5 * r) return false;
  if ((a.point(x.head<2>()) - b.point(x.tail<2>())).norm() > 1e-9 * std::max(a.size(), b.size())) return false;
  out = x;
  return a.contains(x.head<2>()) && b.contains(x.tail<2>());
}

Classification classify(const Surface& a, const Surface& b, const Vec2& uvA, const Vec2& uvB, const Vec3& p) {
  Classification c;
  Vec3 na, nb;
  const bool ra = unitNormal(a, uvA, na), rb = unitNormal(b, uvB, nb);
  if (!ra && !rb) {
    c.degenerate = true;  // both singular there: not classified (limit)
    return c;
  }
  std::vector<Vec3> dirs;
  auto ring = [&](const Vec3& n) {
    const Vec3 e1 = n.unitOrthogonal(), e2 = n.cross(e1);
    for (int k = 0; k < 12; ++k) dirs.push_back(std::cos(k * M_PI / 6) * e1 + std::sin(k * M_PI / 6) * e2);
    c.degenerate = true;
  };
  if (ra && rb && na.cross(nb).norm() > 1e-6) {
    const Vec3 t = na.cross(nb).normalized();
    dirs = {t, -t};
  } else if (ra && rb) {
    c.tangent = true;
    // The relative height of A over B in A's parameters: H_ij = N^.x_ij - s_ai s_bj N^.x^_ab,
    // x_i = s_ai x^_a (transition.cpp, at a fixed time).
    const SurfaceD2 x = a.d2(uvA), y = b.d2(uvB);
    Eigen::Matrix2d sigma;
    Vec2 col;
    bool ok = true;
    for (int i = 0; i < 2 && ok; ++i) {
      ok = tangentCoordinates(y.du, y.dv, i == 0 ? x.du : x.dv, col);
      sigma.col(i) = col;
    }
    if (ok) {
      const Vec3 X[2][2] = {{x.duu, x.duv}, {x.duv, x.dvv}}, Y[2][2] = {{y.duu, y.duv}, {y.duv, y.dvv}};
      Eigen::Matrix2d H;
      for (int i = 0; i < 2; ++i)
        for (int j = 0; j < 2; ++j) {
          double h = nb.dot(X[i][j]);
          for (int k = 0; k < 2; ++k)
            for (int l = 0; l < 2; ++l) h -= sigma(k, i) * sigma(l, j) * nb.dot(Y[k][l]);
          H(i, j) = h;
        }
      const double det = H.determinant(), scale = H.squaredNorm();
      if (det > 1e-6 * scale && scale > 0) return c;  // definite: the faces only touch
      if (det < -1e-6 * scale) {
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(H);
        const double l0 = es.eigenvalues()(0), l1 = es.eigenvalues()(1);  // l0 < 0 < l1
        for (double sg : {1.0, -1.0}) {
          const Eigen::Vector2d d = std::sqrt(l1) * es.eigenvectors().col(0) + sg * std::sqrt(-l0) * es.eigenvectors().col(1);
          const Vec3 t = (x.du * d.x() + x.dv * d.y()).normalized();
          dirs.push_back(t);
          dirs.push_back(-t);
        }
      } else {
        ring(nb);
      }
    } else {
      ring(nb);
    }
  } else {
    ring(ra ? na : nb);
  }
  const PairCurve pair(a, b);
  const double size = std::max(a.size(), b.size());
  for (const Vec3& t : dirs) {
    VecX far, near;
    if (probe(pair, a, b, uvA, uvB, p, t, 1e-4 * size, far) &&
        probe(pair, a, b, uvA, uvB, p, t, 2.5e-5 * size, near)) {
      c.isolated = false;
      c.branches.push_back(near);
    }
  }
  return c;
}

// The boundary names of uv on s ("u0", "u1v0", a pole row "v1"), and whether it is a corner.
std::string boundaryNames(const Surface& s, const Vec2& uv, int& sides, bool& pole) {
  std::string name;
  sides = 0;
  pole = false;
  const char names[2] = {'u', 'v'};
  for (int dir = 0; dir < 2; ++dir) {
    if (s.periodic(dir)) continue;
    for (int end = 0; end < 2; ++end) {
      const double bound = end == 0 ? s.box().lower(dir) : s.box().upper(dir);
      if (std::abs(uv[dir] - bound) > 1e-9 * s.box().extent(dir)) continue;
      name += std::string(1, names[dir]) + (end == 0 ? "0" : "1");
      if (s.pole(dir, end)) pole = true;
      ++sides;
    }
  }
  return name;
}

// True if the edge `name` of o through uv is tangent to h at uvH (its tangent in h's tangent
// plane).
bool edgeTangent(const Surface& o, const Vec2& uv, const std::string& name, const Surface& h, const Vec2& uvH) {
  if (name.size() != 2) return false;
  const int dir = name[0] == 'u' ? 0 : 1;
  const SurfaceD1 d = o.d1(uv);
  const Vec3 t = (dir == 0 ? d.dv : d.du).normalized();
  Vec3 n;
  return unitNormal(h, uvH, n) && std::abs(t.dot(n)) <= 1e-6;
}

// Parameters within rounding of a bound of the box are put on it.
Vec2 snapToBox(const Surface& s, const Vec2& uv) {
  Vec2 r = s.wrap(uv);
  for (int dir = 0; dir < 2; ++dir) {
    if (s.periodic(dir)) continue;
    const double lo = s.box().lower(dir), hi = s.box().upper(dir), e = 1e-9 * s.box().extent(dir);
    if (std::abs(r[dir] - lo) <= e) r[dir] = lo;
    if (std::abs(r[dir] - hi) <= e) r[dir] = hi;
  }
  return r;
}

}  // namespace

std::vector<ContactPoint> findContactPoints(const Surface& a, const Surface& b, const ContactOptions& o,
                                            ContactStats* statsOut) {
  const std::clock_t clock0 = std::clock();
  const SurfaceForms fa(a), fb(b);
  std::vector<ContactPoint> r = findContactPoints(fa, fb, o, statsOut);
  if (statsOut) statsOut->cpuSeconds = double(std::clock() - clock0) / CLOCKS_PER_SEC;
  return r;
}

std::vector<ContactPoint> findContactPoints(const SurfaceForms& fa, const SurfaceForms& fb, const ContactOptions& o,
                                            ContactStats* statsOut) {
  const std::clock_t clock0 = std::clock();
  ContactStats st;
  const Surface &a = fa.surface(), &b = fb.surface();
  const double size = std::max(a.size(), b.size());
  const double window = 1e-4 * size;  // common normals up to this long are roots
  std::vector<Candidate> candidates;
  // The boxes where a system ran out of budget: both cells' bounding boxes' common part.
  std::vector<std::pair<Vec3, Vec3>> unresolved;
  Vec3 regionLo, regionHi;
  auto region = [&](const Vec3& lo1, const Vec3& hi1, const Vec3& lo2, const Vec3& hi2) {
    regionLo = lo1.cwiseMax(lo2);
    regionHi = hi1.cwiseMin(hi2);
  };
  auto run = [&](std::vector<Bernstein> f, const std::vector<CellVariable>& vars, auto&& toCandidate) {
    ++st.systems;
    CellSolve r = solveCells(std::move(f), vars, o.solver, o.budget);
    if (r.overBudget) {
      ++st.overBudget;
      unresolved.emplace_back(regionLo, regionHi);
      return;
    }
    for (const SolverRoot& root : r.roots) {
      ++st.roots;
      Candidate c = toCandidate(root.x);
      c.certified = root.certified;
      candidates.push_back(c);
    }
  };

  // Interior tangencies: (u, v, u^, v^, mu).
  for (size_t i = 0; i < fa.cells().size(); ++i) {
    const SurfaceCell& ca = fa.cells()[i];
    const std::vector<int> mA = {0, 1}, mB = {2, 3};
    for (size_t j = 0; j < fb.cells().size(); ++j) {
      const SurfaceCell& cb = fb.cells()[j];
      if (!boxesMeet(ca.lo, ca.hi, cb.lo, cb.hi, window)) continue;
      if (!parallelPossible(fa.normalCone(i), fb.normalCone(j))) continue;
      const double m = window / std::max(maxNorm(fb.normal(j)), 1e-300);
      const Bernstein w = lift(ca.w, 5, mA), wh = lift(cb.w, 5, mB), mu = Bernstein::affine(5, 4, 0, 1);
      const Form3 nh = lift3(fb.normal(j), 5, mB);
      const Bernstein muwwh = (w * wh) * mu * (2 * m) - (w * wh) * m;  // mu over [-m, m]
      std::vector<Bernstein> f;
      for (int k = 0; k < 3; ++k) f.push_back(lift(ca.P[k], 5, mA) * wh - lift(cb.P[k], 5, mB) * w - muwwh * nh[k]);
      f.push_back(dot(lift3(fa.tangent(0, i), 5, mA), nh));
      f.push_back(dot(lift3(fa.tangent(1, i), 5, mA), nh));
      std::vector<CellVariable> vars;
      cellVariables(ca, vars);
      cellVariables(cb, vars);
      vars.push_back(muVariable(m));
      region(ca.lo, ca.hi, cb.lo, cb.hi);
      run(std::move(f), vars, [](const Eigen::VectorXd& x) { return Candidate{Vec2(x(0), x(1)), Vec2(x(2), x(3))}; });
    }
  }

  // An edge of O (the face with the boundary) tangent to H, and O's corners on H; oIsA says
  // which face O is.
  auto boundarySystems = [&](const SurfaceForms& fo, const SurfaceForms& fh, bool oIsA) {
    auto make = [oIsA](const Vec2& so, const Vec2& sh) { return oIsA ? Candidate{so, sh} : Candidate{sh, so}; };
    for (const CellEdge& e : fo.edges()) {
      if (e.seam) continue;
      const SurfaceCell& co = fo.cells()[e.cell];
      for (size_t j = 0; j < fh.cells().size(); ++j) {
        const SurfaceCell& ch = fh.cells()[j];
        if (!boxesMeet(co.lo, co.hi, ch.lo, ch.hi, window)) continue;
        if (!perpendicularPossible(e.cone, fh.normalCone(j))) continue;
        // (w, u^, v^, mu).
        const std::vector<int> mO = {0}, mH = {1, 2};
        const double m = window / std::max(maxNorm(fh.normal(j)), 1e-300);
        const Bernstein w = lift(e.w, 4, mO), wh = lift(ch.w, 4, mH), mu = Bernstein::affine(4, 3, 0, 1);
        const Form3 nh = lift3(fh.normal(j), 4, mH);
        const Bernstein muwwh = (w * wh) * mu * (2 * m) - (w * wh) * m;
        std::vector<Bernstein> f;
        for (int k = 0; k < 3; ++k) f.push_back(lift(e.P[k], 4, mO) * wh - lift(ch.P[k], 4, mH) * w - muwwh * nh[k]);
        f.push_back(dot(lift3(e.T, 4, mO), nh));
        std::vector<CellVariable> vars = {edgeVariable(e)};
        cellVariables(ch, vars);
        vars.push_back(muVariable(m));
        region(co.lo, co.hi, ch.lo, ch.hi);
        run(std::move(f), vars, [&](const Eigen::VectorXd& x) {
          Vec2 so;
          so[e.dir] = e.value;
          so[1 - e.dir] = x(0);
          return make(so, Vec2(x(1), x(2)));
        });
      }
    }
    for (const SurfaceCorner& k : fo.corners()) {
      for (size_t j = 0; j < fh.cells().size(); ++j) {
        const SurfaceCell& ch = fh.cells()[j];
        if (!boxesMeet(k.point, k.point, ch.lo, ch.hi, window)) continue;
        // (u^, v^, mu): X w^ - P^ - mu w^ n^ = 0.
        const double m = window / std::max(maxNorm(fh.normal(j)), 1e-300);
        const std::vector<int> mH = {0, 1};
        const Bernstein wh = lift(ch.w, 3, mH), mu = Bernstein::affine(3, 2, 0, 1);
        const Bernstein muwh = wh * mu * (2 * m) - wh * m;
        const Form3 nh = lift3(fh.normal(j), 3, mH);
        std::vector<Bernstein> f;
        for (int c = 0; c < 3; ++c) f.push_back(wh * k.point[c] - lift(ch.P[c], 3, mH) - muwh * nh[c]);
        std::vector<CellVariable> vars;
        cellVariables(ch, vars);
        vars.push_back(muVariable(m));
        region(k.point, k.point, ch.lo, ch.hi);
        run(std::move(f), vars, [&](const Eigen::VectorXd& x) { return make(k.uv, Vec2(x(0), x(1))); });
      }
    }
  };
  boundarySystems(fa, fb, true);
  boundarySystems(fb, fa, false);

  // An edge of A crossing an edge of B: (w, w^, mu), x - x^ = mu (x_w x x^_w^).
  for (const CellEdge& ea : fa.edges()) {
    if (ea.seam) continue;
    for (const CellEdge& eb : fb.edges()) {
      if (eb.seam) continue;
      const SurfaceCell &ca = fa.cells()[ea.cell], &cb = fb.cells()[eb.cell];
      if (!boxesMeet(ca.lo, ca.hi, cb.lo, cb.hi, window)) continue;
      const Form3 ta = lift3(ea.T, 3, {0}), tb = lift3(eb.T, 3, {1});
      const Form3 c = cross(ta, tb);
      const double m = window / std::max(maxNorm(c), 1e-300);
      const Bernstein w = lift(ea.w, 3, {0}), wh = lift(eb.w, 3, {1}), mu = Bernstein::affine(3, 2, 0, 1);
      const Bernstein muwwh = (w * wh) * mu * (2 * m) - (w * wh) * m;
      std::vector<Bernstein> f;
      for (int k = 0; k < 3; ++k) f.push_back(lift(ea.P[k], 3, {0}) * wh - lift(eb.P[k], 3, {1}) * w - muwwh * c[k]);
      region(ca.lo, ca.hi, cb.lo, cb.hi);
      run(std::move(f), {edgeVariable(ea), edgeVariable(eb), muVariable(m)}, [&](const Eigen::VectorXd& x) {
        Vec2 sa, sb;
        sa[ea.dir] = ea.value;
        sa[1 - ea.dir] = x(0);
        sb[eb.dir] = eb.value;
        sb[1 - eb.dir] = x(1);
        return Candidate{sa, sb};
      });
    }
  }

  // Filter, merge, classify.
  std::vector<ContactPoint> points;
  std::vector<bool> certified;
  for (const Candidate& cand : candidates) {
    const Vec2 ua = snapToBox(a, cand.uvA), ub = snapToBox(b, cand.uvB);
    if (!a.contains(ua, 1e-9 * std::max(a.box().extent(0), a.box().extent(1))) ||
        !b.contains(ub, 1e-9 * std::max(b.box().extent(0), b.box().extent(1))))
      continue;
    const Vec3 pa = a.point(ua), pb = b.point(ub);
    const double gap = (pa - pb).norm();
    if (gap > o.tolerance * size) continue;
    const Vec3 p = 0.5 * (pa + pb);
    bool merged = false;
    for (size_t i = 0; i < points.size() && !merged; ++i) {
      const double radius = (cand.certified && certified[i] ? 1e-7 : 1e-4) * size;
      if ((points[i].point - p).norm() > radius) continue;
      merged = true;
      if (gap < points[i].gap || (cand.certified && !certified[i])) {
        points[i].uvA = ua;
        points[i].uvB = ub;
        points[i].point = p;
        points[i].gap = gap;
        certified[i] = cand.certified || certified[i];
      }
    }
    if (merged) continue;
    ContactPoint c;
    c.point = p;
    c.uvA = ua;
    c.uvB = ub;
    c.gap = gap;
    points.push_back(c);
    certified.push_back(cand.certified);
  }
  for (ContactPoint& c : points) {
    int sidesA = 0, sidesB = 0;
    bool poleA = false, poleB = false;
    c.boundaryA = boundaryNames(a, c.uvA, sidesA, poleA);
    c.boundaryB = boundaryNames(b, c.uvB, sidesB, poleB);
    if (sidesA == 2 || poleA)
      c.place = ContactPlace::CornerA;
    else if (sidesB == 2 || poleB)
      c.place = ContactPlace::CornerB;
    else if (sidesA == 1 && sidesB == 1)
      c.place = ContactPlace::Edges;
    else if (sidesA == 1)
      c.place = ContactPlace::EdgeA;
    else if (sidesB == 1)
      c.place = ContactPlace::EdgeB;
    else
      c.place = ContactPlace::Interior;
    for (const auto& [lo, hi] : unresolved)
      c.unresolved = c.unresolved || ((c.point.array() >= lo.array() - window).all() &&
                                      (c.point.array() <= hi.array() + window).all());
    const Classification k = classify(a, b, c.uvA, c.uvB, c.point);
    c.tangent = k.tangent;
    c.isolated = k.isolated;
    c.degenerate = k.degenerate;
    c.branches = k.branches;
  }
  // A point on curves is a contact only where the faces, or an edge and the other face, are
  // tangent; elsewhere (a curve through a corner) it is only a point of a curve.
  points.erase(std::remove_if(points.begin(), points.end(),
                              [&](const ContactPoint& c) {
                                if (c.isolated || c.tangent) return false;
                                if (c.place == ContactPlace::EdgeA) return !edgeTangent(a, c.uvA, c.boundaryA, b, c.uvB);
                                if (c.place == ContactPlace::EdgeB) return !edgeTangent(b, c.uvB, c.boundaryB, a, c.uvA);
                                return true;
                              }),
               points.end());
  std::sort(points.begin(), points.end(), [](const ContactPoint& x, const ContactPoint& y) {
    return std::make_tuple(static_cast<int>(x.place), x.point.x(), x.point.y(), x.point.z()) <
           std::make_tuple(static_cast<int>(y.place), y.point.x(), y.point.y(), y.point.z());
  });
  st.cpuSeconds = double(std::clock() - clock0) / CLOCKS_PER_SEC;
  if (statsOut) *statsOut = st;
  return points;
}

}  // namespace tracer
