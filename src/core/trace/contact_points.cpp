#include "tracer/trace/contact_points.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <ctime>
#include <map>
#include <tuple>

#include "tracer/core/tangent_coordinates.h"
#include "tracer/trace/cell_solve.h"
#include "tracer/trace/constrained_curve.h"
#include "tracer/trace/surface_cells.h"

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

// A bound on a vector form's norm over its box: each component lies between its smallest and
// largest coefficient.
double maxNorm(const Form3& f) {
  double sum = 0;
  for (const Bernstein& p : f) {
    const double m = std::max(std::abs(p.minCoeff()), std::abs(p.maxCoeff()));
    sum += m * m;
  }
  return std::sqrt(sum);
}

bool boxesMeet(const Vec3& lo1, const Vec3& hi1, const Vec3& lo2, const Vec3& hi2, double slack) {
  return !(((lo1.array() - slack) > hi2.array()).any() || ((lo2.array() - slack) > hi1.array()).any());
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

void partVariables(const CellPart& c, std::vector<CellVariable>& vars) {
  for (int dir = 0; dir < 2; ++dir) {
    CellVariable v;
    v.lo = c.box.lower(dir);
    v.hi = c.box.upper(dir);
    v.shrinkLo = c.pole[dir][0];
    v.shrinkHi = c.pole[dir][1];
    vars.push_back(v);
  }
}

// Cell pairs are split into parts at most this many times (to 1/8 of a cell).
constexpr int kPartDepth = 3;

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
    st.boxes += r.overBudget ? o.budget : r.stats.boxes;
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

  // The other face's side of x - x^ = mu n^ (homogeneous: P w^ - P^ w - mu w w^ n^): w^ n^,
  // with w^ and P^ raised to its degrees (2 variables).
  struct HSide {
    Form3 wn, P;
    Bernstein w;
    double m;  // the mu window: |mu n^| up to `window`
  };
  auto hSide = [&](const Bernstein (&P)[3], const Bernstein& w, const Form3& n) {
    HSide h;
    std::vector<int> deg = w.degrees();
    for (int k = 0; k < 3; ++k) {
      h.wn[k] = w * n[k];
      for (size_t v = 0; v < deg.size(); ++v)
        deg[v] = std::max({deg[v], h.wn[k].degree(static_cast<int>(v)), P[k].degree(static_cast<int>(v))});
    }
    for (int k = 0; k < 3; ++k) {
      h.wn[k] = h.wn[k].elevated(deg);
      h.P[k] = P[k].elevated(deg);
    }
    h.w = w.elevated(deg);
    h.m = window / std::max(maxNorm(n), 1e-300);
    return h;
  };
  // f_k = P_k(x) w^(y) - w(x) P^_k(y) - mu w(x) (w^ n^)_k(y), mu over [-m, m] (last).
  auto contactEquations = [&](const Bernstein (&P)[3], const Bernstein& w, const HSide& h) {
    std::vector<Bernstein> f;
    const Bernstein wo = w.elevated(P[0].degrees());
    for (int k = 0; k < 3; ++k) {
      Bernstein base = outer(P[k], h.w);
      base.axpy(-1.0, outer(wo, h.P[k]));
      f.push_back(minusWindow(base, outer(wo, h.wn[k]), h.m));
    }
    return f;
  };

  // Interior tangencies: (u, v, u^, v^, mu), on pairs of cell parts whose normals can be
  // parallel; the tangency equations (cheap) first, one of one sign ruling the pair out.
  auto parallel = [](const CellPart& pa, const CellPart& pb) { return parallelPossible(pa.normalCone, pb.normalCone); };
  // B's side per part of B (a part meets many of A's), by its cell and its box's corner.
  std::map<std::tuple<size_t, double, double, double>, HSide> hSides;
  auto tangency = [&](const CellPart& ca, const CellPart& cb) {
    Bernstein tu = outerDot(ca.tangent[0], cb.normal), tv = outerDot(ca.tangent[1], cb.normal);
    if (tu.excludesZero() || tv.excludesZero()) return;
    const auto key = std::make_tuple(cb.cell, cb.box.u0, cb.box.v0, cb.box.u1);
    auto it = hSides.find(key);
    if (it == hSides.end()) it = hSides.emplace(key, hSide(cb.P, cb.w, cb.normal)).first;
    const HSide& h = it->second;
    std::vector<Bernstein> f = contactEquations(ca.P, ca.w, h);
    f.push_back(tu.embedded(5, 0));
    f.push_back(tv.embedded(5, 0));
    std::vector<CellVariable> vars;
    partVariables(ca, vars);
    partVariables(cb, vars);
    vars.push_back(muVariable(h.m));
    region(ca.lo, ca.hi, cb.lo, cb.hi);
    run(std::move(f), vars, [](const Eigen::VectorXd& x) { return Candidate{Vec2(x(0), x(1)), Vec2(x(2), x(3))}; });
  };
  for (size_t i = 0; i < fa.cells().size(); ++i) {
    const SurfaceCell& ca = fa.cells()[i];
    for (size_t j = 0; j < fb.cells().size(); ++j) {
      const SurfaceCell& cb = fb.cells()[j];
      if (!boxesMeet(ca.lo, ca.hi, cb.lo, cb.hi, window)) continue;
      refinePairs(fa.part(i), fb.part(j), window, kPartDepth, parallel, tangency);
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
        Bernstein g = outerDot(e.T, fh.normal(j));
        if (g.excludesZero()) continue;
        const HSide h = hSide(ch.P, ch.w, fh.normal(j));
        std::vector<Bernstein> f = contactEquations(e.P, e.w, h);
        f.push_back(g.embedded(4, 0));
        std::vector<CellVariable> vars = {edgeVariable(e)};
        cellVariables(ch, vars);
        vars.push_back(muVariable(h.m));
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
        const HSide h = hSide(ch.P, ch.w, fh.normal(j));
        std::vector<Bernstein> f;
        for (int c = 0; c < 3; ++c) {
          Bernstein base = h.w * k.point[c];
          base.axpy(-1.0, h.P[c]);
          f.push_back(minusWindow(base, h.wn[c], h.m));
        }
        std::vector<CellVariable> vars;
        cellVariables(ch, vars);
        vars.push_back(muVariable(h.m));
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
      Form3 c;
      for (int k = 0; k < 3; ++k) {
        const int i = (k + 1) % 3, j = (k + 2) % 3;
        c[k] = outer(ea.T[i], eb.T[j]);
        c[k].axpy(-1.0, outer(ea.T[j], eb.T[i]));
      }
      const double m = window / std::max(maxNorm(c), 1e-300);
      const Bernstein ww = outer(ea.w, eb.w);
      std::vector<Bernstein> f;
      for (int k = 0; k < 3; ++k) {
        Bernstein X = ww * c[k];
        Bernstein base = outer(ea.P[k], eb.w) - outer(ea.w, eb.P[k]);
        std::vector<int> deg = X.degrees();
        for (int v = 0; v < 2; ++v) deg[v] = std::max(deg[v], base.degree(v));
        f.push_back(minusWindow(base.elevated(deg), X.elevated(deg), m));
      }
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
