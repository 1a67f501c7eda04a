// A static surface as exact Bernstein forms on its cells, the input of the static systems
// solved by the subdivision solver (contact_points.h, intersection_seeds.h).
//
// A cell is one rational Bezier patch of the surface (bezier_patches.h) restricted to the
// surface's box. On it, in the cell's local coordinates (u, v) in [0, 1]^2, x = P / w with
// P = w x the homogeneous numerator (3 polynomials) and w > 0 the weight (of degree 0 for a
// non-rational surface, which keeps every product small). Derived forms:
//   T_dir = P_dir w - P w_dir                         (x_dir = T_dir / w^2, local derivatives)
//   n     = w P_u x P_v - w_v P_u x P - w_u P x P_v     (x_u x x_v = n / w^3; T_u x T_v = w n)
// Zero rows of a singular parametrisation (all poles of a row coincide: a sphere's pole, a
// cone's apex) make T_dir and n vanish on a whole side of the cell; those factors (positive
// inside the cell) are divided out, so that a system's roots there are not a set of positive
// dimension (transition_system.h, divideBoundaryFactors).
#pragma once

#include <array>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "tracer/geometry/surface.h"
#include "tracer/solver/bernstein.h"

namespace tracer {

using Form3 = std::array<Bernstein, 3>;

struct SurfaceCell {
  ParamBox box;           // the cell, in the surface's parameters
  Bernstein P[3], w;      // 2 variables, local to the cell
  Vec3 lo, hi;            // bounding box of the cell (the hull of its control points)
  // side[dir][end]: the cell's side s_dir = lower (end 0) or upper (end 1) lies on a pole row.
  bool pole[2][2] = {{false, false}, {false, false}};
  // The parameter of a local coordinate pair, and back.
  Vec2 parameters(const Vec2& local) const {
    return Vec2(box.u0 + local.x() * box.extent(0), box.v0 + local.y() * box.extent(1));
  }
};

// The cells of s covering its box (a face trimmed inside its box: the cells of the box; the
// domain test is the caller's).
std::vector<SurfaceCell> surfaceCells(const Surface& s);

// T_dir of the cell, zero sides divided out.
Form3 tangentForm(const SurfaceCell& c, int dir);
// n of the cell, zero sides divided out.
Form3 normalForm(const SurfaceCell& c);

// The cone holding the directions of a vector form's coefficient vectors: unit axis and half
// angle (pi when the coefficients surround the origin, which includes any zero coefficient
// vector). Every value of the form over the cell is a positive combination of its coefficient
// vectors, so its direction lies in the cone.
struct DirectionCone {
  Vec3 axis = Vec3::UnitZ();
  double halfAngle = M_PI;
};
DirectionCone directionCone(const Form3& f);
// Can a vector of cone a be parallel (or opposite) to one of cone b? Perpendicular?
bool parallelPossible(const DirectionCone& a, const DirectionCone& b);
bool perpendicularPossible(const DirectionCone& a, const DirectionCone& b);

// The product a(x) b(y) of forms in separate variables (x first, then y): a tensor product,
// whose coefficients are the products of the factors' (no binomial weights, no elevation).
Bernstein outer(const Bernstein& a, const Bernstein& b);
// sum_k a_k(x) b_k(y).
Bernstein outerDot(const Form3& a, const Form3& b);
// base(x) - mu X(x) with mu over [-m, m] appended as the last variable (degree 1); base and X
// of the same degrees.
Bernstein minusWindow(const Bernstein& base, const Bernstein& X, double m);

// The form restricted to the side (dir, end) of its cell: one variable (the running one).
Bernstein sideForm(const Bernstein& p, int dir, int end);

// An iso-line of the surface's box on one cell: s_dir = value along the cell's side (dir, end),
// the running coordinate s_{1-dir} = w over [w0, w1]; the forms in one variable (w, local).
struct CellEdge {
  int cell = 0, dir = 0, end = 0;
  double value = 0, w0 = 0, w1 = 1;
  Bernstein P[3], w;
  Form3 T;                // the tangent numerator along w
  DirectionCone cone;     // of T
  std::string name;       // "u0", "u1", "v0", "v1" (the seam of a periodic direction: "u0" too)
  bool seam = false;      // a periodic direction's seam (no boundary: curves cross it)
  Vec2 parameters(double local) const {
    Vec2 s;
    s[dir] = value;
    s[1 - dir] = w0 + local * (w1 - w0);
    return s;
  }
};

// A point of the domain's boundary that is no edge: a box corner, or a pole (a whole row that
// is one point).
struct SurfaceCorner {
  Vec2 uv = Vec2::Zero();
  Vec3 point = Vec3::Zero();
  std::string name;   // "u0v1"; a pole: its row, "v1"
  bool pole = false;
};

// A part of a cell: the cell's forms restricted to a sub-box of its local coordinates (the
// derived forms so restricted are positive multiples of the part's own, which leaves the
// systems' roots and the cones unchanged), with its own bounding box and cones. The systems on
// a pair of cells are solved on pairs of parts: split until their boxes part or their cones
// rule the system out (a transversal crossing has no tangency), which is cheaper than one
// system on wide cells.
struct CellPart {
  size_t cell = 0;
  ParamBox box;  // in the surface's parameters
  Bernstein P[3], w;
  Form3 tangent[2], normal;
  DirectionCone tangentCone[2], normalCone;
  Vec3 lo, hi;
  bool pole[2][2] = {{false, false}, {false, false}};
};

// Calls solve(a', b') on parts a' of a and b' of b whose bounding boxes meet within `slack` and
// that `possible` does not rule out (by their cones): the larger of the two (by its box) is
// quartered, at most `depth` times along each branch, until both normal cones are narrower than
// 0.1 radian.
void refinePairs(const CellPart& a, const CellPart& b, double slack, int depth,
                 const std::function<bool(const CellPart&, const CellPart&)>& possible,
                 const std::function<void(const CellPart&, const CellPart&)>& solve);

// Everything the static systems need of one surface: the cells, boundary iso-lines and corners
// at once; each cell's tangent and normal forms and their cones when first asked for (a sheet of
// 10^4 cells meets another face on a few of them).
class SurfaceForms {
 public:
  // boundary false: the cells alone, edges() and corners() empty (their forms are then made
  // only for the cells a system needs).
  explicit SurfaceForms(const Surface& s, bool boundary = true);
  const Surface& surface() const { return *surface_; }
  const std::vector<SurfaceCell>& cells() const { return cells_; }
  // The box's boundary iso-lines (not poles), and the seams of periodic directions.
  const std::vector<CellEdge>& edges() const { return edges_; }
  const std::vector<SurfaceCorner>& corners() const { return corners_; }
  const Form3& tangent(int dir, size_t cell) const { return derived(cell).tangent[dir]; }
  const Form3& normal(size_t cell) const { return derived(cell).normal; }
  const DirectionCone& tangentCone(int dir, size_t cell) const { return derived(cell).tangentCone[dir]; }
  const DirectionCone& normalCone(size_t cell) const { return derived(cell).normalCone; }
  // The whole cell as a part; a part's four quarters (halves in u and in v).
  CellPart part(size_t cell) const;
  static std::array<CellPart, 4> quarters(const CellPart& p);

 private:
  struct Derived {
    Form3 tangent[2], normal;
    DirectionCone tangentCone[2], normalCone;
  };
  const Derived& derived(size_t cell) const;
  const Surface* surface_;
  std::vector<SurfaceCell> cells_;
  std::vector<CellEdge> edges_;
  std::vector<SurfaceCorner> corners_;
  mutable std::vector<std::unique_ptr<Derived>> derived_;
};

}  // namespace tracer
