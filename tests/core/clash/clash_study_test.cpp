// The clash study: spheres of radius 0.5 moving straight through a static box [0, 2]^3 and past
// each other, checked against the exact times (a sphere meets a box face while its centre is
// within 0.5 of it outside the box, or within 0.5 of it inside; two spheres meet while their
// centres are less than 1 apart); the culling of pairs that never come near (and its box tests,
// not N^2 per slab); the permanent contacts of parts moved together and of a pin in its hole.
#include "tracer/clash/clash_study.h"

#include <gtest/gtest.h>

#include <BRepAlgoAPI_Cut.hxx>
#include <BRepPrimAPI_MakeBox.hxx>
#include <BRepPrimAPI_MakeCylinder.hxx>
#include <BRepPrimAPI_MakeSphere.hxx>
#include <gp_Ax2.hxx>

#include <cmath>
#include <ostream>

#include "tracer/core/error.h"

namespace tracer {
namespace {

constexpr double kR = 0.5, kTol = 1e-7;

std::shared_ptr<const ShapeSide> side(const TopoDS_Shape& shape, OffsetFieldPtr field, RigidMotionPtr motion = {}) {
  std::vector<std::shared_ptr<const DeformingSurface>> s;
  for (const TopoDS_Face& f : ShapeSide::facesOf(shape))
    s.push_back(std::make_shared<DeformingSurface>(Surface::fromFace(f), field, motion, false));
  return std::make_shared<ShapeSide>(shape, std::move(s));
}

ClashPart sphere(const Vec3& c0, const Vec3& v, const std::string& name) {
  return {side(BRepPrimAPI_MakeSphere(gp_Pnt(c0.x(), c0.y(), c0.z()), kR).Shape(), makeTranslationField(v)), name};
}

ClashPart box() { return {side(BRepPrimAPI_MakeBox(2, 2, 2).Shape(), makeStaticField()), "box"}; }

// n frames evenly over [0, 1].
std::vector<double> evenTimes(int n) {
  std::vector<double> out;
  for (int i = 0; i < n; ++i) out.push_back(i == n - 1 ? 1.0 : double(i) / (n - 1));
  return out;
}

// The times in [0, 1] where |d0 + t dv| = dist (sorted).
std::vector<double> roots(const Vec3& d0, const Vec3& dv, double dist) {
  const double a = dv.squaredNorm(), b = 2 * d0.dot(dv), c = d0.squaredNorm() - dist * dist;
  const double disc = b * b - 4 * a * c;
  if (disc <= 0) return {};
  const double s = std::sqrt(disc);
  std::vector<double> out;
  for (double t : {(-b - s) / (2 * a), (-b + s) / (2 * a)})
    if (t > 0 && t < 1) out.push_back(t);
  return out;
}

// A sphere whose centre moves along x at height (y, z) = (1, 1) through the box, and another
// crossing its path.
struct SpheresCase {
  const char* name;
  Vec3 c0, v;     // the sphere through the box
  Vec3 d0, dv;    // a second sphere, never near the box
};

void PrintTo(const SpheresCase& c, std::ostream* os) { *os << c.name; }

class SpheresAndBox : public ::testing::TestWithParam<SpheresCase> {};

TEST_P(SpheresAndBox, IntervalsAreTheExactTimes) {
  const SpheresCase& c = GetParam();
  std::vector<ClashPart> parts = {box(), sphere(c.c0, c.v, "through"), sphere(c.d0, c.dv, "crossing"),
                                  sphere(Vec3(-5, -5, -5), Vec3(0, -1, 0), "far")};
  ClashOptions o;
  o.track.track.tolerance = kTol;
  ClashStudy study(parts, 0, 1, o);
  const ClashResult res = study.run(evenTimes(41));
  // Box / through: the centre's x crosses -0.5, 0.5, 1.5, 2.5 (entering, inside, leaving).
  std::vector<double> exact;
  for (double x : {-0.5, 0.5, 1.5, 2.5}) exact.push_back((x - c.c0.x()) / c.v.x());
  const std::vector<double> spheres = roots(c.c0 - c.d0, c.v - c.dv, 2 * kR);
  ASSERT_EQ(spheres.size(), 2u);
  int seen = 0;
  for (const ClashPair& p : res.pairs) {
    ASSERT_EQ(p.kind, ClashKind::Tracked) << p.a << "-" << p.b << " " << p.reason;
    const auto& iv = p.result.contact.intervals;
    if (p.a == 0 && p.b == 1) {
      ASSERT_EQ(iv.size(), 2u);
      EXPECT_NEAR(iv[0].begin, exact[0], 1e-9);
      EXPECT_NEAR(iv[0].end, exact[1], 1e-9);
      EXPECT_NEAR(iv[1].begin, exact[2], 1e-9);
      EXPECT_NEAR(iv[1].end, exact[3], 1e-9);
      ++seen;
    } else if (p.a == 1 && p.b == 2) {
      ASSERT_EQ(iv.size(), 1u);
      EXPECT_NEAR(iv[0].begin, spheres[0], 1e-9);
      EXPECT_NEAR(iv[0].end, spheres[1], 1e-9);
      ++seen;
    } else {
      EXPECT_TRUE(p.result.contact.intervals.empty()) << p.a << "-" << p.b;
    }
  }
  EXPECT_EQ(seen, 2);
  // The far sphere's three pairs are culled, and so is box / crossing.
  EXPECT_EQ(res.stats.pairs, 6);
  EXPECT_GE(res.stats.culled, 4);
  EXPECT_EQ(res.stats.permanent, 0);
  EXPECT_EQ(res.stats.sampled, 0);
}

INSTANTIATE_TEST_SUITE_P(Clash, SpheresAndBox,
                         ::testing::Values(SpheresCase{"head_on", Vec3(-1, 1, 1), Vec3(6, 0, 0), Vec3(3.5, 1, 1.3),
                                                       Vec3(0.2, 0, 0)},
                                           SpheresCase{"crossing", Vec3(-1, 1, 1), Vec3(6, 0, 0),
                                                       Vec3(3.2, -1.5, 0.8), Vec3(0, 4, 0)}),
                         [](const ::testing::TestParamInfo<SpheresCase>& i) { return std::string(i.param.name); });

TEST(ClashStudy, FarPartsCostBoxTestsNotNSquared) {
  // 60 spheres in a row, 3 apart, each moving 1 along y: no pair ever meets.
  std::vector<ClashPart> parts;
  for (int i = 0; i < 60; ++i) parts.push_back(sphere(Vec3(3.0 * i, 0, 0), Vec3(0, 1, 0), "s" + std::to_string(i)));
  ClashOptions o;
  o.slabs = 8;
  ClashStudy study(parts, 0, 1, o);
  EXPECT_EQ(study.stats().pairs, 60 * 59 / 2);
  EXPECT_EQ(study.stats().near, 0);
  EXPECT_EQ(study.stats().culled, study.stats().pairs);
  // Each query descends a balanced tree of ~60 leaves: far below the 60 x 59 tests per slab.
  EXPECT_LT(study.stats().boxTests, 8L * 60 * 59 / 4);
  const ClashResult res = study.run(evenTimes(5));
  EXPECT_TRUE(res.pairs.empty());
}

TEST(ClashStudy, SameMotionIsPermanentOrCulled) {
  // Two boxes face to face, moved by the same rotation: in contact for all time; a third box
  // moved with them but apart: culled.
  const RigidMotionPtr turn = makeRotationMotion(Vec3(0, 0, 0), Vec3(0, 0, 1), M_PI / 2, 0, 1);
  auto boxAt = [&](double x, const std::string& name) {
    return ClashPart{side(BRepPrimAPI_MakeBox(gp_Pnt(x, 0, 0), 1, 1, 1).Shape(), makeStaticField(), turn), name};
  };
  ClashStudy study({boxAt(2, "a"), boxAt(3, "b"), boxAt(5, "c")}, 0, 1);
  ASSERT_EQ(study.pairs().size(), 1u);
  EXPECT_EQ(study.pairs()[0].kind, ClashKind::Permanent);
  EXPECT_EQ(study.pairs()[0].reason, "same motion");
  EXPECT_NEAR(study.pairs()[0].point.x(), 3, 1e-9);
  EXPECT_EQ(study.stats().permanent, 1);
  EXPECT_EQ(study.stats().culled, 2);
}

TEST(ClashStudy, PinTurningInItsHoleIsPermanent) {
  // A plate with a hole of radius 0.3 about the z axis, static; a pin of the same radius turning
  // in it by a quarter turn.
  const TopoDS_Shape plate = BRepAlgoAPI_Cut(BRepPrimAPI_MakeBox(gp_Pnt(-1, -1, 0), 2, 2, 0.5).Shape(),
                                             BRepPrimAPI_MakeCylinder(gp_Ax2(gp_Pnt(0, 0, -1), gp::DZ()), 0.3, 3).Shape())
                                 .Shape();
  const TopoDS_Shape pin = BRepPrimAPI_MakeCylinder(gp_Ax2(gp_Pnt(0, 0, -0.5), gp::DZ()), 0.3, 1.5).Shape();
  const RigidMotionPtr turn = makeRotationMotion(Vec3(0, 0, 0), Vec3(0, 0, 1), M_PI / 2, 0, 1);
  ClashStudy study({{side(plate, makeStaticField()), "plate"}, {side(pin, makeStaticField(), turn), "pin"}}, 0, 1);
  ASSERT_EQ(study.pairs().size(), 1u);
  EXPECT_EQ(study.pairs()[0].kind, ClashKind::Permanent);
  EXPECT_NE(study.pairs()[0].reason.find("coincident cylinders"), std::string::npos) << study.pairs()[0].reason;
  const ClashResult res = study.run(evenTimes(3));
  EXPECT_EQ(res.stats.tracked, 0);
}

TEST(ClashStudy, PinWithClearanceIsProvenApart) {
  // The same plate, a hole of radius 0.36; the pin of radius 0.3 turns about an axis 0.02 off
  // its own: its axis stays within 0.04 of the hole's, so the gap is at least 0.02 and they
  // never touch. The boxes always meet; the separation certificates prove the pair apart and
  // it is culled without tracking.
  const TopoDS_Shape plate = BRepAlgoAPI_Cut(BRepPrimAPI_MakeBox(gp_Pnt(-1, -1, 0), 2, 2, 0.5).Shape(),
                                             BRepPrimAPI_MakeCylinder(gp_Ax2(gp_Pnt(0, 0, -1), gp::DZ()), 0.36, 3).Shape())
                                 .Shape();
  const TopoDS_Shape pin = BRepPrimAPI_MakeCylinder(gp_Ax2(gp_Pnt(0, 0, -0.5), gp::DZ()), 0.3, 1.5).Shape();
  const RigidMotionPtr wobble = makeRotationMotion(Vec3(0.02, 0, 0), Vec3(0, 0, 1), 2 * M_PI, 0, 1);
  ClashStudy study({{side(plate, makeStaticField()), "plate"}, {side(pin, makeStaticField(), wobble), "pin"}}, 0, 1);
  EXPECT_EQ(study.stats().near, 1);
  EXPECT_EQ(study.stats().proven, 1);
  EXPECT_GT(study.stats().distanceChecks, 0);
  EXPECT_TRUE(study.pairs().empty());
  // Pushed 0.05 further off its axis, the pin does meet the hole: not proven, tracked.
  const RigidMotionPtr far = makeRotationMotion(Vec3(0.045, 0, 0), Vec3(0, 0, 1), 2 * M_PI, 0, 1);
  ClashStudy meets({{side(plate, makeStaticField()), "plate"}, {side(pin, makeStaticField(), far), "pin"}}, 0, 1);
  EXPECT_EQ(meets.stats().proven, 0);
  EXPECT_EQ(meets.stats().tracked, 1);
}

TEST(ClashStudy, RejectsBadInput) {
  EXPECT_THROW(ClashStudy({box()}, 0, 1), InvalidInput);
  EXPECT_THROW(ClashStudy({box(), box()}, 1, 0), InvalidInput);
  EXPECT_THROW(ClashStudy({box(), ClashPart{}}, 0, 1), InvalidInput);
  ClashStudy s({box(), sphere(Vec3(-1, 1, 1), Vec3(4, 0, 0), "s")}, 0, 1);
  EXPECT_THROW(s.run({0.5, 0.2}), InvalidInput);
  EXPECT_THROW(s.run({1.5}), InvalidInput);
}

}  // namespace
}  // namespace tracer
