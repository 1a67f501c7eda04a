#include "tracer/trace/intersection_seeds.h"

#include <cmath>
#include <ctime>

#include "tracer/trace/cell_solve.h"
#include "tracer/trace/surface_cells.h"

namespace tracer {
namespace {

bool boxesMeet(const Vec3& lo1, const Vec3& hi1, const Vec3& lo2, const Vec3& hi2, double slack) {
  return !(((lo1.array() - slack) > hi2.array()).any() || ((lo2.array() - slack) > hi1.array()).any());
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

}  // namespace

std::vector<VecX> intersectionSeeds(const Surface& a, const Surface& b, const SeedOptions& o, SeedStats* statsOut) {
  const std::clock_t clock0 = std::clock();
  const SurfaceForms fa(a), fb(b);
  std::vector<VecX> r = intersectionSeeds(fa, fb, o, statsOut);
  if (statsOut) statsOut->cpuSeconds = double(std::clock() - clock0) / CLOCKS_PER_SEC;
  return r;
}

std::vector<VecX> intersectionSeeds(const SurfaceForms& fa, const SurfaceForms& fb, const SeedOptions& o,
                                    SeedStats* statsOut) {
  const std::clock_t clock0 = std::clock();
  SeedStats st;
  const Surface &a = fa.surface(), &b = fb.surface();
  const double size = std::max(a.size(), b.size()), slack = 1e-9 * size;
  std::vector<VecX> seeds;
  auto keep = [&](const Vec2& ua, const Vec2& ub) {
    const Vec2 wa = a.wrap(ua), wb = b.wrap(ub);
    if (!a.contains(wa, 1e-9 * std::max(a.box().extent(0), a.box().extent(1))) ||
        !b.contains(wb, 1e-9 * std::max(b.box().extent(0), b.box().extent(1))))
      return;
    if ((a.point(wa) - b.point(wb)).norm() > 1e-9 * size) return;
    VecX x(4);
    x << wa, wb;
    seeds.push_back(x);
  };
  auto run = [&](std::vector<Bernstein> f, const std::vector<CellVariable>& vars, auto&& found) {
    ++st.systems;
    const CellSolve r = solveCells(std::move(f), vars, o.solver, o.budget);
    st.boxes += r.overBudget ? o.budget : r.stats.boxes;
    if (r.overBudget) {
      ++st.overBudget;
      return;
    }
    st.roots += static_cast<long>(r.roots.size());
    for (const SolverRoot& root : r.roots) found(root.x);
  };

  // P(x) w^(y) - w(x) P^(y), each side's weight raised to its numerator's degrees.
  auto coincidence = [](const Bernstein (&P)[3], const Bernstein& w, const Bernstein (&Ph)[3], const Bernstein& wh) {
    const Bernstein wo = w.elevated(P[0].degrees()), who = wh.elevated(Ph[0].degrees());
    std::vector<Bernstein> f;
    for (int k = 0; k < 3; ++k) {
      Bernstein e = outer(P[k], who);
      e.axpy(-1.0, outer(wo, Ph[k]));
      f.push_back(std::move(e));
    }
    return f;
  };

  // Boundary and seam crossings: an iso-line of O against a cell of H, (w, u^, v^).
  auto crossings = [&](const SurfaceForms& fo, const SurfaceForms& fh, bool oIsA) {
    for (const CellEdge& e : fo.edges()) {
      const SurfaceCell& co = fo.cells()[e.cell];
      for (const SurfaceCell& ch : fh.cells()) {
        if (!boxesMeet(co.lo, co.hi, ch.lo, ch.hi, slack)) continue;
        std::vector<Bernstein> f = coincidence(e.P, e.w, ch.P, ch.w);
        CellVariable wv;
        wv.lo = e.w0;
        wv.hi = e.w1;
        std::vector<CellVariable> vars = {wv};
        cellVariables(ch, vars);
        run(std::move(f), vars, [&](const Eigen::VectorXd& x) {
          const Vec2 so = e.parameters((x(0) - e.w0) / (e.w1 - e.w0)), sh(x(1), x(2));
          oIsA ? keep(so, sh) : keep(sh, so);
        });
      }
    }
  };
  crossings(fa, fb, true);
  crossings(fb, fa, false);

  // Critical points of A's u (dir 0: x_v . n^ = 0) and v (dir 1: x_u . n^ = 0), (u, v, u^, v^),
  // on pairs of cell parts where x_v (x_u) can be normal to n^.
  for (int dir = 0; dir < 2; ++dir) {
    const int along = 1 - dir;  // the tangent is along x_along where s_dir is critical
    auto possible = [along](const CellPart& pa, const CellPart& pb) {
      return perpendicularPossible(pa.tangentCone[along], pb.normalCone);
    };
    auto critical = [&](const CellPart& ca, const CellPart& cb) {
      // The tangent condition first, cheap: of one sign, it rules the pair out.
      Bernstein g = outerDot(ca.tangent[along], cb.normal);
      if (g.excludesZero()) return;
      std::vector<Bernstein> f = coincidence(ca.P, ca.w, cb.P, cb.w);
      f.push_back(std::move(g));
      std::vector<CellVariable> vars;
      partVariables(ca, vars);
      partVariables(cb, vars);
      run(std::move(f), vars, [&](const Eigen::VectorXd& x) { keep(Vec2(x(0), x(1)), Vec2(x(2), x(3))); });
    };
    for (size_t i = 0; i < fa.cells().size(); ++i) {
      const SurfaceCell& ca = fa.cells()[i];
      for (size_t j = 0; j < fb.cells().size(); ++j) {
        const SurfaceCell& cb = fb.cells()[j];
        if (!boxesMeet(ca.lo, ca.hi, cb.lo, cb.hi, slack)) continue;
        refinePairs(fa.part(i), fb.part(j), slack, 3, possible, critical);
      }
    }
  }
  st.cpuSeconds = double(std::clock() - clock0) / CLOCKS_PER_SEC;
  if (statsOut) *statsOut = st;
  return seeds;
}

}  // namespace tracer
