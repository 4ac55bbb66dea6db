#include "lavender/physics/skid_steer.h"

#include <gtest/gtest.h>

namespace lavender::physics {
namespace {

TEST(SkidSteer, RateLimitClampsSpeedAndAcceleration) {
  const RobotParams robot;  // 1 m/s, 2 rad/s, 3 m/s², 6 rad/s²
  const double dt = 1.0 / 240;
  DriveCommand c = rate_limit({}, {5.0, -9.0}, robot, dt);
  EXPECT_DOUBLE_EQ(c.v_mps, 3.0 * dt);
  EXPECT_DOUBLE_EQ(c.omega_radps, -6.0 * dt);
  for (int i = 0; i < 240; ++i) c = rate_limit(c, {5.0, -9.0}, robot, dt);
  EXPECT_DOUBLE_EQ(c.v_mps, 1.0);
  EXPECT_DOUBLE_EQ(c.omega_radps, -2.0);
}

TEST(SkidSteer, WheelSpeedsOfAnIdealDifferentialDrive) {
  const WheelSpeeds w = wheel_speeds({0.5, 1.0}, 0.571, 1.0);
  EXPECT_DOUBLE_EQ(w.left_mps, 0.5 - 0.2855);
  EXPECT_DOUBLE_EQ(w.right_mps, 0.5 + 0.2855);
  const WheelSpeeds wide = wheel_speeds({0.0, 1.0}, 0.571, 2.0);
  EXPECT_DOUBLE_EQ(wide.right_mps, 0.571);
}

}  // namespace
}  // namespace lavender::physics
