// The transition system of two deforming surfaces (FORMULATION §5) as Bernstein forms.
//
// On a cell of A (a parameter rectangle where x and U are single polynomial pieces), X is
// written in homogeneous form X = N(s,t) / D(s): for polynomial or constant offset fields,
// N = P + t w U and D = w (P = w x, the patch's homogeneous poles); for a morph into y = Q / v,
// N = (1 - t) P v + t Q w and D = w v. Then, since D, D^ > 0 (positive weights), the five
// equations
//     D X^ - ... :  N^ D - N D^ = 0                          (3: X^ = X)
//     [N_0 D - N D_0, N^_0 D^ - N^ D^_0, N^_1 D^ - N^ D^_1] = 0 (T^{00^1^} = 0)
//     [N_1 D - N D_1, N^_0 D^ - N^ D^_0, N^_1 D^ - N^ D^_1] = 0 (T^{10^1^} = 0)
// have the same zeros as the rational system: each X_i is (N_i D - N D_i) / D^2.
// Variables, in this order: s0, s1 (A), s^0, s^1 (B), t; every polynomial is in the local
// coordinates of the cell pair's box.
#pragma once

#include <vector>

#include "tracer/core/types.h"
#include "tracer/geometry/deforming_surface.h"
#include "tracer/solver/bernstein.h"
#include "tracer/trace/surface_cells.h"

namespace tracer {

// A deforming surface on one cell over a time interval: N (3 polynomials) and D in the cell's
// local (u, v, t).
struct DeformedCell {
  ParamBox box;             // the cell, in the base surface's parameters
  Bernstein N[3], D;        // 3 variables: u, v, t (D has t-degree 0)
  Vec3 lo, hi;              // bounding box of X over the cell and the time interval
};

// The cells of a deforming surface (base patches split where the field's pieces change),
// restricted to the base's parameter box, over [t0, t1]. With `frame`, the forms are those of
// g(t)^-1 X, in the moving frame of that rigid motion (the surface's own motion, when it is
// the same one, is then no motion at all); a rigid motion's range must lie in one of its time
// pieces (RigidMotion::breaks; std::logic_error otherwise).
std::vector<DeformedCell> deformedCells(const DeformingSurface& s, double t0, double t1,
                                        const RigidMotion* frame = nullptr);

// The frame in which the event systems of a and b are built: the moving frame of the one that
// moves rigidly (the other one's forms carried by the inverse motion), or null (the world) where
// neither or both do. Events do not depend on the frame (a rigid change of frame at each time
// keeps points coincident and normals parallel), but the degrees in t do: the motion's forms
// have degree n (motion_forms.h), a moving face's normal N_0 x N_1 degree 2n in the world and 0
// in its own frame, so the triple products have degree n there instead of 2n.
const RigidMotion* systemFrame(const DeformingSurface& a, const DeformingSurface& b);

// N_dir D - N D_dir, the numerator of X_dir (D^2 X_dir), of the forms N / D along variable dir
// (a cell's u, v; a boundary piece's w).
std::vector<Bernstein> tangentNumerator(const Bernstein (&N)[3], const Bernstein& D, int dir);
inline std::vector<Bernstein> tangentNumerator(const DeformedCell& c, int dir) { return tangentNumerator(c.N, c.D, dir); }

// The five polynomials of the transition system on the cell pair (a, b), 5 variables.
std::vector<Bernstein> transitionSystem(const DeformedCell& a, const DeformedCell& b);

// Two rigidly translating surfaces (X = x + t U_A, X^ = x^ + t U_B, W = U_A - U_B != 0; a
// static surface has U = 0): at a transition point N || N^ (the normals do not move) and
// x^ - x = t W, so t drops out. With e1, e2 a basis of the plane normal to W, the transition
// points are the roots in (s0, s1, s^0, s^1) of the four polynomials
//     e_k . (w P^ - w^ P)  (k = 1, 2),     T_0 . n^,     T_1 . n^
// (P, w the homogeneous forms of a cell part of A, T_i its tangent numerators, n^ the normal
// numerator of a part of B, zero sides divided out: surface_cells.h), and t = (x^ - x) . W /
// |W|^2 at each root. Each polynomial is a sum of tensor products of a form in s and one in
// s^: no general products, and one variable fewer than transitionSystem (whose three
// position equations, with t, these two replace exactly). Each form is first restricted to
// [lo[k], hi[k]] of its own local variable k (0, 1: A's; 2, 3: B's), the caller's slivers
// round the parts.
std::vector<Bernstein> translationSystem(const CellPart& a, const CellPart& b, const Vec3& e1, const Vec3& e2,
                                         const double (&lo)[4], const double (&hi)[4]);

// True if both surfaces move by translations (or stand still; no rigid motion) and not by the
// same one: then W = U_a - U_b, their relative velocity, and the searches eliminate t.
bool relativeTranslation(const DeformingSurface& a, const DeformingSurface& b, Vec3& W);

// The frame (e1, e2, d) of a relative velocity W: d = W / |W|, as the rows of the result.
Eigen::Matrix3d motionFrame(const Vec3& W);

// The hull of the control points P / w of a form (any number of variables; w of P's degrees or
// of degree 0) in the frame of the rows of R: the box [lo, hi] holds R x over the form's box.
void frameHull(const Bernstein (&P)[3], const Bernstein& w, const Eigen::Matrix3d& R, Vec3& lo, Vec3& hi);

// Divides the vector polynomial v (its components together) by x_k or (1 - x_k) as long as it
// vanishes on the face x_k = 0 or x_k = 1 of the box. A singular row of a parametrisation
// (a sphere's pole: all poles of the row coincide) makes the tangent numerators vanish there
// for every value of the other variables, a root set of positive dimension that is no
// transition; the factor is positive inside the box, so the division keeps every real root.
// Uses x B^{d-1}_j = (j+1)/d B^d_{j+1} and (1 - x) B^{d-1}_j = (d-j)/d B^d_j.
void divideBoundaryFactors(std::vector<Bernstein>& v, int k);

// The restriction of p to the face x_k = end (0 or 1) of its box: one variable fewer.
Bernstein sliceVariable(const Bernstein& p, int k, int end);

// Embeds a polynomial in `map.size()` variables into `vars` variables: variable k goes to map[k].
Bernstein liftVariables(const Bernstein& p, int vars, const std::vector<int>& map);

}  // namespace tracer
