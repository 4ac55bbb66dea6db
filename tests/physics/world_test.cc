#include "lavender/physics/world.h"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include <gtest/gtest.h>

#include "hand_field.h"

namespace lavender::physics {
namespace {

const RobotModel& husky() {
  static const RobotModel model = load_urdf(LAVENDER_SOURCE_DIR "/assets/husky/husky.urdf");
  return model;
}

// Flat heightfield (the terrain kind runs use) around the origin.
field::Field flat_field() {
  field::Field f;
  f.name = "flat";
  f.terrain = testing::hand_terrain(-5, -10, 30, 20, 0.1);
  return f;
}

void settle(PhysicsWorld& w, int ticks = 120) {
  w.set_command({});
  for (int i = 0; i < ticks; ++i) w.step();
}

TEST(PhysicsWorld, RestsOnTheTerrain) {
  const field::Field f = flat_field();
  PhysicsWorld w(f, husky(), {}, {});
  settle(w);
  // The base (on the ground under the robot) sinks less than 1 mm.
  EXPECT_NEAR(w.robot_state().world_from_base.translation().z(), 0.0, 1e-3);
  EXPECT_LT(w.robot_state().velocity_in_base.norm(), 1e-3);
  EXPECT_TRUE(w.robot_state().finite);
}

TEST(PhysicsWorld, DrivesStraightTenMetres) {
  const field::Field f = flat_field();
  PhysicsWorld w(f, husky(), {}, {});
  settle(w);
  w.set_command({1.0, 0.0});
  double max_offset = 0;
  int ticks = 0;
  while (w.robot_state().pose.x < 10.0 && ticks < 240 * 20) {
    w.step();
    ++ticks;
    max_offset = std::max(max_offset, std::abs(w.robot_state().pose.y));
  }
  std::printf("10 m straight: %d ticks, final y %.4f m, max |y| %.4f m, yaw %.5f rad, v %.4f m/s\n", ticks,
              w.robot_state().pose.y, max_offset, w.robot_state().pose.yaw, w.robot_state().velocity_in_base.x());
  EXPECT_GE(w.robot_state().pose.x, 10.0);
  EXPECT_LT(max_offset, 0.05);
  // 10 m at 1 m/s after a 1/3 s ramp: 10.17 s; a few ticks of motor lag.
  EXPECT_NEAR(ticks / 240.0, 10.0 + 1.0 / 6.0, 0.1);
  EXPECT_NEAR(w.robot_state().velocity_in_base.x(), 1.0, 0.02);
}

TEST(PhysicsWorld, WheelsMeasureTheirSurfaceSpeed) {
  const field::Field f = flat_field();
  PhysicsWorld w(f, husky(), {}, {});
  settle(w);
  EXPECT_NEAR(w.robot_state().wheels_measured.left_mps, 0.0, 1e-3);
  w.set_command({0.5, 0.0});
  for (int i = 0; i < 240; ++i) w.step();
  EXPECT_NEAR(w.robot_state().wheels_measured.left_mps, 0.5, 0.01);
  EXPECT_NEAR(w.robot_state().wheels_measured.right_mps, 0.5, 0.01);
  // Turning left: the right wheels faster, by the commanded difference
  // (the wheels follow their motors; the skid shows in the body, not here).
  w.set_command({0.5, 1.0});
  for (int i = 0; i < 240; ++i) w.step();
  const WheelSpeeds wheels = w.robot_state().wheels_measured;
  EXPECT_NEAR(wheels.right_mps - wheels.left_mps, 1.0 * husky().track_m, 0.02);
  EXPECT_NEAR(0.5 * (wheels.left_mps + wheels.right_mps), 0.5, 0.02);
}

TEST(PhysicsWorld, StopsWithinTheDecelerationDistance) {
  const field::Field f = flat_field();
  PhysicsWorld w(f, husky(), {}, {});
  settle(w);
  w.set_command({1.0, 0.0});
  for (int i = 0; i < 240 * 2; ++i) w.step();
  const double v0 = w.robot_state().velocity_in_base.x();
  const double x0 = w.robot_state().pose.x;
  w.set_command({});
  for (int i = 0; i < 240 * 2; ++i) w.step();
  const double distance = w.robot_state().pose.x - x0;
  const double limit = v0 * v0 / (2 * RobotParams{}.max_accel_mps2);  // 1/6 m from 1 m/s at 3 m/s²
  std::printf("stop from %.4f m/s: %.4f m (limit %.4f m)\n", v0, distance, limit);
  EXPECT_LT(std::abs(w.robot_state().velocity_in_base.x()), 1e-3);
  // 1 cm for the tick of lag between the command and the wheels.
  EXPECT_LE(distance, limit + 0.01);
  EXPECT_GE(distance, limit - 0.01);  // and not abruptly either
}

double measured_yaw_ratio(const DriveCommand& command, const RobotParams& robot = {}) {
  const field::Field f = flat_field();
  PhysicsWorld w(f, husky(), {}, robot);
  settle(w);
  w.set_command(command);
  for (int i = 0; i < 240; ++i) w.step();  // past the acceleration ramp
  const double yaw0 = w.robot_state().pose.yaw;
  double unwrapped = 0, previous = yaw0;
  for (int i = 0; i < 240; ++i) {
    w.step();
    unwrapped += geometry::wrap_angle(w.robot_state().pose.yaw - previous);
    previous = w.robot_state().pose.yaw;
  }
  return unwrapped / command.omega_radps;  // over 1 s
}

TEST(PhysicsWorld, SkidSteerAchievesAboutHalfTheCommandedYawRate) {
  // Uniform friction, point contacts: b² / (a² + b²) = 0.2855² / (0.256² +
  // 0.2855²) = 0.554 for the Husky's half wheelbase a and half track b. The
  // band allows for Bullet's friction pyramid and the wheels' inertia.
  const double in_place = measured_yaw_ratio({0.0, 1.0});
  const double moving = measured_yaw_ratio({0.5, 0.5});
  std::printf("yaw-rate ratio: in place %.4f, at 0.5 m/s %.4f\n", in_place, moving);
  EXPECT_GT(in_place, 0.45);
  EXPECT_LT(in_place, 0.65);
  EXPECT_GT(moving, 0.45);
  EXPECT_LT(moving, 0.70);
}

TEST(PhysicsWorld, WheelSeparationMultiplierCompensatesTheSkid) {
  // Clearpath's controller widens the track by 1.875 to offset the skid.
  RobotParams compensated;
  compensated.wheel_separation_multiplier = 1.875;
  const double ratio = measured_yaw_ratio({0.0, 1.0}, compensated);
  std::printf("yaw-rate ratio with multiplier 1.875: %.4f\n", ratio);
  EXPECT_GT(ratio, 0.85);
  EXPECT_LT(ratio, 1.15);
}

TEST(PhysicsWorld, CoreContactIsACollisionCanopyContactIsABrush) {
  field::Field f = flat_field();
  f.plants.push_back(testing::hand_plant(1.5, 0.6));   // canopy reaches the robot's side, core does not
  f.plants.push_back(testing::hand_plant(3.0, 0.0));   // dead ahead
  field::Instance weed = testing::hand_plant(1.0, -0.45);  // a soft weed brushed on the right
  weed.kind = field::InstanceKind::kWeed;
  weed.canopy_radius_m = 0.15;
  weed.core_radius_m = 0.02;
  f.weeds.push_back(weed);
  PhysicsWorld w(f, husky(), {}, {});
  settle(w);
  EXPECT_EQ(w.total_brushes(), 0);
  w.set_command({0.5, 0.0});
  int first_collision_tick = -1;
  for (int i = 0; i < 240 * 8 && first_collision_tick < 0; ++i) {
    w.step();
    if (!w.events().collisions.empty()) first_collision_tick = i;
  }
  ASSERT_GE(first_collision_tick, 0) << "never touched the core ahead";
  ASSERT_EQ(w.events().collisions.size(), 1u);
  EXPECT_EQ(w.events().collisions[0].kind, field::InstanceKind::kLavender);
  EXPECT_EQ(w.events().collisions[0].index, 1);
  // The chassis front (x = 0.495 from the base) meets the core (r = 0.08) at 3 m.
  EXPECT_NEAR(w.robot_state().pose.x, 3.0 - 0.08 - 0.495, 0.02);
  EXPECT_EQ(w.total_brushes(), 3);  // the weed, the side plant, and the canopy of the plant ahead
}

TEST(PhysicsWorld, BlockingWeedIsACollision) {
  field::Field f = flat_field();
  field::Instance weed = testing::hand_plant(2.0, 0.0);
  weed.kind = field::InstanceKind::kWeed;
  weed.blocking = true;
  f.weeds.push_back(weed);
  PhysicsWorld w(f, husky(), {}, {});
  settle(w);
  w.set_command({0.5, 0.0});
  bool hit = false;
  for (int i = 0; i < 240 * 6 && !hit; ++i) {
    w.step();
    hit = !w.events().collisions.empty();
  }
  ASSERT_TRUE(hit);
  EXPECT_EQ(w.events().collisions[0].kind, field::InstanceKind::kWeed);
}

TEST(PhysicsWorld, SameCommandsGiveBitIdenticalTrajectories) {
  const field::Field f = testing::hand_rows(3, 10, 1.6, 0.4, 0.03);
  auto run = [&](std::vector<RobotState>& out) {
    PhysicsWorld w(f, husky(), {}, {});
    w.set_robot_pose({0.0, 0.8, 0.05});
    for (int i = 0; i < 240 * 6; ++i) {
      // Varying commands, as a controller would give.
      w.set_command({0.8 + 0.2 * std::sin(i * 0.01), 0.6 * std::sin(i * 0.005)});
      w.step();
      out.push_back(w.robot_state());
    }
  };
  std::vector<RobotState> a, b;
  run(a);
  run(b);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].world_from_base.matrix(), b[i].world_from_base.matrix()) << "tick " << i;
    ASSERT_EQ(a[i].velocity_in_base, b[i].velocity_in_base) << "tick " << i;
    ASSERT_EQ(a[i].angular_velocity_in_base, b[i].angular_velocity_in_base) << "tick " << i;
  }
}

TEST(PhysicsWorld, CameraLinkFollowsTheBase) {
  const field::Field f = flat_field();
  PhysicsWorld w(f, husky(), {}, {});
  w.set_robot_pose({2.0, 1.0, 1.5707963});
  settle(w, 10);
  const int camera = husky().find_link("camera_link");
  ASSERT_GE(camera, 0);
  const Eigen::Vector3d p = w.world_from_link(camera).translation();
  // 0.40 m ahead of the base (now along +y), 0.55 m above the ground.
  EXPECT_NEAR(p.x(), 2.0, 0.01);
  EXPECT_NEAR(p.y(), 1.0 + 0.40, 0.01);
  EXPECT_NEAR(p.z(), 0.55, 0.01);
}

TEST(PhysicsWorld, RealHuskyUrdfLoadsAndDrives) {
  const std::filesystem::path file = LAVENDER_TESTDATA_DIR "/husky-bullet3/husky.urdf";
  if (!std::filesystem::exists(file)) GTEST_SKIP() << "no " << file << " (shared test data absent)";
  const RobotModel real = load_urdf(file);
  ASSERT_EQ(real.wheels.size(), 4u);
  EXPECT_NEAR(real.track_m, 0.5708, 1e-9);
  EXPECT_NEAR(real.wheelbase_m, 0.512, 1e-9);
  const field::Field f = flat_field();
  PhysicsWorld w(f, real, {}, {});
  settle(w);
  w.set_command({1.0, 0.0});
  for (int i = 0; i < 240 * 3; ++i) w.step();
  std::printf("bullet3 Husky, 3 s at 1 m/s: x %.3f y %.4f\n", w.robot_state().pose.x, w.robot_state().pose.y);
  EXPECT_NEAR(w.robot_state().pose.x, 3.0 - 1.0 / 6.0, 0.1);
  EXPECT_LT(std::abs(w.robot_state().pose.y), 0.05);
}

}  // namespace
}  // namespace lavender::physics
