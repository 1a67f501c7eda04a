#include "tracer/geometry/bezier_patches.h"

#include <GeomConvert_BSplineSurfaceToBezierSurface.hxx>
#include <Geom_BezierSurface.hxx>
#include <TColGeom_Array2OfBezierSurface.hxx>
#include <TColStd_Array1OfReal.hxx>

#include <algorithm>

#include "tracer/core/error.h"

namespace tracer {
namespace {

constexpr int kMaxDegree = 25;  // OCCT's own limit

// Bernstein basis values B_i^n(x) and their first two derivatives with respect to x.
struct Basis {
  double b[kMaxDegree + 1], d[kMaxDegree + 1], dd[kMaxDegree + 1];
};

// The Bernstein bases of degree N <= 3 in closed form (planes, quadrics, bicubic sheets), known
// at compile time: the same values as the triangle of bernstein() below, without its loops.
template <int N>
void fixedBasis(double x, double* b, double* d, double* dd) {
  const double y = 1 - x;
  if constexpr (N == 1) {
    b[0] = y, b[1] = x;
    d[0] = -1, d[1] = 1;
    dd[0] = dd[1] = 0;
  } else if constexpr (N == 2) {
    b[0] = y * y, b[1] = 2 * x * y, b[2] = x * x;
    d[0] = -2 * y, d[1] = 2 * (y - x), d[2] = 2 * x;
    dd[0] = 2, dd[1] = -4, dd[2] = 2;
  } else {
    static_assert(N == 3);
    b[0] = y * y * y, b[1] = 3 * x * y * y, b[2] = 3 * x * x * y, b[3] = x * x * x;
    d[0] = -3 * y * y, d[1] = 3 * y * (y - 2 * x), d[2] = 3 * x * (2 * y - x), d[3] = 3 * x * x;
    dd[0] = 6 * y, dd[1] = 6 * (x - 2 * y), dd[2] = 6 * (y - 2 * x), dd[3] = 6 * x;
  }
}

// Bernstein triangle up to level n; levels n-1 and n-2 give the derivatives.
void bernstein(int n, double x, int order, Basis& out) {
  switch (n) {  // the closed forms where they exist
    case 1:
      fixedBasis<1>(x, out.b, out.d, out.dd);
      return;
    case 2:
      fixedBasis<2>(x, out.b, out.d, out.dd);
      return;
    case 3:
      fixedBasis<3>(x, out.b, out.d, out.dd);
      return;
    default:
      break;
  }
  const double y = 1 - x;
  double level[kMaxDegree + 1], level1[kMaxDegree + 1], level2[kMaxDegree + 1];  // n, n-1, n-2
  level[0] = 1;
  level1[0] = level2[0] = n == 1 ? 1 : 0;
  if (n == 2) level2[0] = 1;
  for (int k = 1; k <= n; ++k) {
    level[k] = x * level[k - 1];
    for (int i = k - 1; i >= 1; --i) level[i] = y * level[i] + x * level[i - 1];
    level[0] = y * level[0];
    if (k == n - 1) std::copy(level, level + k + 1, level1);
    if (k == n - 2) std::copy(level, level + k + 1, level2);
  }
  std::copy(level, level + n + 1, out.b);
  if (order < 1) return;
  // dB_i^n = n (B_{i-1}^{n-1} - B_i^{n-1}), with B_{-1} = B_n^{n-1} = 0.
  for (int i = 0; i <= n; ++i) {
    const double left = i >= 1 ? level1[i - 1] : 0, right = i <= n - 1 ? level1[i] : 0;
    out.d[i] = n * (left - right);
  }
  if (order < 2) return;
  // ddB_i^n = n (n-1) (B_{i-2}^{n-2} - 2 B_{i-1}^{n-2} + B_i^{n-2}).
  for (int i = 0; i <= n; ++i) {
    const double a = (i >= 2) ? level2[i - 2] : 0;
    const double b = (i >= 1 && i - 1 <= n - 2) ? level2[i - 1] : 0;
    const double c = (i <= n - 2) ? level2[i] : 0;
    out.dd[i] = n * (n - 1) * (a - 2 * b + c);
  }
}

int locate(const std::vector<double>& knots, double x) {
  const auto it = std::upper_bound(knots.begin() + 1, knots.end() - 1, x);
  return static_cast<int>(it - knots.begin()) - 1;
}

template <int Order>
PatchEvaluator evaluatorFor(int du, int dv);  // below, beside the evaluations

}  // namespace

BezierPatches::BezierPatches(const Handle(Geom_BSplineSurface)& surface) {
  Handle(Geom_BSplineSurface) s = Handle(Geom_BSplineSurface)::DownCast(surface->Copy());
  if (s->IsUPeriodic()) s->SetUNotPeriodic();
  if (s->IsVPeriodic()) s->SetVNotPeriodic();
  if (s->UDegree() > kMaxDegree || s->VDegree() > kMaxDegree)
    throw InvalidInput("BezierPatches: degree above 25");
  GeomConvert_BSplineSurfaceToBezierSurface conv(s);
  const int nu = conv.NbUPatches(), nv = conv.NbVPatches();
  TColGeom_Array2OfBezierSurface patches(1, nu, 1, nv);
  conv.Patches(patches);
  TColStd_Array1OfReal uk(1, nu + 1), vk(1, nv + 1);
  conv.UKnots(uk);
  conv.VKnots(vk);
  uKnots_.assign(uk.begin(), uk.end());
  vKnots_.assign(vk.begin(), vk.end());
  rational_ = s->IsURational() || s->IsVRational();
  patches_.resize(static_cast<size_t>(nu) * nv);
  for (int i = 0; i < nu; ++i) {
    for (int j = 0; j < nv; ++j) {
      const Handle(Geom_BezierSurface)& b = patches(i + 1, j + 1);
      BezierPatch& p = patches_[i * nv + j];
      p.degreeU = b->UDegree();
      p.degreeV = b->VDegree();
      p.u0 = uKnots_[i], p.u1 = uKnots_[i + 1];
      p.v0 = vKnots_[j], p.v1 = vKnots_[j + 1];
      p.evaluators = {evaluatorFor<0>(p.degreeU, p.degreeV), evaluatorFor<1>(p.degreeU, p.degreeV),
                      evaluatorFor<2>(p.degreeU, p.degreeV)};
      p.poles.resize(static_cast<size_t>(p.degreeU + 1) * (p.degreeV + 1));
      for (int a = 0; a <= p.degreeU; ++a) {
        for (int c = 0; c <= p.degreeV; ++c) {
          const gp_Pnt P = b->Pole(a + 1, c + 1);
          const double w = b->Weight(a + 1, c + 1);
          p.poles[a * (p.degreeV + 1) + c] = Vec4(w * P.X(), w * P.Y(), w * P.Z(), w);
        }
      }
    }
  }
}

int BezierPatches::locateU(double u) const { return locate(uKnots_, u); }
int BezierPatches::locateV(double v) const { return locate(vKnots_, v); }

namespace {

// The homogeneous sums of one patch and the quotient rule, for a derivative order known at
// compile time (the branches on it leave the inner loops), and for degrees known at compile
// time where DU, DV > 0 (the loops unrolled; 0: the patch's own degrees). The sums are taken in
// the same order either way, so both give the same bits.
template <int Order, int DU = 0, int DV = 0>
void evaluatePatch(const BezierPatch& p, double u, double v, PatchJet& out) {
  const double su = 1 / (p.u1 - p.u0), sv = 1 / (p.v1 - p.v0);
  const int du = DU > 0 ? DU : p.degreeU, dv = DV > 0 ? DV : p.degreeV;
  Basis bu, bv;
  if constexpr (DU > 0)
    fixedBasis<DU>((u - p.u0) * su, bu.b, bu.d, bu.dd);
  else
    bernstein(du, (u - p.u0) * su, Order, bu);
  if constexpr (DV > 0)
    fixedBasis<DV>((v - p.v0) * sv, bv.b, bv.d, bv.dd);
  else
    bernstein(dv, (v - p.v0) * sv, Order, bv);
  // Homogeneous sums H, H_u, H_v, H_uu, H_uv, H_vv.
  Vec4 H = Vec4::Zero(), Hu = Vec4::Zero(), Hv = Vec4::Zero();
  Vec4 Huu = Vec4::Zero(), Huv = Vec4::Zero(), Hvv = Vec4::Zero();
  const int nv = dv + 1;
  for (int a = 0; a <= du; ++a) {
    Vec4 row = Vec4::Zero(), rowV = Vec4::Zero(), rowVV = Vec4::Zero();
    const Vec4* P = &p.poles[a * nv];
    for (int c = 0; c < nv; ++c) {
      row += bv.b[c] * P[c];
      if constexpr (Order >= 1) rowV += bv.d[c] * P[c];
      if constexpr (Order >= 2) rowVV += bv.dd[c] * P[c];
    }
    H += bu.b[a] * row;
    if constexpr (Order >= 1) {
      Hu += bu.d[a] * row;
      Hv += bu.b[a] * rowV;
    }
    if constexpr (Order >= 2) {
      Huu += bu.dd[a] * row;
      Huv += bu.d[a] * rowV;
      Hvv += bu.b[a] * rowVV;
    }
  }
  // Quotient rule for P = H.xyz / w.
  const double w = H.w();
  out.p = H.head<3>() / w;
  if constexpr (Order >= 1) {
    Hu *= su;
    Hv *= sv;
    out.du = (Hu.head<3>() - Hu.w() * out.p) / w;
    out.dv = (Hv.head<3>() - Hv.w() * out.p) / w;
  }
  if constexpr (Order >= 2) {
    Huu *= su * su;
    Huv *= su * sv;
    Hvv *= sv * sv;
    out.duu = (Huu.head<3>() - 2 * Hu.w() * out.du - Huu.w() * out.p) / w;
    out.dvv = (Hvv.head<3>() - 2 * Hv.w() * out.dv - Hvv.w() * out.p) / w;
    out.duv = (Huv.head<3>() - Hu.w() * out.dv - Hv.w() * out.du - Huv.w() * out.p) / w;
  }
}

// The evaluator of order `Order` for a patch of degrees (du, dv): unrolled for the degrees up to
// 3 (planes, quadrics, bicubic sheets), else the general loops.
template <int Order>
PatchEvaluator evaluatorFor(int du, int dv) {
  static constexpr PatchEvaluator kFixed[3][3] = {
      {evaluatePatch<Order, 1, 1>, evaluatePatch<Order, 1, 2>, evaluatePatch<Order, 1, 3>},
      {evaluatePatch<Order, 2, 1>, evaluatePatch<Order, 2, 2>, evaluatePatch<Order, 2, 3>},
      {evaluatePatch<Order, 3, 1>, evaluatePatch<Order, 3, 2>, evaluatePatch<Order, 3, 3>}};
  if (du >= 1 && du <= 3 && dv >= 1 && dv <= 3) return kFixed[du - 1][dv - 1];
  return evaluatePatch<Order>;
}

}  // namespace

void BezierPatches::evaluate(double u, double v, int order, PatchJet& out) const {
  const int i = locate(uKnots_, u), j = locate(vKnots_, v);
  const BezierPatch& p = patches_[i * countV() + j];
  p.evaluators[std::clamp(order, 0, 2)](p, u, v, out);
}

}  // namespace tracer
