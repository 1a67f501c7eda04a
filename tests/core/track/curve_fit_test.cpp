// The curves out: loopsToCompound never throws on a tracked frame, and what it gives lies on
// both surfaces. Checked against the implicit equations of a cone and a sphere.
#include "tracer/track/curve_fit.h"

#include <gtest/gtest.h>

#include <BRepAdaptor_Curve.hxx>
#include <BRepPrimAPI_MakeCone.hxx>
#include <BRepPrimAPI_MakeSphere.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>

#include <cmath>
#include <Standard_Failure.hxx>

#include "tracer/track/tracker.h"

namespace tracer {
namespace {

TopoDS_Face firstFace(const TopoDS_Shape& shape) {
  TopExp_Explorer it(shape, TopAbs_FACE);
  return TopoDS::Face(it.Current());
}

// A sphere through the apex of a cone (apex at the origin, axis z, half-angle atan(1/2)): the
// intersection turns a corner at the apex, where no smooth curve through the samples can stay
// within the tolerance. The loop is then cut at the corner and fitted as one open curve from the
// apex round to the apex, with no tangent imposed there; every point of it lies on both surfaces
// to within
// the tolerance.
TEST(TrackCurveFit, ACurveThroughAConeApexIsGivenInPieces) {
  const TopoDS_Face cone = firstFace(BRepPrimAPI_MakeCone(0.0, 1.0, 2.0).Shape());
  const Vec3 c(1.0, 0.3, 0.3);  // tilted past the half-angle: the curve runs into the apex
  const double r = c.norm();  // the sphere passes through the apex
  const TopoDS_Face ball = firstFace(BRepPrimAPI_MakeSphere(gp_Pnt(c.x(), c.y(), c.z()), r).Shape());
  auto a = std::make_shared<DeformingSurface>(Surface::fromFace(cone), makeStaticField());
  auto b = std::make_shared<DeformingSurface>(Surface::fromFace(ball), makeStaticField());
  constexpr double tol = 1e-7;
  TrackOptions opts;
  opts.tolerance = tol;
  Tracker tracker(a, b, 0.0, 1.0, opts);
  const TrackResult res = tracker.run({0.0});
  ASSERT_EQ(res.frames.size(), 1u);
  const Frame& f = res.frames[0];
  ASSERT_FALSE(f.loops.empty());
  CompoundReport rep;
  TopoDS_Compound compound;
  ASSERT_NO_THROW(compound = loopsToCompound(tracker.pair(), f.sampleTime, f.loops, tol, &rep));
  EXPECT_EQ(rep.loops, static_cast<int>(f.loops.size()));
  EXPECT_EQ(rep.piecewise, 1);  // the loop through the apex
  EXPECT_EQ(rep.polylines, 0);  // its smooth run fitted, the corner left free
  auto coneResidual = [](const Vec3& p) { return std::abs(std::hypot(p.x(), p.y()) - 0.5 * p.z()); };
  auto sphereResidual = [&](const Vec3& p) { return std::abs((p - c).norm() - r); };
  int edges = 0;
  double worst = 0, length = 0;
  for (TopExp_Explorer it(compound, TopAbs_EDGE); it.More(); it.Next(), ++edges) {
    BRepAdaptor_Curve curve(TopoDS::Edge(it.Current()));
    const double u0 = curve.FirstParameter(), u1 = curve.LastParameter();
    gp_Pnt prev = curve.Value(u0);
    for (int k = 0; k <= 200; ++k) {
      const gp_Pnt q = curve.Value(u0 + (u1 - u0) * k / 200.0);
      const Vec3 p(q.X(), q.Y(), q.Z());
      worst = std::max({worst, coneResidual(p), sphereResidual(p)});
      length += prev.Distance(q);
      prev = q;
    }
  }
  EXPECT_GE(edges, 1);
  EXPECT_LE(worst, tol);
  // The length of the whole curve against a fine sampling of the exact curve: the sphere cuts
  // the cone in the points at height z along each ruling, |p - c| = r with p = z (cos a / 2,
  // sin a / 2, 1), so z = 2 (c . d) / |d|^2 with d = (cos a / 2, sin a / 2, 1).
  double exact = 0;
  Vec3 last;
  constexpr int n = 20000;
  for (int k = 0; k <= n; ++k) {
    const double ang = 2 * M_PI * k / n;
    const Vec3 d(0.5 * std::cos(ang), 0.5 * std::sin(ang), 1.0);
    const double z = std::max(0.0, 2 * c.dot(d) / d.squaredNorm());
    const Vec3 p = z * d;
    if (k > 0) exact += (p - last).norm();
    last = p;
  }
  EXPECT_NEAR(length, exact, 1e-4 * exact);  // both polylines of 200 and 20000 points
}

}  // namespace
}  // namespace tracer
