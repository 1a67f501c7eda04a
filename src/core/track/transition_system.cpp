#include "tracer/track/transition_system.h"

#include <algorithm>
#include <memory>
#include <set>

#include <stdexcept>

#include "tracer/core/error.h"
#include "tracer/track/motion_forms.h"

namespace tracer {
namespace {

// Component c (0..3: w x, w y, w z, w) of a Bezier patch as a 2-variable polynomial.
Bernstein component(const BezierPatch& p, int c) {
  Bernstein r({p.degreeU, p.degreeV});
  for (int i = 0; i <= p.degreeU; ++i)
    for (int j = 0; j <= p.degreeV; ++j) r.at({i, j}) = p.pole(i, j)[c];
  return r;
}

// The patch of `patches` holding the cell, restricted to it (cell inside one patch).
std::vector<Bernstein> restrictedPatch(const BezierPatches& patches, const ParamBox& cell) {
  const double um = 0.5 * (cell.u0 + cell.u1), vm = 0.5 * (cell.v0 + cell.v1);
  const BezierPatch& p = patches.patch(patches.locateU(um), patches.locateV(vm));
  const double a0 = (cell.u0 - p.u0) / (p.u1 - p.u0), a1 = (cell.u1 - p.u0) / (p.u1 - p.u0);
  const double b0 = (cell.v0 - p.v0) / (p.v1 - p.v0), b1 = (cell.v1 - p.v0) / (p.v1 - p.v0);
  std::vector<Bernstein> r;
  for (int c = 0; c < 4; ++c) r.push_back(component(p, c).restricted(0, a0, a1).restricted(1, b0, b1));
  return r;
}

// Breakpoints in [lo, hi] from a knot list, ends included.
void addBreaks(std::set<double>& out, const std::vector<double>& knots, double lo, double hi) {
  for (double k : knots)
    if (k > lo && k < hi) out.insert(k);
}

std::vector<double> finish(std::set<double> b, double lo, double hi) {
  b.insert(lo);
  b.insert(hi);
  std::vector<double> r;
  for (double x : b)
    if (r.empty() || x - r.back() > 1e-12 * (hi - lo)) r.push_back(x);
  r.back() = hi;
  return r;
}

}  // namespace

void divideBoundaryFactors(std::vector<Bernstein>& v, int k) {
  for (int guard = 0; guard < 4; ++guard) {
    const int d = v[0].degree(k);
    if (d == 0) return;
    double scale = 0;
    for (const Bernstein& p : v)
      for (double c : p.coeffs()) scale = std::max(scale, std::abs(c));
    if (scale == 0) return;
    bool divided = false;
    for (int end : {0, d}) {
      bool zero = true;
      for (const Bernstein& p : v) {
        const size_t sk = p.stride(k);
        for (size_t f = 0; f < p.size() && zero; ++f)
          if (static_cast<int>((f / sk) % (d + 1)) == end && std::abs(p.coeffs()[f]) > 1e-11 * scale) zero = false;
      }
      if (!zero) continue;
      for (Bernstein& p : v) {
        std::vector<int> deg = p.degrees();
        deg[k] = d - 1;
        Bernstein q(deg);
        const size_t sk = p.stride(k), qk = q.stride(k);
        for (size_t f = 0; f < q.size(); ++f) {
          const int j = static_cast<int>((f / qk) % d);
          const size_t outer = f / (qk * d), inner = f % qk;
          const int src = end == 0 ? j + 1 : j;
          const double c = p.coeffs()[outer * sk * (d + 1) + src * sk + inner];
          q.coeffs()[f] = end == 0 ? c * d / (j + 1) : c * d / (d - j);
        }
        p = std::move(q);
      }
      divided = true;
      break;
    }
    if (!divided) return;
  }
}

Bernstein sliceVariable(const Bernstein& p, int k, int end) {
  // The coefficients of the layer idx_k = 0 (end 0) or idx_k = degree (end 1): the
  // polynomial's restriction to the face x_k = end of the box.
  std::vector<int> deg;
  for (int j = 0; j < p.vars(); ++j)
    if (j != k) deg.push_back(p.degree(j));
  Bernstein r(deg);
  const int layer = end == 0 ? 0 : p.degree(k);
  const size_t sk = p.stride(k), dk = static_cast<size_t>(p.degree(k)) + 1;
  for (size_t f = 0; f < r.size(); ++f) {
    const size_t outer = f / sk, inner = f % sk;  // r's strides below k equal p's
    r.coeffs()[f] = p.coeffs()[outer * sk * dk + layer * sk + inner];
  }
  return r;
}

Bernstein liftVariables(const Bernstein& p, int vars, const std::vector<int>& map) {
  std::vector<int> deg(vars, 0);
  for (int k = 0; k < p.vars(); ++k) deg[map[k]] = p.degree(k);
  Bernstein r(deg);
  std::vector<int> src(p.vars(), 0), dst(vars, 0);
  for (size_t f = 0; f < p.size(); ++f) {
    size_t rest = f;
    for (int k = p.vars() - 1; k >= 0; --k) {
      src[k] = static_cast<int>(rest % (p.degree(k) + 1));
      rest /= p.degree(k) + 1;
    }
    for (int k = 0; k < p.vars(); ++k) dst[map[k]] = src[k];
    r.at(dst) = p.coeffs()[f];
  }
  return r;
}

const RigidMotion* systemFrame(const DeformingSurface& a, const DeformingSurface& b) {
  if (a.motion() && !b.motion()) return a.motion();
  if (b.motion() && !a.motion()) return b.motion();
  return nullptr;
}

std::vector<DeformedCell> deformedCells(const DeformingSurface& s, double t0, double t1, const RigidMotion* frame) {
  const Surface& base = s.base();
  const OffsetField& field = s.field();
  const ParamBox& box = base.box();
  std::set<double> bu, bv;
  addBreaks(bu, base.patches().knots(0), box.u0, box.u1);
  addBreaks(bv, base.patches().knots(1), box.v0, box.v1);
  if (const BezierPatches* fp = field.bezierPatches()) {
    addBreaks(bu, fp->knots(0), box.u0, box.u1);
    addBreaks(bv, fp->knots(1), box.v0, box.v1);
  }
  const Surface* target = field.morphTarget();
  if (target) {
    // Target knots, pulled back through the affine map.
    const Vec2 o = field.targetParameter(Vec2(box.u0, box.v0));
    const Vec2 e = field.targetParameter(Vec2(box.u1, box.v1));
    for (double k : target->patches().knots(0)) bu.insert(box.u0 + (k - o.x()) / (e.x() - o.x()) * box.extent(0));
    for (double k : target->patches().knots(1)) bv.insert(box.v0 + (k - o.y()) / (e.y() - o.y()) * box.extent(1));
    for (auto* b : {&bu, &bv}) {
      const double lo = b == &bu ? box.u0 : box.v0, hi = b == &bu ? box.u1 : box.v1;
      for (auto it = b->begin(); it != b->end();) it = (*it <= lo || *it >= hi) ? b->erase(it) : std::next(it);
    }
  }
  const std::vector<double> us = finish(bu, box.u0, box.u1), vs = finish(bv, box.v0, box.v1);
  const Bernstein tLocal = Bernstein::affine(3, 2, t0, t1);
  // A rigid motion: the body's forms moved by the motion's forms on [t0, t1] (motion_forms.h),
  // which the callers keep within one time piece (timePieces).
  // In `frame`, the inverse of its motion after the surface's own (none where they are one).
  std::unique_ptr<MotionForms> motion, inverse;
  auto forms = [&](const RigidMotion& m, bool inv) {
    if (!m.breaks(std::min(t0, t1), std::max(t0, t1)).empty())
      throw std::logic_error("deformedCells: a rigid motion's time range must lie in one of its time pieces");
    return std::make_unique<MotionForms>(motionForms(m, t0, t1, inv));
  };
  if (s.motion() != frame) {
    if (s.motion()) motion = forms(*s.motion(), false);
    if (frame) inverse = forms(*frame, true);
  }

  std::vector<DeformedCell> cells;
  for (size_t i = 0; i + 1 < us.size(); ++i) {
    for (size_t j = 0; j + 1 < vs.size(); ++j) {
      DeformedCell c;
      c.box = {us[i], us[i + 1], vs[j], vs[j + 1]};
      const std::vector<Bernstein> x = restrictedPatch(base.patches(), c.box);  // w x, w
      // A non-rational patch's weight is 1: of degree 0, so that no product carries its
      // (constant) coefficients at the patch's degrees.
      const Bernstein w = base.patches().rational() ? liftVariables(x[3], 3, {0, 1}) : Bernstein({0, 0, 0}, 1.0);
      Bernstein P[3];
      for (int k = 0; k < 3; ++k) P[k] = liftVariables(x[k], 3, {0, 1});
      switch (field.kind()) {
        case FieldKind::Static:
          for (int k = 0; k < 3; ++k) c.N[k] = P[k];
          c.D = w;
          break;
        case FieldKind::Translation: {
          const Vec3 u = field.constant();
          for (int k = 0; k < 3; ++k) c.N[k] = P[k] + tLocal * w * u[k];
          c.D = w;
          break;
        }
        case FieldKind::NormalOffset:
        case FieldKind::Poles: {
          Eigen::Matrix3d A;
          Vec3 b;
          if (field.affineInPoint(A, b)) {
            // U = A x + b exactly: w U = A (w x) + b w, of the base's own degrees.
            for (int k = 0; k < 3; ++k) {
              Bernstein wu = w * b[k];
              for (int j = 0; j < 3; ++j)
                if (A(k, j) != 0) wu = wu + P[j] * A(k, j);
              c.N[k] = P[k] + tLocal * wu;
            }
            c.D = w;
            break;
          }
          const std::vector<Bernstein> f = restrictedPatch(*field.bezierPatches(), c.box);  // non-rational
          for (int k = 0; k < 3; ++k) c.N[k] = P[k] + tLocal * w * liftVariables(f[k], 3, {0, 1});
          c.D = w;
          break;
        }
        case FieldKind::Morph: {
          const Vec2 a = field.targetParameter(Vec2(c.box.u0, c.box.v0));
          const Vec2 b = field.targetParameter(Vec2(c.box.u1, c.box.v1));
          const std::vector<Bernstein> y = restrictedPatch(target->patches(), {a.x(), b.x(), a.y(), b.y()});
          const Bernstein v = target->patches().rational() ? liftVariables(y[3], 3, {0, 1}) : Bernstein({0, 0, 0}, 1.0);
          const Bernstein oneMinusT = Bernstein::affine(3, 2, 1 - t0, 1 - t1);
          for (int k = 0; k < 3; ++k) c.N[k] = oneMinusT * P[k] * v + tLocal * liftVariables(y[k], 3, {0, 1}) * w;
          c.D = w * v;
          break;
        }
      }
      if (motion) applyMotion(*motion, c.N, c.D, 3, 2);
      if (inverse) applyMotion(*inverse, c.N, c.D, 3, 2);
      // X over the cell and the time range lies in the hull of the control points N / D at
      // t0 and t1 (X is a convex combination in t for fixed s; weights are positive).
      const Bernstein Ds = c.D.elevated(c.N[0].degrees());
      const Bernstein Ns[3] = {c.N[0].elevated(Ds.degrees()), c.N[1].elevated(Ds.degrees()),
                               c.N[2].elevated(Ds.degrees())};
      c.lo = Vec3::Constant(1e300);
      c.hi = Vec3::Constant(-1e300);
      for (size_t f = 0; f < Ds.size(); ++f) {
        Vec3 q;
        for (int k = 0; k < 3; ++k) q[k] = Ns[k].coeffs()[f] / Ds.coeffs()[f];
        c.lo = c.lo.cwiseMin(q);
        c.hi = c.hi.cwiseMax(q);
      }
      cells.push_back(std::move(c));
    }
  }
  return cells;
}

std::vector<Bernstein> tangentNumerator(const Bernstein (&N)[3], const Bernstein& D, int dir) {
  std::vector<Bernstein> r;
  const Bernstein Di = D.derivative(dir);
  for (int k = 0; k < 3; ++k) r.push_back(N[k].derivative(dir) * D - N[k] * Di);
  return r;
}

std::vector<Bernstein> transitionSystem(const DeformedCell& a, const DeformedCell& b) {
  // A in variables (0, 1, 4), B in (2, 3, 4).
  const std::vector<int> mapA = {0, 1, 4}, mapB = {2, 3, 4};
  std::vector<Bernstein> A0 = tangentNumerator(a, 0), A1 = tangentNumerator(a, 1);
  std::vector<Bernstein> B0 = tangentNumerator(b, 0), B1 = tangentNumerator(b, 1);
  for (auto* v : {&A0, &A1})
    for (Bernstein& p : *v) p = liftVariables(p, 5, mapA);
  for (auto* v : {&B0, &B1})
    for (Bernstein& p : *v) p = liftVariables(p, 5, mapB);
  // X_0 vanishes on a singular row of A (and so does B's normal on one of B's).
  for (int k : {0, 1}) divideBoundaryFactors(A0, k);
  const Bernstein Da = liftVariables(a.D, 5, mapA), Db = liftVariables(b.D, 5, mapB);
  std::vector<Bernstein> f;
  for (int k = 0; k < 3; ++k)
    f.push_back(liftVariables(b.N[k], 5, mapB) * Da - liftVariables(a.N[k], 5, mapA) * Db);
  // B's normal numerator B0 x B1, shared by both triple products.
  std::vector<Bernstein> n = {B0[1] * B1[2] - B0[2] * B1[1], B0[2] * B1[0] - B0[0] * B1[2],
                             B0[0] * B1[1] - B0[1] * B1[0]};
  for (int k : {2, 3}) divideBoundaryFactors(n, k);
  for (int k : {0, 1}) divideBoundaryFactors(A1, k);
  for (const auto* Ai : {&A0, &A1}) f.push_back((*Ai)[0] * n[0] + (*Ai)[1] * n[1] + (*Ai)[2] * n[2]);
  return f;
}

std::vector<Bernstein> translationSystem(const CellPart& a, const CellPart& b, const Vec3& e1, const Vec3& e2,
                                         const double (&lo)[4], const double (&hi)[4]) {
  // A form of one side, restricted to that side's ranges (variables 0, 1 of the side).
  auto cut = [&](const Bernstein& p, int side) {
    Bernstein r = p;
    for (int k = 0; k < 2; ++k)
      if (r.degree(k) > 0) r.restrictTo(k, lo[2 * side + k], hi[2 * side + k]);
    return r;
  };
  // e . P of a cell (the weight raised to P's degrees, so that both products below have the
  // same degrees).
  auto along = [](const CellPart& c, const Vec3& e) {
    Bernstein r = c.P[0] * e[0];
    r.axpy(e[1], c.P[1]).axpy(e[2], c.P[2]);
    return r;
  };
  const Bernstein wa = cut(a.w.elevated(a.P[0].degrees()), 0), wb = cut(b.w.elevated(b.P[0].degrees()), 1);
  std::vector<Bernstein> f;
  for (const Vec3* e : {&e1, &e2}) {
    Bernstein r = outer(wa, cut(along(b, *e), 1));
    r.axpy(-1.0, outer(cut(along(a, *e), 0), wb));
    f.push_back(std::move(r));
  }
  const Form3 n = {cut(b.normal[0], 1), cut(b.normal[1], 1), cut(b.normal[2], 1)};
  for (const Form3& T : a.tangent) f.push_back(outerDot({cut(T[0], 0), cut(T[1], 0), cut(T[2], 0)}, n));
  return f;
}

bool relativeTranslation(const DeformingSurface& a, const DeformingSurface& b, Vec3& W) {
  for (const DeformingSurface* s : {&a, &b}) {
    const FieldKind k = s->field().kind();
    if (s->motion() || (k != FieldKind::Static && k != FieldKind::Translation)) return false;
  }
  W = a.field().constant() - b.field().constant();
  return W.norm() > 0;
}

Eigen::Matrix3d motionFrame(const Vec3& W) {
  const Vec3 d = W.normalized(), e1 = d.unitOrthogonal(), e2 = d.cross(e1);
  Eigen::Matrix3d R;
  R.row(0) = e1;
  R.row(1) = e2;
  R.row(2) = d;
  return R;
}

void frameHull(const Bernstein (&P)[3], const Bernstein& w, const Eigen::Matrix3d& R, Vec3& lo, Vec3& hi) {
  const Bernstein wf = w.degrees() == P[0].degrees() ? w : w.elevated(P[0].degrees());
  lo = Vec3::Constant(1e300);
  hi = Vec3::Constant(-1e300);
  for (size_t f = 0; f < wf.size(); ++f) {
    const Vec3 y = R * Vec3(P[0].coeffs()[f], P[1].coeffs()[f], P[2].coeffs()[f]) / wf.coeffs()[f];
    lo = lo.cwiseMin(y);
    hi = hi.cwiseMax(y);
  }
}

}  // namespace tracer
