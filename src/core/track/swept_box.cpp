#include "tracer/track/swept_box.h"

#include <BRepBndLib.hxx>
#include <Bnd_Box.hxx>

#include <algorithm>
#include <cmath>

namespace tracer {
namespace {

Box3 polesBox(const BezierPatches& patches) {
  Box3 b;
  for (int i = 0; i < patches.countU(); ++i)
    for (int j = 0; j < patches.countV(); ++j)
      for (const Vec4& p : patches.patch(i, j).poles) b.add(Vec3(p.head<3>() / p.w()));
  return b;
}

// A box holding U(s) over the face, or an empty box with `known` false.
Box3 fieldBox(const DeformingSurface& surface, bool& known) {
  known = !surface.motion();  // a rigid motion's sweep is not bounded here: never culled
  if (!known) return Box3();
  const OffsetField& f = surface.field();
  Box3 b;
  switch (f.kind()) {
    case FieldKind::Static:
      b.add(Vec3::Zero());
      return b;
    case FieldKind::Translation:
      b.add(f.constant());
      return b;
    case FieldKind::Morph:
      if (const Surface* target = f.morphTarget()) {
        const Box3 y = polesBox(target->patches()), x = polesBox(surface.base().patches());
        b.add(y.lo - x.hi);
        b.add(y.hi - x.lo);
        return b;
      }
      break;
    default: {
      if (const BezierPatches* p = f.bezierPatches()) return polesBox(*p);
      Eigen::Matrix3d A;
      Vec3 c;
      if (f.affineInPoint(A, c)) {
        // U = A x + c over the hull of x's poles: within the box of the images of its corners.
        const Box3 x = polesBox(surface.base().patches());
        for (int k = 0; k < 8; ++k)
          b.add(Vec3(A * Vec3(k & 1 ? x.hi.x() : x.lo.x(), k & 2 ? x.hi.y() : x.lo.y(), k & 4 ? x.hi.z() : x.lo.z()) + c));
        return b;
      }
      break;
    }
  }
  known = false;
  return b;
}

}  // namespace

SweptBoxes sweptBoxes(const TopoDS_Face& face, const DeformingSurface& surface, double t0, double t1,
                      int slabs, double margin) {
  SweptBoxes out;
  out.t0 = std::min(t0, t1);
  out.t1 = std::max(t0, t1);
  bool known = false;
  const Box3 u = fieldBox(surface, known);
  if (!known || slabs < 1) return out;
  Bnd_Box bb;
  BRepBndLib::Add(face, bb, false);
  Box3 rest;
  if (bb.IsVoid() || bb.IsOpen()) {
    rest = polesBox(surface.base().patches());
  } else {
    double x0, y0, z0, x1, y1, z1;
    bb.Get(x0, y0, z0, x1, y1, z1);
    rest.add(Vec3(x0, y0, z0));
    rest.add(Vec3(x1, y1, z1));
  }
  for (int k = 0; k < slabs; ++k) {
    const double ta = out.t0 + (out.t1 - out.t0) * k / slabs;
    const double tb = k + 1 == slabs ? out.t1 : out.t0 + (out.t1 - out.t0) * (k + 1) / slabs;
    Box3 b;
    // [ta, tb] x [u.lo, u.hi] per coordinate: the extremes are at the corners.
    for (double t : {ta, tb}) {
      b.add(Vec3(rest.lo + t * u.lo));
      b.add(Vec3(rest.lo + t * u.hi));
      b.add(Vec3(rest.hi + t * u.lo));
      b.add(Vec3(rest.hi + t * u.hi));
    }
    out.slabs.push_back(b.enlarged(margin));
  }
  return out;
}

bool overlappingSlabs(const SweptBoxes& a, const SweptBoxes& b, int slabs, int& first, int& last) {
  first = -1;
  last = -1;
  for (int k = 0; k < slabs; ++k) {
    const bool meet = !a.bounded() || !b.bounded() || a.slabs[k].meets(b.slabs[k]);
    if (!meet) continue;
    if (first < 0) first = k;
    last = k;
  }
  return first >= 0;
}

}  // namespace tracer
