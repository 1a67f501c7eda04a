// Reference scenarios with exact answers, shared by the tests and the benchmarks.
// torus-through-plane: a torus (R = 2, r = 0.7, centre (0,0,2), axis tilted 30 degrees about x)
// translated by (0,0,-4) over t in [0,1] through the static square plane z = 0, [-4,4]^2.
// Its events are at t = 0.075 (create), 0.425 (split), 0.575 (merge), 0.925 (annihilate).
#pragma once

#include <TopoDS_Face.hxx>

#include <memory>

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

}  // namespace tracer::scenarios
