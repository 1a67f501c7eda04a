#include "tracer/trace/silhouette.h"

#include <cmath>

#include "tracer/core/error.h"
#include "tracer/trace/constrained_curve.h"

namespace tracer {
namespace {

void checkView(const View& view) {
  if (view.eye.has_value() == view.direction.has_value())
    throw InvalidInput(
        "silhouette: give exactly one of eye (central view) and direction (parallel view)");
  if (view.eye && !view.eye->allFinite())
    throw InvalidInput("silhouette: the eye has NaN coordinates");
  if (view.direction && !(view.direction->norm() > 0 && view.direction->allFinite()))
    throw InvalidInput("silhouette: the view direction is zero or NaN");
}

// G = (x - Q) . grad f (central) or D . grad f (parallel), with its gradient from the Hessian
// of f: grad f + H (x - Q), or H D.
class ViewFunction : public ImplicitSurface {
 public:
  ViewFunction(ImplicitPtr f, const View& view) : f_(std::move(f)), view_(view) {}
  double evaluate(const Vec3& x, Vec3& grad) const override {
    Vec3 gf;
    f_->evaluate(x, gf);
    const Mat3 H = f_->hessian(x);
    if (view_.eye) {
      grad = gf + H * (x - *view_.eye);
      return (x - *view_.eye).dot(gf);
    }
    grad = H * *view_.direction;
    return view_.direction->dot(gf);
  }
  std::string describe() const override { return "view function"; }

 private:
  ImplicitPtr f_;
  View view_;
};

}  // namespace

std::vector<TracedCurve> silhouette(const Surface& surface, const View& view,
                                    const TraceOptions& options) {
  checkView(view);
  UvEquation eq;
  eq.needsD2 = true;
  // N = S_u x S_v, N_u = S_uu x S_v + S_u x S_uv, N_v = S_uv x S_v + S_u x S_vv.
  if (view.eye) {
    const Vec3 q = *view.eye;
    eq.g = [q](const SurfaceD2& d, Vec2& grad) {
      const Vec3 w = d.p - q;
      grad = Vec2(w.dot(d.duu.cross(d.dv) + d.du.cross(d.duv)),
                  w.dot(d.duv.cross(d.dv) + d.du.cross(d.dvv)));
      return w.dot(d.du.cross(d.dv));  // (S - Q) . S_u = 0, so g_u has no first-order term
    };
  } else {
    const Vec3 dir = view.direction->normalized();
    eq.g = [dir](const SurfaceD2& d, Vec2& grad) {
      grad = Vec2(dir.dot(d.duu.cross(d.dv) + d.du.cross(d.duv)),
                  dir.dot(d.duv.cross(d.dv) + d.du.cross(d.dvv)));
      return dir.dot(d.du.cross(d.dv));
    };
  }
  UvCurve curve(surface, eq);
  return traceComponents(curve, uvSeeds(curve, options.grid), surface.size() / options.grid,
                         options);
}

std::vector<TracedCurve> silhouette(const ImplicitPtr& surface, const View& view,
                                    const TraceOptions& options) {
  if (!surface) throw InvalidInput("silhouette: null implicit surface");
  checkView(view);
  View v = view;
  if (v.direction) v.direction = v.direction->normalized();
  Vec3 lo, hi;
  implicitBox({surface.get()}, options, "silhouette", lo, hi);
  SpaceCurve curve(surface, std::make_shared<ViewFunction>(surface, v), (hi - lo).norm());
  curve.setBox(lo, hi);
  return traceComponents(curve, spaceSeeds(curve, lo, hi, options.grid),
                         curve.size() / options.grid, options);
}

}  // namespace tracer
