// A parametric surface x(s), s = (u, v), as Tracer sees it: an OCCT B-spline surface (rational
// or not) on a rectangular parameter box, with periodic directions that wrap.
//
// Analytic faces (plane, sphere, cylinder, cone, torus, revolution, extrusion) are converted to
// their exact rational B-spline form by OCCT, so that every later stage (evaluation, Bernstein
// forms, fitting) works on one representation. The face's natural bounds (its UV box) are kept;
// its domain is that box, unless the face's wires are not iso-lines of the box (a plane with a
// hole, the end face of a filleted edge): then its domain is the region they bound
// (trimmed_domain.h), and contains() tests against it. A clamped B-spline face whose first and
// last pole rows coincide (a surface of revolution built on a non-periodic circle) closes on
// itself: it is made periodic there (the same surface), so that its seam is no boundary.
#pragma once

#include <Geom_BSplineSurface.hxx>
#include <Geom_Surface.hxx>
#include <TopoDS_Face.hxx>

#include <memory>
#include <string>
#include <vector>

#include "tracer/core/types.h"
#include "tracer/geometry/bezier_patches.h"
#include "tracer/geometry/trimmed_domain.h"

namespace tracer {

// Position and first derivatives at one parameter point.
struct SurfaceD1 {
  Vec3 p, du, dv;
  Vec3 normal() const { return du.cross(dv); }  // not normalised
};

// Position, first and second derivatives.
struct SurfaceD2 : SurfaceD1 {
  Vec3 duu, duv, dvv;
};

class Surface {
 public:
  // @param[in] bspline  the surface; must not be null
  // @param[in] box      parameter box, inside the B-spline's own domain
  Surface(Handle(Geom_BSplineSurface) bspline, const ParamBox& box);

  // The face's surface with the face's location applied, converted to B-spline, on the face's
  // UV bounds. Throws DegenerateGeometry for a face of zero extent or with a vanishing normal
  // everywhere, InvalidInput for an infinite face.
  static Surface fromFace(const TopoDS_Face& face);
  // The first face of a shape given as a BREP string (FreeCAD's exportBrepToString()).
  // Throws InvalidInput if the string holds no face or more than one.
  static Surface fromBrep(const std::string& brep);

  const ParamBox& box() const { return box_; }
  bool periodic(int dir) const { return periodic_[dir]; }
  double period(int dir) const { return box_.extent(dir); }
  const Handle(Geom_BSplineSurface)& bspline() const { return bspline_; }
  // The same surface as rational Bezier patches (evaluation and Bernstein forms).
  const BezierPatches& patches() const { return *patches_; }

  // Wraps periodic coordinates into [lower, lower + period), and carries a point past a pole
  // (see pole()) back into the box on the other side: v -> 2 v_pole - v, u -> u + period / 2,
  // once per reflection however far past it is (across both poles of a sphere, u turns back).
  // A point inside the box is its own wrap: checked inline (most calls), the rest out of line.
  Vec2 wrap(const Vec2& s) const {
    // (lower + period, as the out-of-line part compares, so that both agree to the bit)
    const bool in = s.x() >= box_.u0 && (periodic_[0] ? s.x() < box_.u0 + period(0) : s.x() <= box_.u1) &&
                    s.y() >= box_.v0 && (periodic_[1] ? s.y() < box_.v0 + period(1) : s.y() <= box_.v1);
    return in ? s : wrapOutside(s);
  }
  // True where the iso-line dir = lower (end 0) or upper (end 1) is a single point, as at a
  // sphere's poles, and the other direction is periodic: curves pass over it.
  bool pole(int dir, int end) const { return pole_[dir][end]; }
  // True for a pole where the surface has no tangent plane: a cone's apex (the normals next to
  // the row differ along it by more than 1e-3 rad, checked at 16 points). A tool passing
  // through such a point changes the curves there without any tangency (boundary_transition.h's
  // apex points); at a sphere's pole the normal extends, and nothing happens.
  bool apex(int dir, int end) const { return apex_[dir][end]; }
  // b - a, with periodic coordinates reduced to (-period/2, period/2].
  Vec2 delta(const Vec2& a, const Vec2& b) const;
  // True if s lies in the domain: the box up to `slack` in the non-periodic directions, and for
  // a trimmed face the region its wires bound, up to `slack` in parameters.
  bool contains(const Vec2& s, double slack = 0) const;

  Vec3 point(const Vec2& s) const;
  SurfaceD1 d1(const Vec2& s) const;
  SurfaceD2 d2(const Vec2& s) const;

  // The parameters of the face's own surface (FreeCAD's u, v) at the point of s. They equal s
  // for B-spline faces; analytic faces were converted, and their rational parametrisation
  // differs from the angles, so the point is located on the original surface.
  Vec2 faceParameters(const Vec2& s) const;
  // The surface the face had before conversion (null when it was a B-spline already).
  const Handle(Geom_Surface)& original() const { return original_; }
  // The face's UV bounds on original().
  const ParamBox& faceBox() const { return faceBox_; }
  void setOriginal(const Handle(Geom_Surface)& s, const ParamBox& faceBox) {
    original_ = s;
    faceBox_ = faceBox;
  }

  // True for a face (fromFace) with an edge whose pcurve is not an iso-line on the boundary of
  // the UV box: its domain is trimmed() instead of the box.
  bool trimmedInside() const { return trim_ != nullptr; }
  // The trimmed domain, or null for a face that is its box.
  const TrimmedDomain* trimmed() const { return trim_.get(); }

  // The creases: interior knots of direction dir (inside the box) where the B-spline is only C0
  // (multiplicity at least the degree) and its normal jumps (checked at 9 points along the
  // knot line; a jump elsewhere along it is missed).
  const std::vector<double>& creases(int dir) const { return creases_[dir]; }
  // True if the parameter path from a to a + delta(a, b) meets a crease line (one on it counts).
  bool crossesCrease(const Vec2& a, const Vec2& b) const;

  // Largest |x_u| and |x_v| over a sample grid: a scale for parameter-space tolerances.
  double speed(int dir) const { return speed_[dir]; }
  // Diameter of the sample grid's bounding box: a length scale.
  double size() const { return size_; }

 private:
  Handle(Geom_BSplineSurface) bspline_;
  Handle(Geom_Surface) original_;  // null: the face's surface is bspline_ itself
  ParamBox faceBox_;               // the face's UV bounds on original_
  std::shared_ptr<const BezierPatches> patches_;
  ParamBox box_;
  bool periodic_[2] = {false, false};
  Vec2 wrapOutside(const Vec2& s) const;
  bool pole_[2][2] = {{false, false}, {false, false}};
  bool apex_[2][2] = {{false, false}, {false, false}};
  double speed_[2] = {1, 1};
  double size_ = 1;
  std::vector<double> creases_[2];
  std::shared_ptr<const TrimmedDomain> trim_;
};

}  // namespace tracer
