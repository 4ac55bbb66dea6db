// The headland driver's parts: the hand-over rule at its edges, obstacles
// from the map and from a depth image, and a turn driven on an ideal
// unicycle whose yaw rate is half its command (a skid-steer's slip).
#include "lavender/mission/headland.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "lavender/field/generator.h"

namespace lavender::mission {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180;

TEST(Handover, AlignedOnlyInsideAllThreeTolerances) {
  HeadlandParams p;  // window 0.4 m, lateral 0.08 m, heading 4 deg
  const geometry::Pose2 h{10, 2, kPi};  // heading -x: "along" grows towards smaller x
  const double in = 0.999, out = 1.001;
  EXPECT_EQ(handover_check(h, {10, 2, kPi}, p), Handover::kAligned);
  // Lateral: +-0.08 m from the axis.
  EXPECT_EQ(handover_check(h, {10, 2 + in * 0.08, kPi}, p), Handover::kAligned);
  EXPECT_EQ(handover_check(h, {10, 2 - out * 0.08, kPi}, p), Handover::kNotYet);
  // Heading: +-4 degrees.
  EXPECT_EQ(handover_check(h, {10, 2, kPi - in * 4 * kDeg}, p), Handover::kAligned);
  EXPECT_EQ(handover_check(h, {10, 2, -kPi + out * 4 * kDeg}, p), Handover::kNotYet);
  // Along: 0.4 m either side; before the window it is not yet, past it missed.
  EXPECT_EQ(handover_check(h, {10 + in * 0.4, 2, kPi}, p), Handover::kAligned);
  EXPECT_EQ(handover_check(h, {10 + out * 0.4, 2, kPi}, p), Handover::kNotYet);
  EXPECT_EQ(handover_check(h, {10 - in * 0.4, 2, kPi}, p), Handover::kAligned);
  EXPECT_EQ(handover_check(h, {10 - out * 0.4, 2, kPi}, p), Handover::kMissed);
  EXPECT_EQ(handover_check(h, {10 - out * 0.4, 2.3, kPi}, p), Handover::kMissed);
}

field::Field small_field() {
  field::WorldSpec spec;
  spec.rows.count = 3;
  spec.rows.length_m = 8;
  spec.rows.pitch_m = 1.5;
  spec.rows.headland_m = 5;
  field::Field f = field::generate_layout(spec);
  // Plants every 0.4 m on both rows of corridor 0 and 1, canopy 0.3 m.
  for (int r = 0; r < 3; ++r) {
    for (double x = 0.2; x < 8; x += 0.4) {
      field::Instance i;
      i.position = {x, r * 1.5, 0};
      i.canopy_radius_m = 0.3;
      i.core_radius_m = 0.05;
      i.row = r;
      f.plants.push_back(i);
    }
  }
  return f;
}

TEST(MapObstacles, CanopiesNearThePathAndTheBorder) {
  const field::Field f = small_field();
  const Route route = plan_route(f, CoverageParams{}, "test");
  const Turn& turn = route.turns[0];
  double min_x = 1e9;
  for (const auto& q : turn.path.points()) min_x = std::min(min_x, q.x());
  // The path goes a little way into corridor 1; within 2 m of its box lie
  // the row ends and the headland's far border (13 m).
  const auto obstacles = map_obstacles(f, turn, 2.0);
  int plants = 0, border = 0;
  for (const auto& o : obstacles) {
    if (o.radius_m == 0.3) {
      ++plants;
      EXPECT_GE(o.x, min_x - 2.0);  // only the row ends near the turn
    } else {
      EXPECT_EQ(o.radius_m, 0.0);
      ++border;
    }
  }
  EXPECT_GT(plants, 0);
  EXPECT_GT(border, 0);  // the headland's far edge is within reach of the turn
}

TEST(DepthObstacles, PointsAboveTheGroundOnlyOneACell) {
  field::Field f = small_field();
  f.terrain.height_m.assign(static_cast<std::size_t>(f.terrain.nx) * f.terrain.ny, 0.0f);
  f.terrain.colour.assign(f.terrain.height_m.size(), Eigen::Vector3f::Zero());
  // A camera 1 m up looking straight ahead (x forward, y left, z up).
  control::CameraGeometry cam{.fx = 100, .fy = 100, .cx = 50, .cy = 50};
  cam.base_from_camera.translation() = Eigen::Vector3d(0, 0, 1.0);
  cv::Mat depth(100, 100, CV_32F, cv::Scalar(0));
  // Rows above the centre (z > 1 m) at 2 m: obstacles; a row well below (the ground at 2 m would be z = 0).
  for (int j = 0; j < 100; ++j) depth.at<float>(40, j) = 2.0f;  // z = 1 + 0.095 * 2
  for (int j = 0; j < 100; ++j) depth.at<float>(99, j) = 2.0f;  // z = 1 - 0.495 * 2 = 0.01: ground
  HeadlandParams p;
  p.depth_stride_px = 1;
  Eigen::Isometry3d world_from_base = Eigen::Isometry3d::Identity();
  world_from_base.translation() = Eigen::Vector3d(1, 1, 0);
  const auto seen = depth_obstacles(depth, cam, world_from_base, f.terrain, p);
  ASSERT_FALSE(seen.empty());
  for (const auto& o : seen) {
    EXPECT_NEAR(o.x, 3.05, 1e-9);  // 2 m ahead of x = 1, at its cell's centre
    EXPECT_LT(std::abs(o.y - 1), 1.05);
  }
  EXPECT_LE(seen.size(), 21u);  // 2 m of width in 0.1 m cells
  p.depth_range_m = 1.5;
  EXPECT_TRUE(depth_obstacles(depth, cam, world_from_base, f.terrain, p).empty());
}

TEST(HeadlandDriver, DrivesAUTurnToTheHandOverWithSlippingYaw) {
  const field::Field f = small_field();
  CoverageParams params;
  const Route route = plan_route(f, params, "test");
  const Turn& turn = route.turns[0];
  control::DwaParams dwa = params.headland.dwa;
  dwa.period_s = 1.0 / 15;
  HeadlandDriver driver(turn, map_obstacles(f, turn, 3.0), params.headland, dwa);
  geometry::Pose2 pose{8.9, 0.75, 0};  // exit_m past corridor 0's end
  double v = 0.3, omega = 0;
  const double slip = 0.5;  // the yaw rate reached per commanded
  Handover state = Handover::kNotYet;
  int steps = 0;
  for (; steps < 15 * 60 && state == Handover::kNotYet; ++steps) {
    const HeadlandCommand c = driver.drive(pose, v, omega, {});
    ASSERT_TRUE(c.admissible) << "step " << steps;
    EXPECT_LE(c.v, dwa.v_max + 1e-12);
    EXPECT_LE(std::abs(c.omega), dwa.omega_max + 1e-12);
    v = c.v, omega = c.omega;
    driver.observe(omega, slip * omega);
    for (int k = 0; k < 10; ++k) {  // the unicycle, integrated finer than a frame
      pose.yaw += slip * omega * dwa.period_s / 10;
      pose.x += v * std::cos(pose.yaw) * dwa.period_s / 10;
      pose.y += v * std::sin(pose.yaw) * dwa.period_s / 10;
    }
    pose.yaw = geometry::wrap_angle(pose.yaw);
    // Never nearer a canopy than the footprint allows.
    for (const auto& o : map_obstacles(f, turn, 3.0)) {
      for (double off : dwa.footprint_offsets_m) {
        const double d = std::hypot(o.x - (pose.x + off * std::cos(pose.yaw)), o.y - (pose.y + off * std::sin(pose.yaw)));
        EXPECT_GT(d - o.radius_m - dwa.robot_radius_m, 0.0) << "step " << steps;
      }
    }
    state = handover_check(turn.handover, pose, params.headland);
  }
  EXPECT_EQ(state, Handover::kAligned) << "after " << steps << " frames at " << pose.x << ", " << pose.y;
  EXPECT_NEAR(driver.yaw_response(), slip, 0.05);  // the estimate found the slip
}

}  // namespace
}  // namespace lavender::mission
