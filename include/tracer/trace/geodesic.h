// Geodesics of a parametric surface: x = (u, v, u', v') with
// (u'', v'') = -G^-1 [a . S_u; a . S_v],  a = S_uu u'^2 + 2 S_uv u' v' + S_vv v'^2,
// which is S_ij = Gamma^k_ij S_k + L_ij N solved for the Christoffel symbols (G the first
// fundamental form). The velocity is renormalised to unit speed after each step.
#pragma once

#include "tracer/geometry/surface.h"
#include "tracer/trace/integrator.h"

namespace tracer {

class GeodesicCurve : public OdeCurve {
 public:
  explicit GeodesicCurve(const Surface& s) : surface_(s) {}
  int dim() const override { return 4; }
  bool velocity(const VecX& x, VecX& v) const override;
  bool project(VecX& x) const override;  // unit speed
  void wrap(VecX& x) const override;
  Vec3 point(const VecX& x) const override { return surface_.point(x.head<2>()); }
  int uvCount() const override { return 1; }
  std::vector<DomainBound> bounds() const override;
  double size() const override { return surface_.size(); }

 private:
  const Surface& surface_;
};

// The geodesic from uv along the tangent vector `direction` (3D, projected on the tangent
// plane) for `length` (or until a stop of options). Throws DegenerateGeometry when the
// direction is parallel to the normal.
TracedCurve geodesic(const Surface& surface, const Vec2& uv, const Vec3& direction, double length,
                     const TraceOptions& options = {});

}  // namespace tracer
