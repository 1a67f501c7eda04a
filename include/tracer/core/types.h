// Small vocabulary types shared by every module.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products

namespace tracer {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;

// Rectangular parameter domain [u0,u1] x [v0,v1].
struct ParamBox {
  double u0 = 0, u1 = 1;
  double v0 = 0, v1 = 1;
  double extent(int dir) const { return dir == 0 ? u1 - u0 : v1 - v0; }
  double lower(int dir) const { return dir == 0 ? u0 : v0; }
  double upper(int dir) const { return dir == 0 ? u1 : v1; }
};

}  // namespace tracer
