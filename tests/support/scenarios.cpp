#include "scenarios.h"

#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepPrimAPI_MakeTorus.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <gp_Ax2.hxx>
#include <gp_Pln.hxx>

#include <cmath>

namespace tracer::scenarios {

double Torus::distance(const Vec3& p) const {
  const Vec3 q = p - centre;
  const double h = q.dot(axis);
  const double rho = (q - h * axis).norm();
  return std::abs(std::hypot(rho - R, h) - r);
}

Torus TorusThroughPlane::torusAt(double t) const {
  const double a = tiltDegrees * M_PI / 180;
  return {Vec3(0, 0, 2 - 4 * t), Vec3(0, -std::sin(a), std::cos(a)), R, r};
}

TopoDS_Face makeTorusFace(const Vec3& centre, const Vec3& axis, double R, double r) {
  const gp_Ax2 ax(gp_Pnt(centre.x(), centre.y(), centre.z()), gp_Dir(axis.x(), axis.y(), axis.z()));
  BRepPrimAPI_MakeTorus mk(ax, R, r);
  TopExp_Explorer it(mk.Shape(), TopAbs_FACE);
  return TopoDS::Face(it.Current());
}

TopoDS_Face makeSquarePlaneFace(double half, double height) {
  const gp_Pln pln(gp_Ax3(gp_Pnt(-half, -half, height), gp_Dir(0, 0, 1), gp_Dir(1, 0, 0)));
  return BRepBuilderAPI_MakeFace(pln, 0, 2 * half, 0, 2 * half).Face();
}

TopoDS_Face TorusThroughPlane::torusFace() const {
  const Torus t = torusAt(0);
  return makeTorusFace(t.centre, t.axis, R, r);
}

TopoDS_Face TorusThroughPlane::planeFace() const { return makeSquarePlaneFace(4, 0); }

std::shared_ptr<const DeformingSurface> TorusThroughPlane::torus() const {
  return std::make_shared<DeformingSurface>(Surface::fromFace(torusFace()),
                                            makeTranslationField(Vec3(0, 0, -4)));
}

std::shared_ptr<const DeformingSurface> TorusThroughPlane::plane() const {
  return std::make_shared<DeformingSurface>(Surface::fromFace(planeFace()), makeStaticField());
}

int TorusThroughPlane::loopCount(double t) {
  if (t < 0.075 || t > 0.925) return 0;
  if (t > 0.425 && t < 0.575) return 2;
  return 1;
}

}  // namespace tracer::scenarios
