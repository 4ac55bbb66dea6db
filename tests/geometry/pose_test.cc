// wrap_angle: the half-open interval (-pi, pi], at and around its edges.
#include "lavender/geometry/pose.h"

#include <numbers>

#include <gtest/gtest.h>

namespace lavender::geometry {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(WrapAngle, InsideTheIntervalUnchanged) {
  EXPECT_EQ(wrap_angle(0.0), 0.0);
  EXPECT_EQ(wrap_angle(1.0), 1.0);
  EXPECT_EQ(wrap_angle(-kPi / 2), -kPi / 2);
}

TEST(WrapAngle, PiIsInMinusPiIsNot) {
  EXPECT_EQ(wrap_angle(kPi), kPi);
  EXPECT_EQ(wrap_angle(-kPi), kPi);  // -pi + 2 pi is exact in double
}

TEST(WrapAngle, WholeTurnsAreRemoved) {
  // fmod by 2 pi is exact, but 2 pi itself is pi rounded twice: 1e-15.
  EXPECT_NEAR(wrap_angle(2 * kPi), 0.0, 1e-15);
  EXPECT_NEAR(wrap_angle(3 * kPi / 2), -kPi / 2, 1e-15);
  EXPECT_NEAR(wrap_angle(-3 * kPi / 2), kPi / 2, 1e-15);
  EXPECT_NEAR(wrap_angle(7.0), 7.0 - 2 * kPi, 1e-15);            // 0.7168
  EXPECT_NEAR(wrap_angle(-7.0), -7.0 + 2 * kPi, 1e-15);          // -0.7168
  EXPECT_NEAR(wrap_angle(1.0 + 10 * 2 * kPi), 1.0, 1e-13);       // ten turns: error grows with the argument
}

TEST(WrapAngle, ResultAlwaysInTheInterval) {
  for (double a = -20.0; a <= 20.0; a += 0.001) {
    const double w = wrap_angle(a);
    ASSERT_GT(w, -kPi) << a;
    ASSERT_LE(w, kPi) << a;
  }
}

}  // namespace
}  // namespace lavender::geometry
