// Polyline2 by hand, on an L: (0, 0) -> (3, 0) -> (3, 4), length 3 + 4 = 7.
// Along the first leg travel is +x (left = +y); along the second +y (left = -x).
#include "lavender/geometry/polyline.h"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

namespace lavender::geometry {
namespace {

Polyline2 ell() { return Polyline2({{0, 0}, {3, 0}, {3, 4}}); }

void expect_point(const Eigen::Vector2d& got, double x, double y) {
  EXPECT_DOUBLE_EQ(got.x(), x);
  EXPECT_DOUBLE_EQ(got.y(), y);
}

TEST(Polyline, LengthIsTheSumOfTheSegments) {
  EXPECT_DOUBLE_EQ(ell().length(), 7.0);
  EXPECT_DOUBLE_EQ(Polyline2({{0, 0}, {3, 4}}).length(), 5.0);
  EXPECT_EQ(Polyline2().length(), 0.0);
}

TEST(Polyline, RejectsTooFewOrRepeatedPoints) {
  EXPECT_THROW(Polyline2({{1, 1}}), std::invalid_argument);
  EXPECT_THROW(Polyline2({{0, 0}, {1, 0}, {1, 0}}), std::invalid_argument);
}

TEST(Polyline, PointAtArcLength) {
  const Polyline2 p = ell();
  expect_point(p.point_at(0), 0, 0);
  expect_point(p.point_at(1.5), 1.5, 0);
  expect_point(p.point_at(3), 3, 0);  // the corner
  expect_point(p.point_at(5), 3, 2);
  expect_point(p.point_at(7), 3, 4);
}

TEST(Polyline, PointAtIsClampedToTheEnds) {
  const Polyline2 p = ell();
  expect_point(p.point_at(-1), 0, 0);
  expect_point(p.point_at(10), 3, 4);
}

TEST(Polyline, TangentAtArcLength) {
  const Polyline2 p = ell();
  expect_point(p.tangent_at(0), 1, 0);
  expect_point(p.tangent_at(1), 1, 0);
  expect_point(p.tangent_at(3), 0, 1);  // at a corner: the segment that starts there
  expect_point(p.tangent_at(5), 0, 1);
  expect_point(p.tangent_at(7), 0, 1);  // at the end: the last segment
  expect_point(p.tangent_at(-2), 1, 0);
  expect_point(p.tangent_at(9), 0, 1);
}

TEST(Polyline, ProjectionOnTheFirstLegLeftIsPositive) {
  const Projection q = ell().project({1, 1});  // 1 m from leg 1, 2 m from leg 2
  EXPECT_DOUBLE_EQ(q.s, 1.0);
  EXPECT_DOUBLE_EQ(q.lateral, 1.0);
  expect_point(q.tangent, 1, 0);
  const Projection below = ell().project({2, -0.5});
  EXPECT_DOUBLE_EQ(below.s, 2.0);
  EXPECT_DOUBLE_EQ(below.lateral, -0.5);
}

TEST(Polyline, ProjectionOnTheSecondLegRightIsNegative) {
  // (4, 2): 1 m from leg 2 at (3, 2), sqrt(5) m from leg 1's end (3, 0).
  // Travelling +y, +x is on the right.
  const Projection q = ell().project({4, 2});
  EXPECT_DOUBLE_EQ(q.s, 5.0);
  EXPECT_DOUBLE_EQ(q.lateral, -1.0);
  expect_point(q.tangent, 0, 1);
}

TEST(Polyline, ProjectionBeforeTheStartExtendsTheFirstSegment) {
  const Projection q = ell().project({-2, 0.5});
  EXPECT_DOUBLE_EQ(q.s, -2.0);
  EXPECT_DOUBLE_EQ(q.lateral, 0.5);
}

TEST(Polyline, ProjectionPastTheEndExtendsTheLastSegment) {
  const Projection q = ell().project({2.5, 6});
  EXPECT_DOUBLE_EQ(q.s, 9.0);       // 3 + 6
  EXPECT_DOUBLE_EQ(q.lateral, 0.5);  // x = 2.5 is left of travel along +y
}

TEST(Polyline, OffsetOfAStraightLineIsParallel) {
  const Polyline2 left = Polyline2({{0, 0}, {4, 0}}).offset(1.0);
  ASSERT_EQ(left.points().size(), 2u);
  expect_point(left.points()[0], 0, 1);
  expect_point(left.points()[1], 4, 1);
  const Polyline2 right = Polyline2({{0, 0}, {4, 0}}).offset(-0.5);
  expect_point(right.points()[1], 4, -0.5);
}

TEST(Polyline, OffsetMovesACornerAlongTheMeanNormal) {
  // At (3, 0) the two directions (1, 0) and (0, 1) average to (1, 1) / sqrt 2;
  // its left normal is (-1, 1) / sqrt 2. The ends follow their own segment.
  const Polyline2 o = ell().offset(1.0);
  ASSERT_EQ(o.points().size(), 3u);
  expect_point(o.points()[0], 0, 1);
  const double h = 1.0 / std::sqrt(2.0);
  EXPECT_NEAR(o.points()[1].x(), 3 - h, 1e-15);
  EXPECT_NEAR(o.points()[1].y(), h, 1e-15);
  expect_point(o.points()[2], 2, 4);
}

}  // namespace
}  // namespace lavender::geometry
