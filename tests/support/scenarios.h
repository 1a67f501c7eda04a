// Reference scenarios with exact answers, shared by the tests and the benchmarks.
// torus-through-plane: a torus (R = 2, r = 0.7, centre (0,0,2), axis tilted 30 degrees about x)
// translated by (0,0,-4) over t in [0,1] through the static square plane z = 0, [-4,4]^2.
// Its events are at t = 0.075 (create), 0.425 (split), 0.575 (merge), 0.925 (annihilate).
#pragma once

#include <TopoDS_Face.hxx>
#include <cmath>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "tracer/geometry/deforming_surface.h"

namespace tracer::scenarios {

struct Torus {
  Vec3 centre;
  Vec3 axis;  // unit
  double R, r;
  // Distance of p from the torus surface (exact: distance to the core circle minus r).
  double distance(const Vec3& p) const;
};

struct TorusThroughPlane {
  static constexpr double R = 2.0, r = 0.7, tiltDegrees = 30.0;
  Torus torusAt(double t) const;           // the torus at time t
  static double planeDistance(const Vec3& p) { return std::abs(p.z()); }
  TopoDS_Face torusFace() const;           // at t = 0
  TopoDS_Face planeFace() const;
  std::shared_ptr<const DeformingSurface> torus() const;  // with U = (0,0,-4)
  std::shared_ptr<const DeformingSurface> plane() const;  // static
  // Exact loop count at time t (not at an event time).
  static int loopCount(double t);
};

// A torus face with any centre, axis and radii, and a square plane face z = height.
TopoDS_Face makeTorusFace(const Vec3& centre, const Vec3& axis, double R, double r);
TopoDS_Face makeSquarePlaneFace(double half, double height);
// The square [-half, half]^2 of the plane z = 0 with a circular hole of `radius` at the origin:
// a face trimmed inside its UV box.
TopoDS_Face makeHoledSquareFace(double half, double radius);

// plane-through-cylinder (open faces): the cylinder x^2 + y^2 = 1, theta in [-pi/3, pi/4],
// z in [0, 2] (static, surface A), and the plane x + z = c(t), c = 0.3 + 3 t (moving along x,
// surface B). On the cylinder the curve is z(theta) = c - cos(theta): it enters at the corner
// (-pi/3, 0) when c = 1/2 and at (pi/4, 0) when c = cos(pi/4); its two segments meet on z = 0
// at theta = 0 when c = 1; their ends reach the corners (-pi/3, 2) at c = 5/2 and (pi/4, 2) at
// c = 2 + cos(pi/4); the last segment dies on z = 2 at c = 3.
struct PlaneThroughCylinder {
  static constexpr double th0 = -M_PI / 3, th1 = M_PI / 4;
  static double c(double t) { return 0.3 + 3 * t; }
  static double timeOf(double c) { return (c - 0.3) / 3; }
  std::shared_ptr<const DeformingSurface> cylinder() const;
  std::shared_ptr<const DeformingSurface> plane() const;
  // Exact segment count at time t (not at an event time).
  static int segments(double t);
  // The six event times and kinds, in order.
  static std::vector<double> eventTimes();
  static std::vector<std::string> eventKinds();
};

// A bicubic B-spline sheet over [-half, half]^2 (7 x 7 poles on a uniform grid, clamped
// uniform knots) whose pole heights are uniform in [-amplitude, amplitude] from mt19937(seed).
TopoDS_Face makeBumpySheetFace(double half, double amplitude, unsigned seed);

// The (first) face of a sphere.
TopoDS_Face makeSphereFace(const Vec3& centre, double radius);

// Brute-force count of the intersection curves of a static face A with the zero set of
// f(p) = |p - centre|^2 - radius^2 (a sphere), on an n x n grid over A's parameter box, made
// without the tracker: the grid's sign regions (4-connected components of f < 0 and f >= 0)
// number curves + 1 on a simply connected domain (each loop or segment adds a region), and the
// segments are half the sign changes along the box's perimeter. Periodic directions are not
// supported (the domain must be a disk). `ok` is false if the count is ambiguous (a sign-
// change count that is odd).
struct GridCount {
  int loops = 0, segments = 0;
  bool ok = true;
};
class SphereSectionGrid {
 public:
  SphereSectionGrid(const Surface& face, int n);  // evaluates the face once
  GridCount count(const Vec3& centre, double radius) const;

 private:
  int n_;
  std::vector<Vec3> points_;  // row-major over (u, v)
};

// Degenerate transitions (degenerate.h), each with its exact answer.
//
// A rectangular plane face [x0, x1] x [y0, y1] at z = height.
TopoDS_Face makeRectPlaneFace(double x0, double x1, double y0, double y1, double height);
// The monkey saddle z = x^3 - 3 x y^2 over [-half, half]^2, exactly: a bicubic Bezier patch
// whose poles are the blossoms of x, y and z.
TopoDS_Face makeMonkeySaddleFace(double half);
// The quartic valley z = x^2 + y^4 over [-half, half]^2, exactly (a Bezier patch of degrees 2
// and 4): its Hessian at the origin is diag(2, 0), a parabolic point.
TopoDS_Face makeQuarticValleyFace(double half);

// monkey-saddle-through-plane: the static monkey saddle over [-1, 1]^2 (A) and the plane z = t/2
// (B, a square [-2, 2]^2 moving up) over t in [-1, 1]. The section x^3 - 3 x y^2 = c is three
// curves for c != 0 (|c| < 1: no boundary events) and three lines through the origin at c = 0:
// a monkey saddle at t = 0, (0, 0, 0).
struct MonkeySaddleThroughPlane {
  static double height(double t) { return 0.5 * t; }
  static double f(double x, double y) { return x * x * x - 3 * x * y * y; }
  std::shared_ptr<const DeformingSurface> saddle() const;
  std::shared_ptr<const DeformingSurface> plane() const;
};

// torus-flat-on-plane: a torus with a vertical axis (R = 2, r = 0.7), centre (0, 0, 0.95 - t)
// (translated by (0, 0, -1), surface A), against the static plane z = 0 ([-4, 4]^2, B), t in
// [0, 0.5]. At t = 0.25 the plane touches the torus along its top circle (radius R); after it
// the section is two circles of radii R -+ sqrt(r^2 - h^2), h = 0.95 - t.
struct TorusFlatOnPlane {
  static constexpr double R = 2.0, r = 0.7, z0 = 0.95;
  static constexpr double contact = z0 - r;  // 0.25
  static double radius(double t, int which) {  // which: -1 inner, +1 outer
    const double h = z0 - t;
    return R + which * std::sqrt(r * r - h * h);
  }
  std::shared_ptr<const DeformingSurface> torus() const;
  std::shared_ptr<const DeformingSurface> plane() const;
};

// Brute-force count of the curves of f(x, y) = 0 on [-half, half]^2, on an n x n grid: as
// SphereSectionGrid (sign regions number curves + 1; segments are half the sign changes round
// the perimeter).
GridCount countPlanarSection(const std::function<double(double, double)>& f, double half, int n);
// The paraboloid z = x^2 + y^2 over [-1, 1]^2 as an exact biquadratic B-spline face (one
// Bezier patch on [0, 1]^2: x = 2u - 1 has Bernstein coefficients (-1, 0, 1), x^2 has
// (1, -1, 1)).
TopoDS_Face makeParaboloidFace();
// A 7x7-pole bicubic B-spline sheet over [-2, 2]^2 (4 x 4 patches, uniform knots 0..4, end
// multiplicity 4) with poles at the grid positions and heights z(x, y).
TopoDS_Face makeBicubicSheet(const std::function<double(double, double)>& z);

}  // namespace tracer::scenarios
