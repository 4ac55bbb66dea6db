// Wheel odometry (odometry.h): the integration on its own, then on the real
// physics, where it drifts as a skid-steer's does.
#include "lavender/sim/odometry.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

namespace lavender::sim {
namespace {

TEST(WheelOdometry, EqualWheelsDriveStraight) {
  WheelOdometry odom(0.5);
  for (int k = 0; k < 240; ++k) odom.update({0.5, 0.5}, 1.0 / 240);
  EXPECT_NEAR(odom.state().pose.x, 0.5, 1e-12);
  EXPECT_NEAR(odom.state().pose.y, 0.0, 1e-12);
  EXPECT_NEAR(odom.state().distance_m, 0.5, 1e-12);
  EXPECT_DOUBLE_EQ(odom.state().v_mps, 0.5);
  EXPECT_DOUBLE_EQ(odom.state().omega_radps, 0.0);
}

TEST(WheelOdometry, OppositeWheelsTurnInPlace) {
  WheelOdometry odom(0.5);
  // (r - l) / track = 1 rad/s for pi/2 s: a quarter turn left, no travel.
  const int steps = 1000;
  for (int k = 0; k < steps; ++k) odom.update({-0.25, 0.25}, std::numbers::pi / 2 / steps);
  EXPECT_NEAR(odom.state().pose.yaw, std::numbers::pi / 2, 1e-12);
  EXPECT_NEAR(std::hypot(odom.state().pose.x, odom.state().pose.y), 0.0, 1e-12);
  EXPECT_NEAR(odom.state().distance_m, 0.0, 1e-12);
}

TEST(WheelOdometry, AnArcEndsOnTheCircle) {
  // v = 0.5, omega = 0.5: a circle of radius 1 m; a half turn ends at (0, 2).
  WheelOdometry odom(0.5);
  const int steps = 2400;
  const double dt = std::numbers::pi / 0.5 / steps;
  for (int k = 0; k < steps; ++k) odom.update({0.375, 0.625}, dt);
  EXPECT_NEAR(odom.state().pose.x, 0.0, 1e-6);
  EXPECT_NEAR(odom.state().pose.y, 2.0, 1e-6);
  EXPECT_NEAR(std::abs(odom.state().pose.yaw), std::numbers::pi, 1e-9);
  EXPECT_NEAR(odom.state().distance_m, std::numbers::pi, 1e-9);
}

}  // namespace
}  // namespace lavender::sim
