// Cutting the pairs' curves at triple points: a triple point put into the nearest curve of each
// pair (inserted into a segment, or replacing a sample it coincides with), and the pieces
// between the vertices; checked against the answers worked out by hand.
#include "tracer/triple/triple_cut.h"

#include <gtest/gtest.h>

#include <cmath>

namespace tracer {
namespace {

// The unit circle in z = 0 as n samples, (u, v) = (angle, 0) on the first face, (0, angle) on the second.
PairPolyline circle(int pair, int n, double z = 0) {
  PairPolyline c;
  c.pair = pair;
  for (int k = 0; k < n; ++k) {
    const double a = 2 * M_PI * k / n;
    c.points.emplace_back(std::cos(a), std::sin(a), z);
    c.uvFirst.emplace_back(a, 0);
    c.uvSecond.emplace_back(0, a);
  }
  return c;
}

TEST(TripleCut, PointsGoIntoTheNearestCurveOfEachPair) {
  // Pair A-B: two circles (z = 0 and z = 1); pair A-C: one circle. The triple point at angle
  // 0.1 on the z = 0 circle goes into its first segment (index 1), and into the A-C circle too;
  // a second one exactly on sample 4 replaces it.
  std::vector<PairPolyline> curves = {circle(0, 8, 1), circle(0, 8), circle(1, 8)};
  const double a = 0.1;
  TripleMark p;
  p.point = Vec3(std::cos(a), std::sin(a), 0);
  p.uv[0] = Vec2(1, 2), p.uv[1] = Vec2(3, 4), p.uv[2] = Vec2(5, 6);
  p.id = 7;
  TripleMark q;
  q.point = curves[1].points[4];
  q.id = 9;
  const auto v = attachTriplePoints(curves, {p, q});
  ASSERT_EQ(v.size(), 3u);
  EXPECT_TRUE(v[0].empty());  // the z = 1 circle is 1 away: past a quarter of its segment
  ASSERT_EQ(v[1].size(), 2u);
  EXPECT_EQ(v[1][0].sample, 1);
  EXPECT_EQ(v[1][0].id, 7);
  EXPECT_EQ(v[1][1].sample, 5);  // sample 4 moved up by the insertion before it
  EXPECT_EQ(v[1][1].id, 9);
  EXPECT_EQ(curves[1].points.size(), 9u);
  EXPECT_EQ((curves[1].points[1] - p.point).norm(), 0);
  EXPECT_EQ(curves[1].uvFirst[1], Vec2(1, 2));   // A-B: A's and B's (u, v)
  EXPECT_EQ(curves[1].uvSecond[1], Vec2(3, 4));
  ASSERT_EQ(v[2].size(), 2u);
  EXPECT_EQ(curves[2].uvFirst[1], Vec2(1, 2));   // A-C: A's and C's
  EXPECT_EQ(curves[2].uvSecond[1], Vec2(5, 6));
  // The closed curve's pieces run from vertex to vertex, the last round its end.
  const auto pieces = piecesBetween(9, true, v[1]);
  ASSERT_EQ(pieces.size(), 2u);
  EXPECT_EQ(pieces[0], std::make_pair(1, 5));
  EXPECT_EQ(pieces[1], std::make_pair(5, 1));
  // An open curve's pieces also from its start and to its end.
  const auto open = piecesBetween(9, false, v[1]);
  ASSERT_EQ(open.size(), 3u);
  EXPECT_EQ(open[0], std::make_pair(0, 1));
  EXPECT_EQ(open[2], std::make_pair(5, 8));
  EXPECT_EQ(piecesBetween(9, true, {}).size(), 1u);
}

}  // namespace
}  // namespace tracer
