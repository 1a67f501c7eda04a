// Whole shapes: a sphere of radius 0.5 moving straight at the box [0, 2]^3, checked against the
// exact answer made without the tracker: on each box face the sphere's section is a circle,
// clipped to the face's square into arcs (their end angles solved in closed form), and the arcs
// of all faces joined where their end points coincide into the exact wires. First contact is
// where the distance from the centre to the box is 0.5.
#include "tracer/track/shape_tracker.h"

#include <gtest/gtest.h>

#include <BRepPrimAPI_MakeBox.hxx>
#include <BRepPrimAPI_MakeSphere.hxx>

#include <algorithm>
#include <cmath>
#include <map>

#include "tracer/core/error.h"
#include "tracer/track/swept_box.h"

namespace tracer {
namespace {

constexpr double kR = 0.5, kTol = 1e-7;

struct SphereAtBox {
  Vec3 c0, v;  // centre c(t) = c0 + t v, t in [0, 1]
  Vec3 centre(double t) const { return c0 + t * v; }
};

std::shared_ptr<const ShapeSide> side(const TopoDS_Shape& shape, const Vec3* move) {
  std::vector<std::shared_ptr<const DeformingSurface>> s;
  for (const TopoDS_Face& f : ShapeSide::facesOf(shape))
    s.push_back(std::make_shared<DeformingSurface>(Surface::fromFace(f),
                                                   move ? makeTranslationField(*move) : makeStaticField()));
  return std::make_shared<ShapeSide>(shape, std::move(s));
}

std::shared_ptr<const ShapeSide> boxSide() { return side(BRepPrimAPI_MakeBox(2, 2, 2).Shape(), nullptr); }
std::shared_ptr<const ShapeSide> sphereSide(const SphereAtBox& sc) {
  return side(BRepPrimAPI_MakeSphere(gp_Pnt(sc.c0.x(), sc.c0.y(), sc.c0.z()), kR).Shape(), &sc.v);
}

// An exact arc on a box face: the plane x_k = value, angles [a0, a1] about the circle's centre
// in the plane's (i, j) coordinates; a full circle has a1 - a0 = 2 pi.
struct Arc {
  Vec3 centre, e1, e2;
  double radius = 0, a0 = 0, a1 = 0;
  bool full = false;
  Vec3 at(double a) const { return centre + radius * (std::cos(a) * e1 + std::sin(a) * e2); }
};

std::vector<Arc> exactArcs(const Vec3& c) {
  std::vector<Arc> out;
  for (int k = 0; k < 3; ++k)
    for (double value : {0.0, 2.0}) {
      const double h = c[k] - value;
      if (std::abs(h) >= kR) continue;
      const int i = (k + 1) % 3, j = (k + 2) % 3;
      Arc arc;
      arc.centre = c;
      arc.centre[k] = value;
      arc.e1 = Vec3::Unit(i);
      arc.e2 = Vec3::Unit(j);
      arc.radius = std::sqrt(kR * kR - h * h);
      std::vector<double> cuts;
      for (int d : {0, 1})
        for (double bound : {0.0, 2.0}) {
          const double q = (bound - arc.centre[d == 0 ? i : j]) / arc.radius;
          if (std::abs(q) >= 1) continue;
          const double base = d == 0 ? std::acos(q) : std::asin(q);
          for (double a : d == 0 ? std::vector<double>{base, -base} : std::vector<double>{base, M_PI - base})
            cuts.push_back(std::remainder(a, 2 * M_PI));
        }
      auto inside = [&](double a) {
        const Vec3 p = arc.at(a);
        return p[i] > 0 && p[i] < 2 && p[j] > 0 && p[j] < 2;
      };
      if (cuts.empty()) {
        if (inside(0)) {
          arc.a0 = 0, arc.a1 = 2 * M_PI, arc.full = true;
          out.push_back(arc);
        }
        continue;
      }
      std::sort(cuts.begin(), cuts.end());
      for (size_t m = 0; m < cuts.size(); ++m) {
        const double a0 = cuts[m], a1 = m + 1 < cuts.size() ? cuts[m + 1] : cuts[0] + 2 * M_PI;
        if (!inside(0.5 * (a0 + a1))) continue;
        Arc piece = arc;
        piece.a0 = a0, piece.a1 = a1;
        out.push_back(piece);
      }
    }
  return out;
}

// The exact wires: arcs joined where an end of one meets an end of another. (pieces, closed).
std::vector<std::pair<int, bool>> exactWires(const std::vector<Arc>& arcs) {
  const int n = static_cast<int>(arcs.size());
  auto endPoint = [&](int e) { return arcs[e / 2].at(e % 2 == 0 ? arcs[e / 2].a0 : arcs[e / 2].a1); };
  std::vector<int> partner(2 * n, -1);
  for (int x = 0; x < 2 * n; ++x)
    for (int y = x + 1; y < 2 * n; ++y)
      if (!arcs[x / 2].full && !arcs[y / 2].full && x / 2 != y / 2 && (endPoint(x) - endPoint(y)).norm() < 1e-9)
        partner[x] = y, partner[y] = x;
  std::vector<bool> used(n, false);
  std::vector<std::pair<int, bool>> out;
  for (int k = 0; k < n; ++k) {
    if (used[k]) continue;
    if (arcs[k].full) {
      used[k] = true;
      out.push_back({1, true});
      continue;
    }
    // Every exact arc ends on an edge, and every edge of the box is shared: the wires close.
    int count = 0, e = 2 * k;
    bool closed = false;
    while (true) {
      used[e / 2] = true;
      ++count;
      const int q = partner[e ^ 1];
      if (q < 0) break;
      if (q / 2 == k) {
        closed = true;
        break;
      }
      e = q;
    }
    out.push_back({count, closed});
  }
  std::sort(out.begin(), out.end());
  return out;
}

double boxDistance(const Vec3& p) {
  // Distance from p to the surface of [0, 2]^3.
  const Vec3 q = p.cwiseMax(Vec3::Zero()).cwiseMin(Vec3::Constant(2));
  if ((q - p).norm() > 0) return (q - p).norm();
  const double inner = std::min({p.x(), p.y(), p.z(), 2 - p.x(), 2 - p.y(), 2 - p.z()});
  return inner;
}

// The time a frame's curves show: a frame at an event's very time shows that pair's curves just
// after it (its sampleTime).
double shownTime(const std::vector<PairCurves>& curves, double time) {
  double at = time;
  for (const PairCurves& pc : curves)
    if (!pc.loops->empty() && pc.sampleTime != time) at = pc.sampleTime;
  return at;
}

// True if some pair has an event at the frame's very time t. There the exact curve touches an
// edge or runs through a corner, and how its arcs split into wires is a matter of convention:
// the frame is checked by its length (wiresLength against arcsLength) instead.
bool atEventTime(const ShapeTrackResult& res, double t) {
  for (const TrackResult& r : res.pairResults)
    for (const Event& e : r.events)
      if (std::abs(e.time - t) <= 1e-12) return true;
  return false;
}

double arcsLength(const std::vector<Arc>& arcs) {
  double L = 0;
  for (const Arc& a : arcs) L += a.radius * (a.full ? 2 * M_PI : std::abs(a.a1 - a.a0));
  return L;
}

double wiresLength(const ShapeFrame& f, const std::vector<PairCurves>& curves) {
  double L = 0;
  for (const Wire& w : f.wires)
    for (const WirePiece& p : w.pieces) {
      const Loop& l = (*curves[p.pair].loops)[p.loop];
      const size_t n = l.samples.size();
      for (size_t k = 0; k + 1 < n + (l.closed ? 1 : 0); ++k) L += (l.samples[(k + 1) % n].p - l.samples[k].p).norm();
    }
  return L;
}

// Runs the scenario and checks every frame against the exact wires.
void checkFrames(const SphereAtBox& sc, int frames, int* withTwoFaces = nullptr, int* withThreeFaces = nullptr) {
  ShapeTrackOptions o;
  o.track.tolerance = kTol;
  const ShapeTracker tracker(sphereSide(sc), boxSide(), 0, 1, o);
  const ShapeTrackResult res = tracker.run(tracker.evenTimes(frames));
  ASSERT_EQ(res.frames.size(), static_cast<size_t>(frames));
  for (size_t i = 0; i < res.frames.size(); ++i) {
    const ShapeFrame& f = res.frames[i];
    const std::vector<PairCurves> curves = res.curves(i);
    const double at = shownTime(curves, f.time);
    const Vec3 c = sc.centre(at);
    const std::vector<Arc> arcs = exactArcs(c);
    const std::vector<std::pair<int, bool>> want = exactWires(arcs);
    std::vector<std::pair<int, bool>> got;
    for (const Wire& w : f.wires) {
      got.push_back({static_cast<int>(w.pieces.size()), w.closed});
      std::vector<int> faces;
      for (const WirePiece& p : w.pieces) faces.push_back(curves[p.pair].faceB);
      std::sort(faces.begin(), faces.end());
      const int distinct = static_cast<int>(std::unique(faces.begin(), faces.end()) - faces.begin());
      if (withTwoFaces && distinct == 2) ++*withTwoFaces;
      if (withThreeFaces && distinct == 3) ++*withThreeFaces;
      for (const WirePiece& p : w.pieces)
        for (const Sample& q : (*curves[p.pair].loops)[p.loop].samples) {
          EXPECT_NEAR((q.p - sc.centre(curves[p.pair].sampleTime)).norm(), kR, kTol) << "t=" << f.time;
          EXPECT_LE(boxDistance(q.p), kTol) << "t=" << f.time;
        }
      // Each piece's ends are the exact arcs' ends (where the circles cross the box's edges).
      for (const WirePiece& p : w.pieces) {
        const Loop& l = (*curves[p.pair].loops)[p.loop];
        if (l.closed) continue;
        const std::vector<Arc> own = exactArcs(sc.centre(curves[p.pair].sampleTime));
        for (const Sample* q : {&l.samples.front(), &l.samples.back()}) {
          double best = 1e300;
          for (const Arc& a : own)
            if (!a.full) best = std::min({best, (a.at(a.a0) - q->p).norm(), (a.at(a.a1) - q->p).norm()});
          EXPECT_LE(best, 10 * kTol) << "t=" << f.time;
        }
      }
    }
    std::sort(got.begin(), got.end());
    if (atEventTime(res, f.time))
      EXPECT_NEAR(wiresLength(f, curves), arcsLength(arcs), 2e-3 * arcsLength(arcs)) << "t=" << f.time;
    else
      EXPECT_EQ(got, want) << "t=" << f.time;
    EXPECT_TRUE(f.verified) << "t=" << f.time;
  }
}

TEST(ShapeTracker, SweptBoxesCullPairsThatNeverMeet) {
  // The sphere moves along x at y = z = 1 from x = 3 to 1: it can meet the faces x = 2, y = 0,
  // y = 2... no: its swept box is [0.5, 3.5] x [0.5, 1.5]^2, which meets x = 2 only, and the
  // faces y, z = 0, 2 never (0.5 from them) and x = 0 never.
  const SphereAtBox sc{{3, 1, 1}, {-2, 0, 0}};
  ShapeTrackOptions o;
  const ShapeTracker tracker(sphereSide(sc), boxSide(), 0, 1, o);
  ASSERT_EQ(tracker.pairs().size(), 1u);
  EXPECT_EQ(tracker.pairs()[0].faceB, 1);  // Part.makeBox's faces: x = 0, x = 2, y = 0, ...
  // Tracked only while the swept boxes meet: the sphere's x extent [cx - 0.5, cx + 0.5] reaches
  // x = 2 for cx in [1.5, 2.5], t in [0.25, 0.75], rounded out to the slabs.
  EXPECT_LE(tracker.pairs()[0].t0, 0.25);
  EXPECT_GE(tracker.pairs()[0].t0, 0.25 - 2.0 / o.cullSlabs);
  EXPECT_GE(tracker.pairs()[0].t1, 0.75);
  EXPECT_LE(tracker.pairs()[0].t1, 0.75 + 2.0 / o.cullSlabs);
}

TEST(ShapeTracker, SphereThroughBoxFaceIsOneClosedWire) {
  checkFrames({{3, 1, 1}, {-2, 0, 0}}, 41);
}

TEST(ShapeTracker, SphereThroughBoxEdgeGivesWiresAcrossTwoFaces) {
  int two = 0;
  checkFrames({{3, 0.2, 1}, {-2, 0, 0}}, 101, &two);
  EXPECT_GT(two, 10);
}

TEST(ShapeTracker, SphereThroughBoxCornerGivesWiresAcrossThreeFaces) {
  int two = 0, three = 0;
  checkFrames({{3, 0.2, 0.3}, {-2, 0, 0}}, 101, &two, &three);
  EXPECT_GT(three, 10);
}

// First contact: where |c(t) - nearest box point| = 0.5.
void checkFirstContact(const SphereAtBox& sc, double exact, const Vec3& point) {
  ShapeTrackOptions o;
  o.track.tolerance = kTol;
  const ShapeTracker tracker(sphereSide(sc), boxSide(), 0, 1, o);
  const ShapeTrackResult res = tracker.run(tracker.evenTimes(11));
  ASSERT_TRUE(res.contact.contact);
  EXPECT_NEAR(res.contact.firstContact, exact, 1e-9);
  EXPECT_LE((res.contact.firstPoint - point).norm(), 1e-6);
  ASSERT_FALSE(res.contact.events.empty());
  EXPECT_EQ(res.contact.events.front().kind, "contact_begin");
  EXPECT_TRUE(res.contact.events.front().exact);
  ASSERT_FALSE(res.contact.intervals.empty());
  EXPECT_NEAR(res.contact.intervals.front().begin, exact, 1e-9);
}

TEST(ShapeTracker, FirstContactOnAFaceIsExact) {
  checkFirstContact({{3, 1, 1}, {-2, 0, 0}}, 0.25, {2, 1, 1});
}

TEST(ShapeTracker, FirstContactOnAnEdgeIsExact) {
  // |c - (2, 0, 1)|^2 = (cx - 2)^2 + 0.01 = 0.25.
  checkFirstContact({{3, -0.1, 1}, {-2, 0, 0}}, (1 - std::sqrt(0.24)) / 2, {2, 0, 1});
}

TEST(ShapeTracker, FirstContactAtACornerIsExact) {
  // |c - (2, 0, 0)|^2 = (cx - 2)^2 + 0.02 = 0.25.
  checkFirstContact({{3, -0.1, -0.1}, {-2, 0, 0}}, (1 - std::sqrt(0.23)) / 2, {2, 0, 0});
}

TEST(ShapeTracker, ContactIntervalsOfASpherePassingThroughAWall) {
  // A thin wall [0, 0.2] x [0, 2] x [0, 2] crossed by the sphere moving along -x: the surfaces
  // meet from first contact (cx = 0.7) until the sphere leaves (cx = -0.5).
  const TopoDS_Shape wall = BRepPrimAPI_MakeBox(0.2, 2, 2).Shape();
  const SphereAtBox sc{{1.5, 1, 1}, {-2.5, 0, 0}};  // cx = 1.5 - 2.5 t
  ShapeTrackOptions o;
  const ShapeTracker tracker(sphereSide(sc), side(wall, nullptr), 0, 1, o);
  const ShapeTrackResult res = tracker.run(tracker.evenTimes(21));
  ASSERT_EQ(res.contact.intervals.size(), 1u);
  EXPECT_NEAR(res.contact.intervals[0].begin, 0.8 / 2.5, 1e-9);
  EXPECT_NEAR(res.contact.intervals[0].end, 2.0 / 2.5, 1e-9);
  ASSERT_EQ(res.contact.events.size(), 2u);
  EXPECT_EQ(res.contact.events[1].kind, "contact_end");
}

TEST(ShapeTracker, BadInputIsRefused) {
  const SphereAtBox sc{{3, 1, 1}, {-2, 0, 0}};
  EXPECT_THROW(ShapeTracker(sphereSide(sc), boxSide(), 0, 0), InvalidInput);
  EXPECT_THROW(ShapeTracker(nullptr, boxSide(), 0, 1), InvalidInput);
  const TopoDS_Shape box = BRepPrimAPI_MakeBox(2, 2, 2).Shape();
  EXPECT_THROW(ShapeSide(box, {}), InvalidInput);
  const ShapeTracker tracker(sphereSide(sc), boxSide(), 0, 1);
  EXPECT_THROW(tracker.run({0.5, 0.2}), InvalidInput);
  EXPECT_THROW(tracker.run({1.5}), InvalidInput);
}

}  // namespace
}  // namespace tracer

namespace tracer {
namespace {

// The box moves and the sphere stands still: the box's faces parallel to the motion slide in
// themselves (only their edges move). Relative to the box the scene is the moving-sphere one, so
// the exact wires are those of the sphere at c0 - t v seen from the box, shifted by t v.
TEST(ShapeTracker, SlidingFacesOfAMovingBoxAreTracked) {
  const Vec3 v(2, 0, 0), c(3, 0.2, 0.3);
  std::vector<std::shared_ptr<const DeformingSurface>> faces;
  const TopoDS_Shape box = BRepPrimAPI_MakeBox(2, 2, 2).Shape();
  for (const TopoDS_Face& f : ShapeSide::facesOf(box))
    faces.push_back(std::make_shared<DeformingSurface>(Surface::fromFace(f), makeTranslationField(v), nullptr, false));
  const auto boxSide = std::make_shared<ShapeSide>(box, std::move(faces));
  const SphereAtBox still{c, Vec3::Zero()};
  const auto sphere = side(BRepPrimAPI_MakeSphere(gp_Pnt(c.x(), c.y(), c.z()), kR).Shape(), nullptr);
  ShapeTrackOptions o;
  o.track.tolerance = kTol;
  const ShapeTracker tracker(sphere, boxSide, 0, 1, o);
  const ShapeTrackResult res = tracker.run(tracker.evenTimes(51));
  const SphereAtBox relative{c, -v};  // the sphere as the box sees it
  int three = 0;
  for (size_t i = 0; i < res.frames.size(); ++i) {
    const ShapeFrame& f = res.frames[i];
    const std::vector<PairCurves> curves = res.curves(i);
    const double at = shownTime(curves, f.time);
    std::vector<std::pair<int, bool>> got;
    for (const Wire& w : f.wires) {
      got.push_back({static_cast<int>(w.pieces.size()), w.closed});
      three += w.pieces.size() == 3;
      for (const WirePiece& p : w.pieces)
        for (const Sample& q : (*curves[p.pair].loops)[p.loop].samples) {
          const double ts = curves[p.pair].sampleTime;
          EXPECT_NEAR((q.p - c).norm(), kR, kTol) << "t=" << f.time;
          EXPECT_LE(boxDistance(q.p - ts * v), kTol) << "t=" << f.time;
        }
    }
    std::sort(got.begin(), got.end());
    const std::vector<Arc> arcs = exactArcs(relative.centre(at));
    if (atEventTime(res, f.time))
      EXPECT_NEAR(wiresLength(f, curves), arcsLength(arcs), 2e-3 * arcsLength(arcs)) << "t=" << f.time;
    else
      EXPECT_EQ(got, exactWires(arcs)) << "t=" << f.time;
    EXPECT_TRUE(f.verified) << "t=" << f.time;
  }
  EXPECT_GT(three, 5);
  ASSERT_TRUE(res.contact.contact);
  EXPECT_NEAR(res.contact.firstContact, 0.25, 1e-9);
}

}  // namespace
}  // namespace tracer
