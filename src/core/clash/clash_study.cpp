// ClashStudy: the parts' swept boxes and the per-slab hierarchy at construction, the permanent
// contacts, then the near pairs tracked in parallel.
#include "tracer/clash/clash_study.h"

#include <BRepAdaptor_Surface.hxx>
#include <BRepBndLib.hxx>
#include <BRepExtrema_DistShapeShape.hxx>
#include <BRep_Builder.hxx>
#include <Bnd_Box.hxx>
#include <Standard_Failure.hxx>
#include <TopLoc_Location.hxx>
#include <TopoDS_Compound.hxx>
#include <gp_Trsf.hxx>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <map>
#include <numeric>
#include <optional>
#include <thread>

#include "tracer/core/error.h"
#include "tracer/core/failure.h"
#include "tracer/track/swept_box.h"

namespace tracer {
namespace {

double secondsSince(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// How a face (or a whole part) moves, where it moves rigidly: its placement g(t) relative to
// the face as given, and a bound on the speed of its points.
struct Motion {
  Vec3 shift = Vec3::Zero();          // a Translation field: g(t) = x + t shift
  const RigidMotion* rigid = nullptr; // a rigid motion of a static field
  Rigid at(double t) const {
    if (rigid) return rigid->at(t);
    return {Mat3::Identity(), t * shift};
  }
  // The largest speed over [ta, tb] of a point within `radius` of `center` (the face as given).
  double speed(double ta, double tb, const Vec3& center, double radius) const {
    if (!rigid) return shift.norm();
    double out = 0;
    const auto& pieces = rigid->pieces();
    for (size_t i = 0; i < pieces.size(); ++i) {
      const ScrewPiece& p = pieces[i];
      const bool before = i > 0 && tb < p.t0, after = i + 1 < pieces.size() && ta > p.t1;
      if (before || after) continue;
      const Vec3 r = p.start.apply(center) - p.point;
      const double off = (r - r.dot(p.axis) * p.axis).norm() + radius;
      out = std::max(out, std::abs(p.rate) * off + std::abs(p.advanceRate));
    }
    return out;
  }
};

// The velocity field v(y) = w x y + u of a rigid motion's frame at world points y, on one of
// its pieces.
struct Twist {
  Vec3 w = Vec3::Zero(), u = Vec3::Zero();
};

// The twists of `m` on the pieces that meet [ta, tb].
std::vector<Twist> twists(const Motion& m, double ta, double tb) {
  if (!m.rigid) return {Twist{Vec3::Zero(), m.shift}};
  std::vector<Twist> out;
  const auto& pieces = m.rigid->pieces();
  for (size_t i = 0; i < pieces.size(); ++i) {
    const ScrewPiece& p = pieces[i];
    if ((i > 0 && tb < p.t0) || (i + 1 < pieces.size() && ta > p.t1)) continue;
    const Vec3 w = p.rate * p.axis;
    out.push_back({w, -w.cross(p.point) + p.advanceRate * p.axis});
  }
  return out;
}

// A bound on how fast the distance of two rigid parts can change over [ta, tb]: the largest
// speed of A's points relative to B's frame. A point of A at world y moves relative to B's frame
// at |v_A(y) - v_B(y)| = |w x y + u| (the twist difference), y within A's rest box carried by A
// at the middle of the slab, enlarged by how far A moves in half the slab: at most
// |w x c + u| + max over the box's corners of |w x (corner - c)| + |w| x (that enlargement),
// c the box's centre (|w x .| is convex: its largest value on the box is at a corner).
double relativeSpeed(const Motion& ma, const Motion& mb, double ta, double tb, const Box3& box) {
  const double tm = 0.5 * (ta + tb);
  const Rigid g = ma.at(tm);
  const Vec3 c = 0.5 * (box.lo + box.hi);
  const Vec3 y = g.apply(c);
  const double slack = ma.speed(ta, tb, c, 0.5 * (box.hi - box.lo).norm()) * 0.5 * (tb - ta);
  double out = 0;
  for (const Twist& a : twists(ma, ta, tb))
    for (const Twist& b : twists(mb, ta, tb)) {
      const Vec3 w = a.w - b.w, u = a.u - b.u;
      double spin = 0;
      for (int k = 0; k < 8; ++k) {
        const Vec3 corner(k & 1 ? box.hi.x() : box.lo.x(), k & 2 ? box.hi.y() : box.lo.y(),
                          k & 4 ? box.hi.z() : box.lo.z());
        spin = std::max(spin, w.cross(g.R * (corner - c)).norm());
      }
      out = std::max(out, (w.cross(y) + u).norm() + spin + w.norm() * slack);
    }
  return out;
}

// The face's motion if it moves rigidly (a static field, or a translation, without a
// deformation), else none.
std::optional<Motion> rigidMotionOf(const DeformingSurface& s) {
  const FieldKind k = s.field().kind();
  if (k == FieldKind::Static) {
    Motion m;
    m.rigid = s.motion();
    return m;
  }
  if (k == FieldKind::Translation && !s.motion()) {
    Motion m;
    m.shift = s.field().constant();
    return m;
  }
  return std::nullopt;
}

bool samePlacement(const Rigid& a, const Rigid& b, double size) {
  return (a.R - b.R).cwiseAbs().maxCoeff() <= 1e-12 && (a.p - b.p).norm() <= 1e-12 * std::max(1.0, size);
}

Box3 toBox3(const Bnd_Box& b) {
  Box3 out;
  if (b.IsVoid()) return out;
  double x0, y0, z0, x1, y1, z1;
  b.Get(x0, y0, z0, x1, y1, z1);
  out.add(Vec3(x0, y0, z0));
  out.add(Vec3(x1, y1, z1));
  return out;
}

Box3 restBox(const TopoDS_Shape& s) {
  Bnd_Box b;
  BRepBndLib::Add(s, b, false);
  return toBox3(b);
}

// The boxes of a shape of rest box `rest` moved by `m` over the slabs of [t0, t1].
std::vector<Box3> rigidBoxes(const Box3& rest, const Motion& m, double t0, double t1, int slabs, double margin) {
  std::vector<Box3> out(slabs);
  if (rest.empty()) return out;
  const Vec3 center = 0.5 * (rest.lo + rest.hi);
  const double radius = 0.5 * (rest.hi - rest.lo).norm();
  for (int k = 0; k < slabs; ++k) {
    const double ta = t0 + (t1 - t0) * k / slabs, tb = t0 + (t1 - t0) * (k + 1) / slabs, tm = 0.5 * (ta + tb);
    const Rigid g = m.at(tm);
    Box3 b;
    for (int c = 0; c < 8; ++c)
      b.add(g.apply(Vec3(c & 1 ? rest.hi.x() : rest.lo.x(), c & 2 ? rest.hi.y() : rest.lo.y(),
                         c & 4 ? rest.hi.z() : rest.lo.z())));
    out[k] = b.enlarged(m.speed(ta, tb, center, radius) * 0.5 * (tb - ta) + margin);
  }
  return out;
}

// A bounding volume hierarchy over boxes (median split on the longest axis, leaves of up to
// two boxes): the boxes meeting a query box, with the number of box tests made.
class BoxTree {
 public:
  explicit BoxTree(const std::vector<Box3>& boxes) : boxes_(boxes) {
    for (size_t i = 0; i < boxes.size(); ++i)
      if (!boxes[i].empty()) order_.push_back(static_cast<int>(i));
    if (!order_.empty()) build(0, static_cast<int>(order_.size()));
  }
  template <class F>
  void query(const Box3& q, long& tests, F&& found) const {
    if (nodes_.empty()) return;
    int stack[128], top = 0;
    stack[top++] = 0;
    while (top) {
      const Node& n = nodes_[stack[--top]];
      ++tests;
      if (!n.box.meets(q)) continue;
      if (n.left < 0) {
        for (int k = n.begin; k < n.end; ++k) {
          ++tests;
          if (boxes_[order_[k]].meets(q)) found(order_[k]);
        }
      } else {
        stack[top++] = n.left;
        stack[top++] = n.right;
      }
    }
  }

 private:
  struct Node {
    Box3 box;
    int left = -1, right = -1, begin = 0, end = 0;
  };
  int build(int begin, int end) {
    const int id = static_cast<int>(nodes_.size());
    nodes_.emplace_back();
    Box3 box;
    for (int k = begin; k < end; ++k) box.add(boxes_[order_[k]]);
    nodes_[id].box = box;
    nodes_[id].begin = begin;
    nodes_[id].end = end;
    if (end - begin <= 2) return id;
    int axis = 0;
    (box.hi - box.lo).maxCoeff(&axis);
    const int mid = (begin + end) / 2;
    std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end, [&](int a, int b) {
      return boxes_[a].lo[axis] + boxes_[a].hi[axis] < boxes_[b].lo[axis] + boxes_[b].hi[axis];
    });
    const int l = build(begin, mid), r = build(mid, end);
    nodes_[id].left = l;
    nodes_[id].right = r;
    return id;
  }
  const std::vector<Box3>& boxes_;
  std::vector<int> order_;
  std::vector<Node> nodes_;
};

gp_Trsf toTrsf(const Rigid& g) {
  gp_Trsf t;
  t.SetValues(g.R(0, 0), g.R(0, 1), g.R(0, 2), g.p.x(), g.R(1, 0), g.R(1, 1), g.R(1, 2), g.p.y(), g.R(2, 0),
              g.R(2, 1), g.R(2, 2), g.p.z());
  return t;
}

// The shape placed by g (a location: no geometry is copied).
TopoDS_Shape moved(const TopoDS_Shape& s, const Rigid& g) { return s.Moved(TopLoc_Location(toTrsf(g))); }

TopoDS_Shape facesCompound(const ShapeSide& side) {
  TopoDS_Compound c;
  BRep_Builder b;
  b.MakeCompound(c);
  for (int i = 0; i < side.faceCount(); ++i) b.Add(c, side.face(i));
  return c;
}

// Distance of two shapes, with a point of the first where they come closest.
double distance(const TopoDS_Shape& a, const TopoDS_Shape& b, Vec3* point = nullptr) {
  BRepExtrema_DistShapeShape d;
  d.SetFlag(Extrema_ExtFlag_MIN);
  d.LoadS1(a);
  d.LoadS2(b);
  d.Perform();
  if (!d.IsDone() || d.NbSolution() < 1) return 1e300;
  if (point) {
    const gp_Pnt p = d.PointOnShape1(1);
    *point = Vec3(p.X(), p.Y(), p.Z());
  }
  return d.Value();
}

// A face's analytic surface after a placement: its kind, a point (origin or centre), a unit
// direction (normal or axis) and radii. kind 0: none (not analytic).
struct Analytic {
  int kind = 0;  // 1 plane, 2 cylinder, 3 sphere, 4 torus
  Vec3 p = Vec3::Zero(), d = Vec3::UnitZ();
  double r1 = 0, r2 = 0;
};

Vec3 vec(const gp_XYZ& x) { return Vec3(x.X(), x.Y(), x.Z()); }

Analytic analyticOf(const TopoDS_Face& face) {
  Analytic a;
  BRepAdaptor_Surface s(face, false);
  switch (s.GetType()) {
    case GeomAbs_Plane:
      a.kind = 1;
      a.p = vec(s.Plane().Location().XYZ());
      a.d = vec(s.Plane().Axis().Direction().XYZ());
      break;
    case GeomAbs_Cylinder:
      a.kind = 2;
      a.p = vec(s.Cylinder().Location().XYZ());
      a.d = vec(s.Cylinder().Axis().Direction().XYZ());
      a.r1 = s.Cylinder().Radius();
      break;
    case GeomAbs_Sphere:
      a.kind = 3;
      a.p = vec(s.Sphere().Location().XYZ());
      a.r1 = s.Sphere().Radius();
      break;
    case GeomAbs_Torus:
      a.kind = 4;
      a.p = vec(s.Torus().Location().XYZ());
      a.d = vec(s.Torus().Axis().Direction().XYZ());
      a.r1 = s.Torus().MajorRadius();
      a.r2 = s.Torus().MinorRadius();
      break;
    default:
      break;
  }
  return a;
}

Analytic placed(Analytic a, const Rigid& g) {
  a.p = g.apply(a.p);
  a.d = g.R * a.d;
  return a;
}

// The same surface (as point sets) within `tol`.
bool sameSurface(const Analytic& a, const Analytic& b, double tol) {
  if (a.kind == 0 || a.kind != b.kind) return false;
  const bool parallel = a.d.cross(b.d).norm() <= 1e-9;
  const Vec3 w = b.p - a.p;
  switch (a.kind) {
    case 1:
      return parallel && std::abs(w.dot(a.d)) <= tol;
    case 2:
      return parallel && (w - w.dot(a.d) * a.d).norm() <= tol && std::abs(a.r1 - b.r1) <= tol;
    case 3:
      return w.norm() <= tol && std::abs(a.r1 - b.r1) <= tol;
    case 4:
      return parallel && w.norm() <= tol && std::abs(a.r1 - b.r1) <= tol && std::abs(a.r2 - b.r2) <= tol;
  }
  return false;
}

const char* surfaceName(int kind) {
  static const char* names[] = {"", "planes", "cylinders", "spheres", "tori"};
  return names[kind];
}

std::string partName(const ClashPart& p, int i) { return p.name.empty() ? "part " + std::to_string(i) : p.name; }

// Separation certificates for two rigid parts over [t0, t1], marched in windows from t0
// forwards and from t1 backwards: the distance of their faces at the middle of a window, less
// how far it can shrink in half the window (relativeSpeed over the window), still above
// `margin` proves the parts apart over the window, and the next one is longer; otherwise the
// window is shortened to what that distance proves and tried again, down to `shortest`, where
// the march stops (as where the parts are within `touch`). Returns the hull of what neither
// march proved apart (empty: apart for all time) and counts the distances computed.
struct Hull {
  double lo = 1e300, hi = -1e300;
  bool empty() const { return lo > hi; }
};

// The faces of a part with their rest boxes, for the certificates' distances.
struct BoxedFaces {
  std::vector<TopoDS_Face> faces;
  std::vector<Box3> boxes;
  explicit BoxedFaces(const ShapeSide& s) {
    for (int f = 0; f < s.faceCount(); ++f) {
      faces.push_back(s.face(f));
      boxes.push_back(restBox(s.face(f)));
    }
  }
};

// The box of `b` carried by g (its corners').
Box3 carried(const Box3& b, const Rigid& g) {
  Box3 out;
  for (int c = 0; c < 8; ++c)
    out.add(g.apply(Vec3(c & 1 ? b.hi.x() : b.lo.x(), c & 2 ? b.hi.y() : b.lo.y(), c & 4 ? b.hi.z() : b.lo.z())));
  return out;
}

double boxDistance(const Box3& a, const Box3& b) {
  return (a.lo - b.hi).cwiseMax(b.lo - a.hi).cwiseMax(0.0).norm();
}

// A lower bound on the distance of A's faces placed by g (in B's frame) and B's, exact below
// `enough`: face pairs whose boxes are `enough` apart or more are left out, and the exact
// distance (BRepExtrema) is taken between the faces of the pairs that remain (none: the boxes'
// distance). Counts the exact distances.
double distanceBelow(const BoxedFaces& a, const BoxedFaces& b, const Rigid& g, double enough, long& exact) {
  std::vector<Box3> moved(a.boxes.size());
  for (size_t i = 0; i < a.boxes.size(); ++i) moved[i] = carried(a.boxes[i], g);
  std::vector<char> nearA(a.faces.size(), 0), nearB(b.faces.size(), 0);
  double lower = 1e300;
  bool any = false;
  for (size_t i = 0; i < moved.size(); ++i)
    for (size_t j = 0; j < b.boxes.size(); ++j) {
      const double d = boxDistance(moved[i], b.boxes[j]);
      if (d >= enough) {
        lower = std::min(lower, d);
        continue;
      }
      nearA[i] = nearB[j] = 1;
      any = true;
    }
  if (!any) return lower;
  TopoDS_Compound ca, cb;
  BRep_Builder builder;
  builder.MakeCompound(ca);
  builder.MakeCompound(cb);
  for (size_t i = 0; i < a.faces.size(); ++i)
    if (nearA[i]) builder.Add(ca, a.faces[i]);
  for (size_t j = 0; j < b.faces.size(); ++j)
    if (nearB[j]) builder.Add(cb, b.faces[j]);
  ++exact;
  return std::min(lower, distance(ca.Moved(TopLoc_Location(toTrsf(g))), cb));
}

Hull unproven(const BoxedFaces& a, const BoxedFaces& b, const Motion& ma, const Motion& mb, double t0, double t1,
              const Box3& box, double margin, double touch, double shortest, long& evaluations) {
  // Marches from `from` towards `to` (either way); returns how far it proved them apart. Each
  // step takes the distance at p, `guess` ahead of t: it proves [p - reach, p + reach], reach
  // from the speed bound over the window [t, p + guess]; where that covers the window the march
  // moves on to its end and guesses the next reach from this one, else it tries a shorter one.
  auto march = [&](double from, double to) {
    const double dir = to > from ? 1 : -1;
    double t = from, guess = std::max(0.5 * shortest, std::abs(to - from) / 32);
    while (dir * (to - t) > 0) {
      const double end = dir > 0 ? std::min(to, t + 2 * guess) : std::max(to, t - 2 * guess);
      const double p = 0.5 * (t + end), half = 0.5 * std::abs(end - t);
      // A carried into B's frame: one placement, then the distance of the faces (exact where
      // it could fail to prove the window: below margin + speed x half, by the faces' boxes).
      const double speed = relativeSpeed(ma, mb, std::min(t, end), std::max(t, end), box);
      const Rigid g = mb.at(p).inverse() * ma.at(p);
      const double d = distanceBelow(a, b, g, margin + speed * half + touch, evaluations);
      if (d <= touch) return t;
      const double reach = speed > 0 ? (d - margin) / speed : 1e300;  // proven apart within reach of p
      // The next window's half: a little less than this reach (the speed bound changes slowly
      // from one window to the next, and falls as the window shortens), at most 2.5 x longer.
      if (reach >= half) {
        t = end;  // the speed bound holds over the window only
        guess = std::max(0.5 * shortest, std::min(2.5 * guess, 0.95 * reach));
      } else {
        if (2 * half <= shortest) return t;
        guess = std::max(0.5 * shortest, 0.9 * reach);
      }
    }
    return to;
  };
  Hull hull;
  const double lo = march(t0, t1);
  if (lo >= t1) return hull;
  hull.lo = lo;
  hull.hi = march(t1, lo);
  return hull;
}

}  // namespace

ClashStudy::ClashStudy(std::vector<ClashPart> parts, double t0, double t1, ClashOptions options)
    : parts_(std::move(parts)), t0_(t0), t1_(t1), options_(std::move(options)) {
  const int n = static_cast<int>(parts_.size());
  if (n < 2) throw InvalidInput("ClashStudy: at least two parts are needed, got " + std::to_string(n));
  for (int i = 0; i < n; ++i)
    if (!parts_[i].side) throw InvalidInput("ClashStudy: part " + std::to_string(i) + " has no shape");
  if (!std::isfinite(t0) || !std::isfinite(t1)) throw InvalidInput("ClashStudy: t0 and t1 must be finite");
  if (!(t1 > t0)) throw InvalidInput("ClashStudy: t1 must be greater than t0");
  const double tol = options_.track.track.tolerance;
  if (!(tol > 0) || !std::isfinite(tol)) throw InvalidInput("ClashStudy: the tolerance must be positive");
  if (options_.slabs < 1) throw InvalidInput("ClashStudy: slabs must be at least 1");
  if (options_.permanentSamples < 2) throw InvalidInput("ClashStudy: permanentSamples must be at least 2");
  const int slabs = options_.slabs;
  const double margin = options_.margin > 0 ? options_.margin : 10 * tol;
  const double touch = options_.contactDistance > 0 ? options_.contactDistance : 10 * tol;
  ClashStats& st = stats_;
  st.parts = n;
  st.pairs = n * (n - 1) / 2;

  // The parts' motions: rigid where every face moves by the same placement at the sample times
  // (and the breaks of their motions).
  std::vector<double> samples;
  for (int k = 0; k < options_.permanentSamples; ++k)
    samples.push_back(t0 + (t1 - t0) * k / (options_.permanentSamples - 1));
  auto clock = std::chrono::steady_clock::now();
  std::vector<std::optional<Motion>> faceMotion;
  std::vector<int> faceBase(n + 1, 0);
  for (int i = 0; i < n; ++i) faceBase[i + 1] = faceBase[i] + parts_[i].side->faceCount();
  faceMotion.resize(faceBase[n]);
  std::vector<std::optional<Motion>> partMotion(n);
  std::vector<std::vector<double>> partTimes(n);
  for (int i = 0; i < n; ++i) {
    const ShapeSide& s = *parts_[i].side;
    bool rigid = true;
    for (int f = 0; f < s.faceCount(); ++f) {
      faceMotion[faceBase[i] + f] = rigidMotionOf(*s.surface(f));
      rigid = rigid && faceMotion[faceBase[i] + f].has_value();
    }
    std::vector<double>& times = partTimes[i];
    times = samples;
    if (rigid && faceMotion[faceBase[i]]->rigid)
      for (double b : faceMotion[faceBase[i]]->rigid->breaks(t0, t1)) times.push_back(b);
    for (int f = 1; rigid && f < s.faceCount(); ++f)
      for (double t : times)
        rigid = rigid && samePlacement(faceMotion[faceBase[i]]->at(t), faceMotion[faceBase[i] + f]->at(t), s.size());
    if (rigid) partMotion[i] = faceMotion[faceBase[i]];
  }

  // Swept boxes: of every face (rigid: its rest box carried; else swept_box.h), and of every
  // part (rigid: its rest box carried; else the union of its faces'). A face without a box
  // (a field swept_box.h cannot bound) makes its part meet everything.
  std::vector<std::vector<Box3>> faceBoxes(faceBase[n]);
  std::vector<char> faceBounded(faceBase[n], 1);
  tbb::parallel_for(0, n, [&](int i) {
    const ShapeSide& s = *parts_[i].side;
    tbb::parallel_for(0, s.faceCount(), [&](int f) {
      const int id = faceBase[i] + f;
      if (faceMotion[id]) {
        faceBoxes[id] = rigidBoxes(restBox(s.face(f)), *faceMotion[id], t0, t1, slabs, margin);
      } else {
        SweptBoxes sb = sweptBoxes(s.face(f), *s.surface(f), t0, t1, slabs, margin);
        faceBounded[id] = sb.bounded();
        faceBoxes[id] = sb.bounded() ? std::move(sb.slabs) : std::vector<Box3>(slabs);
      }
    });
  });
  std::vector<std::vector<Box3>> partBoxes(n, std::vector<Box3>(slabs));
  std::vector<char> partBounded(n, 1);
  for (int i = 0; i < n; ++i) {
    if (partMotion[i]) {
      partBoxes[i] = rigidBoxes(restBox(parts_[i].side->shape()), *partMotion[i], t0, t1, slabs, margin);
      continue;
    }
    for (int f = faceBase[i]; f < faceBase[i + 1]; ++f) {
      partBounded[i] = partBounded[i] && faceBounded[f];
      for (int k = 0; k < slabs; ++k) partBoxes[i][k].add(faceBoxes[f][k]);
    }
  }
  st.boxSeconds = secondsSince(clock);

  // Per slab, the hierarchy over the bounded parts' boxes: each part queries it for the parts
  // after it whose boxes meet its own. The slab range of a pair is the union of its slabs.
  clock = std::chrono::steady_clock::now();
  std::map<std::pair<int, int>, std::pair<int, int>> near;  // (a, b) -> (first slab, last slab)
  auto mark = [&](int a, int b, int k) {
    auto [it, fresh] = near.emplace(std::make_pair(a, b), std::make_pair(k, k));
    if (!fresh) it->second.second = k;
  };
  std::vector<Box3> slabBoxes(n);
  for (int k = 0; k < slabs; ++k) {
    for (int i = 0; i < n; ++i) slabBoxes[i] = partBounded[i] ? partBoxes[i][k] : Box3();
    const BoxTree tree(slabBoxes);
    for (int i = 0; i < n; ++i) {
      if (!partBounded[i]) {
        for (int j = 0; j < n; ++j)
          if (j != i) mark(std::min(i, j), std::max(i, j), k);
        continue;
      }
      tree.query(slabBoxes[i], st.boxTests, [&](int j) {
        if (j > i) mark(i, j, k);
      });
    }
  }
  st.near = static_cast<int>(near.size());

  // Each near pair: same motion (checked once at t0), else its face pairs culled by the faces'
  // boxes over the pair's slabs.
  for (const auto& [ab, range] : near) {
    ClashPair p;
    p.a = ab.first;
    p.b = ab.second;
    p.t0 = range.first == 0 ? t0 : t0 + (t1 - t0) * range.first / slabs;
    p.t1 = range.second + 1 == slabs ? t1 : t0 + (t1 - t0) * (range.second + 1) / slabs;
    const ShapeSide &A = *parts_[p.a].side, &B = *parts_[p.b].side;
    for (int fa = 0; fa < A.faceCount(); ++fa)
      for (int fb = 0; fb < B.faceCount(); ++fb) {
        const std::vector<Box3>&ba = faceBoxes[faceBase[p.a] + fa], &bb = faceBoxes[faceBase[p.b] + fb];
        const bool always = !faceBounded[faceBase[p.a] + fa] || !faceBounded[faceBase[p.b] + fb];
        int first = -1, last = -1;
        for (int k = range.first; k <= range.second; ++k)
          if (always || ba[k].meets(bb[k])) {
            if (first < 0) first = k;
            last = k;
          }
        if (first < 0) continue;
        ShapePair sp;
        sp.faceA = fa;
        sp.faceB = fb;
        sp.t0 = first == 0 ? t0 : t0 + (t1 - t0) * first / slabs;
        sp.t1 = last + 1 == slabs ? t1 : t0 + (t1 - t0) * (last + 1) / slabs;
        p.facePairs.push_back(sp);
      }
    if (!p.facePairs.empty()) {
      p.kind = ClashKind::Tracked;
      pairs_.push_back(std::move(p));
    }
  }
  st.cullSeconds = secondsSince(clock);

  // Permanent contacts (in parallel: each is a few distance computations).
  clock = std::chrono::steady_clock::now();
  std::vector<char> drop(pairs_.size(), 0);
  tbb::parallel_for(size_t(0), pairs_.size(), [&](size_t q) {
    ClashPair& p = pairs_[q];
    if (!partMotion[p.a] || !partMotion[p.b]) return;
    const Motion &ma = *partMotion[p.a], &mb = *partMotion[p.b];
    std::vector<double> times = partTimes[p.a];
    times.insert(times.end(), partTimes[p.b].begin(), partTimes[p.b].end());
    std::sort(times.begin(), times.end());
    const ShapeSide &A = *parts_[p.a].side, &B = *parts_[p.b].side;
    const double size = std::max(A.size(), B.size());
    try {
      bool same = true;
      for (double t : times) same = same && samePlacement(ma.at(t), mb.at(t), size);
      if (same) {
        const Rigid g = ma.at(t0);
        Vec3 point;
        if (distance(moved(facesCompound(A), g), moved(facesCompound(B), g), &point) <= touch) {
          p.kind = ClashKind::Permanent;
          p.reason = "same motion";
          p.point = point;
        } else {
          drop[q] = 1;  // apart for all time
        }
        p.facePairs.clear();
        return;
      }
      for (const ShapePair& sp : p.facePairs) {
        const Analytic fa = analyticOf(A.face(sp.faceA)), fb = analyticOf(B.face(sp.faceB));
        if (fa.kind == 0 || fa.kind != fb.kind) continue;
        bool coincident = true;
        for (double t : times) coincident = coincident && sameSurface(placed(fa, ma.at(t)), placed(fb, mb.at(t)), tol);
        if (!coincident) continue;
        Vec3 point = Vec3::Zero(), first = Vec3::Zero();
        bool touching = true;
        // The surfaces coincide at every sample time and break; the faces are checked for
        // touching at the evenly spaced samples only (a distance each).
        for (size_t k = 0; touching && k < samples.size(); ++k) {
          touching = distance(moved(A.face(sp.faceA), ma.at(samples[k])), moved(B.face(sp.faceB), mb.at(samples[k])),
                              &point) <= touch;
          if (k == 0) first = point;
        }
        if (!touching) continue;
        p.kind = ClashKind::Permanent;
        p.reason = std::string("coincident ") + surfaceName(fa.kind) + ", faces " + std::to_string(sp.faceA) +
                   " and " + std::to_string(sp.faceB);
        p.point = first;
        p.facePairs.clear();
        return;
      }
    } catch (const Standard_Failure&) {
      // The check failed (OCCT): the pair is tracked like any other.
    }
  });
  st.permanentSeconds = secondsSince(clock);

  // Separation certificates for the tracked pairs of rigid parts: the time where they are not
  // proven apart, to which their face pairs are cut (none: culled).
  clock = std::chrono::steady_clock::now();
  std::vector<long> evaluations(pairs_.size(), 0);
  if (options_.prove)
    tbb::parallel_for(size_t(0), pairs_.size(), [&](size_t q) {
      ClashPair& p = pairs_[q];
      if (drop[q] || p.kind != ClashKind::Tracked || !partMotion[p.a] || !partMotion[p.b]) return;
      // A: the part of the smaller box (the relative speed is bounded over A's points).
      int a = p.a, b = p.b;
      Box3 ba = restBox(parts_[a].side->shape()), bb = restBox(parts_[b].side->shape());
      if ((bb.hi - bb.lo).norm() < (ba.hi - ba.lo).norm()) std::swap(a, b), std::swap(ba, bb);
      try {
        const Hull h = unproven(BoxedFaces(*parts_[a].side), BoxedFaces(*parts_[b].side), *partMotion[a],
                                *partMotion[b], p.t0, p.t1, ba, margin, touch, options_.proveShortest * (t1 - t0),
                                evaluations[q]);
        if (h.empty()) {
          drop[q] = 2;
          return;
        }
        std::vector<ShapePair> cut;
        for (ShapePair sp : p.facePairs) {
          sp.t0 = std::max(sp.t0, h.lo);
          sp.t1 = std::min(sp.t1, h.hi);
          if (sp.t1 > sp.t0) cut.push_back(sp);
        }
        p.facePairs = std::move(cut);
        p.t0 = std::max(p.t0, h.lo);
        p.t1 = std::min(p.t1, h.hi);
        if (p.facePairs.empty()) drop[q] = 2;
      } catch (const Standard_Failure&) {
        // The distance failed (OCCT): the pair is tracked over its slabs.
      }
    });
  for (size_t q = 0; q < pairs_.size(); ++q) {
    st.distanceChecks += evaluations[q];
    st.proven += drop[q] == 2;
  }
  std::vector<ClashPair> kept;
  for (size_t q = 0; q < pairs_.size(); ++q)
    if (!drop[q]) kept.push_back(std::move(pairs_[q]));
  pairs_ = std::move(kept);
  for (const ClashPair& p : pairs_) {
    st.permanent += p.kind == ClashKind::Permanent;
    st.tracked += p.kind == ClashKind::Tracked;
    if (p.kind == ClashKind::Tracked) st.facePairs += static_cast<int>(p.facePairs.size());
  }
  st.culled = st.pairs - st.tracked - st.permanent;
  st.proveSeconds = secondsSince(clock);
}

ClashResult ClashStudy::run(const std::vector<double>& times, const ProgressCallback& progress) const {
  if (times.empty()) throw InvalidInput("ClashStudy.run: no times given");
  for (size_t i = 0; i < times.size(); ++i) {
    if (!std::isfinite(times[i]) || times[i] < t0_ || times[i] > t1_)
      throw InvalidInput("ClashStudy.run: time " + std::to_string(times[i]) + " is not in [t0, t1]");
    if (i && times[i] < times[i - 1]) throw InvalidInput("ClashStudy.run: times must increase");
  }
  ClashResult out;
  out.times = times;
  out.pairs = pairs_;
  out.stats = stats_;
  ClashStats& st = out.stats;
  const size_t nt = times.size();
  const double touch = options_.contactDistance > 0 ? options_.contactDistance : 10 * options_.track.track.tolerance;

  std::vector<size_t> tracked;
  long total = 0;
  for (size_t q = 0; q < out.pairs.size(); ++q)
    if (out.pairs[q].kind == ClashKind::Tracked) {
      tracked.push_back(q);
      total += static_cast<long>(out.pairs[q].facePairs.size() * nt);
    }
  const std::thread::id caller = std::this_thread::get_id();
  std::atomic<long> finished{0};
  std::atomic<bool> cancelled{false};
  std::vector<std::exception_ptr> cancels(tracked.size());
  const auto clock = std::chrono::steady_clock::now();

  auto trackPair = [&](size_t k) {
    ClashPair& p = out.pairs[tracked[k]];
    const long mine = static_cast<long>(p.facePairs.size() * nt);
    // Progress from this pair's tracker (its own calling thread's frames), added to the pairs
    // already finished; the caller's callback only on the caller's thread.
    const ProgressCallback cb = [&](int done, int, double t) {
      if (cancelled) return false;
      if (!progress || std::this_thread::get_id() != caller) return true;
      if (!progress(static_cast<int>(std::min(total, finished + done)), static_cast<int>(total), t)) cancelled = true;
      return !cancelled.load();
    };
    try {
      const ShapeTracker tracker(parts_[p.a].side, parts_[p.b].side, t0_, t1_, p.facePairs, options_.track);
      p.result = tracker.run(times, cb);
    } catch (const Cancelled&) {
      cancels[k] = std::current_exception();
      cancelled = true;
      return;
    } catch (...) {
      // A valid input never fails: the pair is checked at every frame by the distance of its
      // faces (inexact: its intervals begin and end at frames), and counted.
      p.kind = ClashKind::Sampled;
      p.reason = failureMessage(std::current_exception());
      p.result = ShapeTrackResult();
      p.sampledContact.assign(nt, 0);
      const ShapeSide &A = *parts_[p.a].side, &B = *parts_[p.b].side;
      const std::optional<Motion> ma = rigidMotionOf(*A.surface(0)), mb = rigidMotionOf(*B.surface(0));
      if (!ma || !mb) {
        // Only rigid parts can be placed at a frame here: a deforming one is left unchecked
        // (no intervals; its frames are unverified).
        p.reason += " (a deforming part: not checked per frame)";
      } else {
        const TopoDS_Shape fa = facesCompound(A), fb = facesCompound(B);
        for (size_t i = 0; i < nt && !cancelled; ++i) {
          try {
            p.sampledContact[i] = distance(moved(fa, ma->at(times[i])), moved(fb, mb->at(times[i]))) <= touch;
          } catch (const Standard_Failure&) {
            p.sampledContact[i] = 0;
          }
        }
      }
      for (size_t i = 0; i < nt; ++i) {
        if (!p.sampledContact[i] || (i && p.sampledContact[i - 1])) continue;
        size_t j = i;
        while (j + 1 < nt && p.sampledContact[j + 1]) ++j;
        ContactInterval c;
        c.begin = times[i];
        c.end = times[j];
        c.fromStart = i == 0 && times[0] == t0_;
        c.toEnd = j + 1 == nt && times[j] == t1_;
        p.sampledIntervals.push_back(c);
      }
    }
    finished += mine;
  };
  if (options_.parallel && tracked.size() > 1)
    tbb::parallel_for(size_t(0), tracked.size(), [&](size_t k) {
      if (!cancelled) trackPair(k);
    });
  else
    for (size_t k = 0; k < tracked.size() && !cancelled; ++k) trackPair(k);
  for (const std::exception_ptr& c : cancels)
    if (c) std::rethrow_exception(c);
  if (cancelled) throw Cancelled("ClashStudy.run: cancelled");
  st.trackSeconds = secondsSince(clock);

  out.verified.assign(nt, 1);
  for (const ClashPair& p : out.pairs) {
    if (p.kind == ClashKind::Sampled) {
      ++st.sampled;
      --st.tracked;
      st.fallbackReasons.push_back(partName(parts_[p.a], p.a) + " / " + partName(parts_[p.b], p.b) + ": " + p.reason);
      out.verified.assign(nt, 0);
      continue;
    }
    if (p.kind != ClashKind::Tracked) continue;
    st.faceFallbacks += p.result.stats.fallbacks;
    for (size_t i = 0; i < nt; ++i) out.verified[i] = out.verified[i] && p.result.frames[i].verified;
  }
  st.unverifiedFrames = static_cast<int>(std::count(out.verified.begin(), out.verified.end(), 0));
  if (progress && !progress(static_cast<int>(total), static_cast<int>(total), times.back()))
    throw Cancelled("ClashStudy.run: cancelled");
  return out;
}

ClashResult clashStudy(std::vector<ClashPart> parts, double t0, double t1, const std::vector<double>& times,
                       const ClashOptions& options, const ProgressCallback& progress) {
  return ClashStudy(std::move(parts), t0, t1, options).run(times, progress);
}

}  // namespace tracer
