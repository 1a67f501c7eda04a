// Contact points of two static parametric surfaces: where the two faces touch without crossing
// (an isolated point of their intersection), and where they are tangent on an intersection
// curve. Found by the subdivision solver (solver/subdivision.h) on exact Bernstein forms of the
// cells (surface_cells.h), not by sampling, then classified by the curves that leave them.
//
// Systems (unknowns; equations), each on every pair of cells whose bounding boxes meet:
//  - interior tangency, the common normals of zero length: (s, s^, mu);
//      x(s) - x^(s^) = mu n^(s^),  x_u . n^ = 0,  x_v . n^ = 0
//    (homogeneous: P w^ - P^ w - mu w w^ n^ = 0, T_u . n^ = 0, T_v . n^ = 0), mu in a small
//    window about 0; a contact has mu = 0 and the normals parallel. Regular where the relative
//    curvature is (a non-degenerate contact, elliptic or hyperbolic).
//  - an edge of one face tangent to the other: (w, s^, mu); x(c(w)) - x^(s^) = mu n^,
//    x_w . n^ = 0 (c: an iso-line boundary, w its running parameter); and the roles swapped.
//  - a corner (or a pole point) of one face on the other: (s^, mu); X - x^(s^) = mu n^.
//  - an edge of one face crossing an edge of the other: (w, w^, mu);
//      x(c(w)) - x^(c^(w^)) = mu (x_w x x^_w^).
// Roots with |x - x^| within ContactOptions::tolerance are contact candidates; copies found
// from neighbouring cells are merged.
//
// Classification: the intersection of the two surfaces near the point is followed along each of
// its branches: the tangent of the curve (N x N^) where the normals differ, the asymptotic
// directions of the relative height's Hessian at a tangency (two crossing curves), or, where
// that Hessian is singular or a parametrisation is (a pole), a ring of twelve directions. Each
// branch is probed at two small radii (1e-4 and 2.5e-5 of the size: the exact intersection
// point on the plane normal to the direction there, by Newton). A point from which no branch
// enters both faces' domains is isolated; the others lie on intersection curves, and their
// probe points are seeds for tracing those curves (intersection.h).
//
// Limits: a contact along a curve or over an area (a torus lying on a plane, coplanar faces) is
// a root set of positive dimension: its cell pairs exceed the box budget and are skipped (counted
// in ContactStats::overBudget, which says the answer is incomplete), and such contacts are not
// reported; points found where they lie are marked unresolved. Boundaries are the faces'
// box iso-lines: the trimming edges of a face trimmed inside its box are not searched (its
// interior contacts are, and filtered by its domain). Contacts of higher order (a singular
// relative Hessian) are classified by the ring probe, marked degenerate, and located to the
// solver's stall width (1e-6 of a cell) polished by Newton only as far as it converges.
#pragma once

#include <string>
#include <vector>

#include "tracer/geometry/surface.h"
#include "tracer/solver/subdivision.h"
#include "tracer/trace/integrator.h"

namespace tracer {

// Where on the faces a contact lies.
enum class ContactPlace {
  Interior,  // inside both faces (a tangency)
  EdgeA,     // on an edge of A, inside B (or on B's boundary)
  EdgeB,     // on an edge of B, inside A
  CornerA,   // a corner or pole point of A on B
  CornerB,   // a corner or pole point of B on A
  Edges,     // an edge of A crossing an edge of B
};
// "interior", "edge_a", "edge_b", "corner_a", "corner_b", "edges".
const char* contactPlaceName(ContactPlace place);

struct ContactOptions {
  // Two points touch when |x(s) - x^(s^)| is within this fraction of the surfaces' size.
  double tolerance = 1e-9;
  // Largest number of solver boxes per cell system; past it the system is skipped as a root set
  // of positive dimension (see the limits above).
  long budget = 5000;
  SolverOptions solver;  // the subdivision solver's own tolerances
};

struct ContactPoint {
  Vec3 point = Vec3::Zero();               // the midpoint of the two faces' points
  Vec2 uvA = Vec2::Zero(), uvB = Vec2::Zero();  // parameters on A and B (Surface's own)
  ContactPlace place = ContactPlace::Interior;
  std::string boundaryA, boundaryB;  // the edges or corner of each face it lies on ("u0", "u1v0",
                                     // "v1" for a pole row); empty inside
  double gap = 0;         // |x(uvA) - x^(uvB)|
  bool tangent = false;   // the faces' normals are parallel there
  bool isolated = false;  // no intersection curve of the two faces leaves it
  bool degenerate = false;  // classified by the ring probe (singular relative Hessian, a pole)
  // It lies where a system exceeded its budget (ContactStats::overBudget): on a contact set of
  // positive dimension, probably (coplanar faces: their corners lie on each other), so that its
  // classification means nothing. intersectFaces reports no such point.
  bool unresolved = false;
  // Where not isolated: points on the intersection curves next to it, (uvA, uvB) each, inside
  // both faces: seeds for tracing them.
  std::vector<VecX> branches;
};

struct ContactStats {
  long systems = 0;     // cell systems given to the solver
  long roots = 0;       // roots found before filtering and merging
  long overBudget = 0;  // systems skipped past the budget
  long boxes = 0;       // solver boxes examined
  double cpuSeconds = 0;
};

// Every contact point of a and b, classified (isolated or on curves), sorted by place and then
// by point. Throws nothing for valid surfaces; OCCT is not called.
std::vector<ContactPoint> findContactPoints(const Surface& a, const Surface& b,
                                            const ContactOptions& options = {},
                                            ContactStats* stats = nullptr);
class SurfaceForms;
// The same on the surfaces' forms (surface_cells.h), for a caller that runs other static
// searches on them too.
std::vector<ContactPoint> findContactPoints(const SurfaceForms& a, const SurfaceForms& b,
                                            const ContactOptions& options = {},
                                            ContactStats* stats = nullptr);

}  // namespace tracer
