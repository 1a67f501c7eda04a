#include "scenarios.h"

#include <BRepBuilderAPI_MakeEdge.hxx>
#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepBuilderAPI_MakeWire.hxx>
#include <TopoDS_Wire.hxx>
#include <gp_Circ.hxx>
#include <BRepPrimAPI_MakeSphere.hxx>
#include <BRepPrimAPI_MakeTorus.hxx>
#include <Geom_BSplineSurface.hxx>
#include <Geom_BezierSurface.hxx>
#include <Geom_CylindricalSurface.hxx>
#include <Geom_Plane.hxx>
#include <TColStd_Array1OfInteger.hxx>
#include <TColStd_Array1OfReal.hxx>
#include <TColgp_Array2OfPnt.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <cmath>
#include <functional>
#include <gp_Ax2.hxx>
#include <gp_Pln.hxx>
#include <random>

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

TopoDS_Face makeHoledSquareFace(double half, double radius) {
  const gp_Pln pln(gp_Ax3(gp::Origin(), gp::DZ(), gp::DX()));
  const TopoDS_Face square = BRepBuilderAPI_MakeFace(pln, -half, half, -half, half).Face();
  const TopoDS_Edge circle = BRepBuilderAPI_MakeEdge(gp_Circ(gp_Ax2(gp::Origin(), gp::DZ()), radius)).Edge();
  TopoDS_Wire hole = BRepBuilderAPI_MakeWire(circle).Wire();
  hole.Reverse();
  return BRepBuilderAPI_MakeFace(square, hole).Face();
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

std::shared_ptr<const DeformingSurface> PlaneThroughCylinder::cylinder() const {
  Handle(Geom_CylindricalSurface) s =
      new Geom_CylindricalSurface(gp_Ax3(gp::Origin(), gp::DZ(), gp::DX()), 1.0);
  const TopoDS_Face f = BRepBuilderAPI_MakeFace(s, th0, th1, 0, 2, 1e-9).Face();
  return std::make_shared<DeformingSurface>(Surface::fromFace(f), makeStaticField());
}

std::shared_ptr<const DeformingSurface> PlaneThroughCylinder::plane() const {
  // Through (c(0), 0, 0), normal (1, 0, 1)/sqrt 2; u along (1, 0, -1)/sqrt 2, v along y. Large
  // enough that its own edges never meet the cylinder patch.
  const gp_Ax3 ax(gp_Pnt(c(0), 0, 0), gp_Dir(1, 0, 1), gp_Dir(1, 0, -1));
  Handle(Geom_Plane) s = new Geom_Plane(ax);
  const TopoDS_Face f = BRepBuilderAPI_MakeFace(s, -3.5, 0.7, -1.5, 1.5, 1e-9).Face();
  return std::make_shared<DeformingSurface>(Surface::fromFace(f),
                                            makeTranslationField(Vec3(3, 0, 0)));
}

int PlaneThroughCylinder::segments(double t) {
  const double x = c(t);
  if (x < 0.5 || x > 3) return 0;
  if (x > std::cos(M_PI / 4) && x < 1) return 2;
  return 1;
}

std::vector<double> PlaneThroughCylinder::eventTimes() {
  const double r2 = std::cos(M_PI / 4);
  return {timeOf(0.5), timeOf(r2), timeOf(1), timeOf(2.5), timeOf(2 + r2), timeOf(3)};
}

std::vector<std::string> PlaneThroughCylinder::eventKinds() {
  return {"vertex_create", "vertex_create", "boundary_merge",
          "vertex_jump",   "vertex_jump",   "boundary_annihilate"};
}

TopoDS_Face makeBumpySheetFace(double half, double amplitude, unsigned seed) {
  constexpr int n = 7;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> height(-amplitude, amplitude);
  TColgp_Array2OfPnt poles(1, n, 1, n);
  for (int i = 1; i <= n; ++i)
    for (int j = 1; j <= n; ++j)
      poles(i, j) = gp_Pnt(-half + 2 * half * (i - 1) / (n - 1),
                           -half + 2 * half * (j - 1) / (n - 1), height(rng));
  TColStd_Array1OfReal knots(1, 5);
  TColStd_Array1OfInteger mults(1, 5);
  for (int k = 1; k <= 5; ++k) {
    knots(k) = (k - 1) / 4.0;
    mults(k) = (k == 1 || k == 5) ? 4 : 1;
  }
  Handle(Geom_BSplineSurface) s = new Geom_BSplineSurface(poles, knots, knots, mults, mults, 3, 3);
  return BRepBuilderAPI_MakeFace(s, 1e-9).Face();
}

TopoDS_Face makeSphereFace(const Vec3& centre, double radius) {
  BRepPrimAPI_MakeSphere mk(gp_Pnt(centre.x(), centre.y(), centre.z()), radius);
  TopExp_Explorer it(mk.Shape(), TopAbs_FACE);
  return TopoDS::Face(it.Current());
}

SphereSectionGrid::SphereSectionGrid(const Surface& face, int n) : n_(n) {
  const ParamBox& b = face.box();
  points_.reserve(static_cast<size_t>(n) * n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      points_.push_back(
          face.point(Vec2(b.u0 + b.extent(0) * i / (n - 1), b.v0 + b.extent(1) * j / (n - 1))));
}

namespace {

// Curves of a sign pattern on an n x n grid (row-major): see SphereSectionGrid.
GridCount countSignRegions(const std::vector<int>& sign, int n) {
  std::vector<int> label(sign.size(), -1);
  // 4-connected components of each sign, by flood fill.
  int regions = 0;
  std::vector<int> stack;
  for (size_t k = 0; k < sign.size(); ++k) {
    if (label[k] >= 0) continue;
    label[k] = regions;
    stack.assign(1, static_cast<int>(k));
    while (!stack.empty()) {
      const int c = stack.back();
      stack.pop_back();
      const int i = c / n, j = c % n;
      const int nb[4][2] = {{i - 1, j}, {i + 1, j}, {i, j - 1}, {i, j + 1}};
      for (const auto& q : nb) {
        if (q[0] < 0 || q[0] >= n || q[1] < 0 || q[1] >= n) continue;
        const int d = q[0] * n + q[1];
        if (label[d] < 0 && sign[d] == sign[c]) {
          label[d] = regions;
          stack.push_back(d);
        }
      }
    }
    ++regions;
  }
  // Sign changes round the perimeter.
  std::vector<int> ring;
  for (int j = 0; j < n; ++j) ring.push_back(sign[j]);                     // i = 0
  for (int i = 1; i < n; ++i) ring.push_back(sign[i * n + n - 1]);         // j = n - 1
  for (int j = n - 2; j >= 0; --j) ring.push_back(sign[(n - 1) * n + j]);  // i = n - 1
  for (int i = n - 2; i >= 1; --i) ring.push_back(sign[i * n]);            // j = 0
  int changes = 0;
  for (size_t k = 0; k < ring.size(); ++k)
    changes += ring[k] != ring[(k + 1) % ring.size()] ? 1 : 0;
  GridCount r;
  r.ok = changes % 2 == 0;
  r.segments = changes / 2;
  r.loops = regions - 1 - r.segments;
  if (r.loops < 0) r.ok = false;
  return r;
}

}  // namespace

GridCount SphereSectionGrid::count(const Vec3& centre, double radius) const {
  std::vector<int> sign(points_.size());
  for (size_t k = 0; k < points_.size(); ++k)
    sign[k] = (points_[k] - centre).squaredNorm() < radius * radius ? 1 : 0;
  return countSignRegions(sign, n_);
}

GridCount countPlanarSection(const std::function<double(double, double)>& f, double half, int n) {
  std::vector<int> sign(static_cast<size_t>(n) * n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      sign[static_cast<size_t>(i) * n + j] =
          f(-half + 2 * half * i / (n - 1), -half + 2 * half * j / (n - 1)) < 0 ? 1 : 0;
  return countSignRegions(sign, n);
}

TopoDS_Face makeRectPlaneFace(double x0, double x1, double y0, double y1, double height) {
  const gp_Pln pln(gp_Ax3(gp_Pnt(0, 0, height), gp_Dir(0, 0, 1), gp_Dir(1, 0, 0)));
  return BRepBuilderAPI_MakeFace(pln, x0, x1, y0, y1).Face();
}

namespace {

// A polynomial Bezier face from its poles (rows along u = x, columns along v = y).
TopoDS_Face bezierFace(const std::vector<std::vector<Vec3>>& poles) {
  const int nu = static_cast<int>(poles.size()), nv = static_cast<int>(poles[0].size());
  TColgp_Array2OfPnt P(1, nu, 1, nv);
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) P(i + 1, j + 1) = gp_Pnt(poles[i][j].x(), poles[i][j].y(), poles[i][j].z());
  Handle(Geom_BezierSurface) s = new Geom_BezierSurface(P);
  return BRepBuilderAPI_MakeFace(s, 1e-9).Face();
}

}  // namespace

TopoDS_Face makeMonkeySaddleFace(double a) {
  // Blossoms on [-a, a] at degree 3, with i (j) of the three arguments at +a: x -> a(2i-3)/3,
  // x^3 -> (-1)^(3-i) a^3, y^2 -> a^2, -a^2/3, -a^2/3, a^2.
  const double y2[4] = {a * a, -a * a / 3, -a * a / 3, a * a};
  std::vector<std::vector<Vec3>> poles(4, std::vector<Vec3>(4));
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      const double x = a * (2 * i - 3) / 3, y = a * (2 * j - 3) / 3;
      const double x3 = ((3 - i) % 2 ? -1 : 1) * a * a * a;
      poles[i][j] = Vec3(x, y, x3 - 3 * x * y2[j]);
    }
  return bezierFace(poles);
}

TopoDS_Face makeQuarticValleyFace(double a) {
  // x at degree 2: -a, 0, a; x^2: a^2, -a^2, a^2. y at degree 4: -a + a j / 2; y^4: (-1)^j a^4.
  std::vector<std::vector<Vec3>> poles(3, std::vector<Vec3>(5));
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 5; ++j) {
      const double x2 = (i == 1 ? -1 : 1) * a * a, y4 = (j % 2 ? -1 : 1) * a * a * a * a;
      poles[i][j] = Vec3(-a + a * i, -a + a * j / 2, x2 + y4);
    }
  return bezierFace(poles);
}

std::shared_ptr<const DeformingSurface> MonkeySaddleThroughPlane::saddle() const {
  return std::make_shared<DeformingSurface>(Surface::fromFace(makeMonkeySaddleFace(1)), makeStaticField());
}

std::shared_ptr<const DeformingSurface> MonkeySaddleThroughPlane::plane() const {
  return std::make_shared<DeformingSurface>(Surface::fromFace(makeSquarePlaneFace(2, 0)),
                                            makeTranslationField(Vec3(0, 0, 0.5)));
}

std::shared_ptr<const DeformingSurface> TorusFlatOnPlane::torus() const {
  return std::make_shared<DeformingSurface>(
      Surface::fromFace(makeTorusFace(Vec3(0, 0, z0), Vec3(0, 0, 1), R, r)),
      makeTranslationField(Vec3(0, 0, -1)));
}

std::shared_ptr<const DeformingSurface> TorusFlatOnPlane::plane() const {
  return std::make_shared<DeformingSurface>(Surface::fromFace(makeSquarePlaneFace(4, 0)), makeStaticField());
}

TopoDS_Face makeBicubicSheet(const std::function<double(double, double)>& z) {
  constexpr int n = 7;
  TColgp_Array2OfPnt poles(1, n, 1, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double x = -2 + 4.0 * i / (n - 1), y = -2 + 4.0 * j / (n - 1);
      poles(i + 1, j + 1) = gp_Pnt(x, y, z(x, y));
    }
  TColStd_Array1OfReal knots(1, 5);
  TColStd_Array1OfInteger mults(1, 5);
  for (int k = 1; k <= 5; ++k) {
    knots(k) = k - 1;
    mults(k) = (k == 1 || k == 5) ? 4 : 1;
  }
  Handle(Geom_BSplineSurface) s = new Geom_BSplineSurface(poles, knots, knots, mults, mults, 3, 3);
  return BRepBuilderAPI_MakeFace(s, 1e-7).Face();
}

TopoDS_Face makeParaboloidFace() {
  TColgp_Array2OfPnt poles(1, 3, 1, 3);
  const double x[3] = {-1, 0, 1}, xx[3] = {1, -1, 1};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) poles(i + 1, j + 1) = gp_Pnt(x[i], x[j], xx[i] + xx[j]);
  TColStd_Array1OfReal knots(1, 2);
  TColStd_Array1OfInteger mults(1, 2);
  knots(1) = 0, knots(2) = 1;
  mults(1) = mults(2) = 3;
  Handle(Geom_BSplineSurface) s = new Geom_BSplineSurface(poles, knots, knots, mults, mults, 2, 2);
  return BRepBuilderAPI_MakeFace(s, 1e-7).Face();  // 1e-7: Precision::Confusion()
}

}  // namespace tracer::scenarios
