// The dynamic window approach (dwa.h) on hand-made maps, driving an ideal
// unicycle with its commands: it reaches a goal, keeps clear of obstacles,
// stays inside its limits, and stops when no velocity is admissible.
#include "lavender/control/dwa.h"

#include <cmath>

#include <gtest/gtest.h>

namespace lavender::control {
namespace {

struct Drive {
  geometry::Pose2 pose;
  double v = 0, omega = 0;
  double least_clearance = std::numeric_limits<double>::infinity();
  int steps = 0;
  bool stopped = false;  // no admissible velocity
};

// Commands applied exactly for one period each, until within 0.15 m of the goal.
Drive drive_to(const geometry::Pose2& start, const geometry::Pose2& goal, const std::vector<Obstacle>& map,
               const DwaParams& p, int max_steps = 600) {
  Drive d{start};
  for (; d.steps < max_steps && std::hypot(goal.x - d.pose.x, goal.y - d.pose.y) > 0.15; ++d.steps) {
    const auto cmd = dwa_step(d.pose, d.v, d.omega, goal, map, p);
    if (!cmd) {
      d.stopped = true;
      break;
    }
    EXPECT_LE(cmd->v, p.v_max + 1e-12);
    EXPECT_GE(cmd->v, 0.0);
    EXPECT_LE(std::abs(cmd->omega), p.omega_max + 1e-12);
    EXPECT_LE(std::abs(cmd->v - d.v), p.accel_max * p.period_s + 1e-9) << "step " << d.steps;
    EXPECT_LE(std::abs(cmd->omega - d.omega), p.yaw_accel_max * p.period_s + 1e-9) << "step " << d.steps;
    d.v = cmd->v;
    d.omega = cmd->omega;
    const int sub = 10;
    for (int k = 0; k < sub; ++k) {
      const double dt = p.period_s / sub;
      d.pose.x += d.v * dt * std::cos(d.pose.yaw);
      d.pose.y += d.v * dt * std::sin(d.pose.yaw);
      d.pose.yaw = geometry::wrap_angle(d.pose.yaw + d.omega * dt);
      for (const Obstacle& o : map) {
        d.least_clearance =
            std::min(d.least_clearance, std::hypot(o.x - d.pose.x, o.y - d.pose.y) - o.radius_m - p.robot_radius_m);
      }
    }
  }
  return d;
}

TEST(Dwa, ReachesAGoalInFreeSpace) {
  const DwaParams p;
  const Drive d = drive_to({0, 0, 0}, {4, 2, 0}, {}, p);
  EXPECT_FALSE(d.stopped);
  EXPECT_LT(d.steps, 600);
  EXPECT_LT(std::hypot(4 - d.pose.x, 2 - d.pose.y), 0.15);
}

TEST(Dwa, ReachesAGoalBehindItsStartHeading) {
  // A headland turn's shape: the goal lies behind and to the left.
  const DwaParams p;
  const Drive d = drive_to({0, 0, 0}, {-1, 1.5, 0}, {}, p);
  EXPECT_FALSE(d.stopped);
  EXPECT_LT(std::hypot(-1 - d.pose.x, 1.5 - d.pose.y), 0.15);
}

TEST(Dwa, GoesRoundARowEndByItsWaypointsKeepingClear) {
  // A row of plant cores (0.3 m) across the straight line to the goal; the
  // path planner's waypoint past the row's end leads round it (the window
  // alone, like every local planner, can sit in front of a wall).
  std::vector<Obstacle> row;
  for (double y = -3; y <= 1.0; y += 0.45) row.push_back({2.0, y, 0.3});
  const DwaParams p;
  const Drive first = drive_to({0, 0, 0}, {2.0, 2.3, 0}, row, p);
  ASSERT_FALSE(first.stopped);
  Drive second = drive_to(first.pose, {4, 0, 0}, row, p);
  EXPECT_FALSE(second.stopped);
  EXPECT_LT(std::hypot(4 - second.pose.x, 0 - second.pose.y), 0.15);
  EXPECT_GT(std::min(first.least_clearance, second.least_clearance), 0.0);
}

TEST(Dwa, StopsWhenNoVelocityIsAdmissible) {
  // Boxed in: obstacles all round, nearer than the footprint.
  std::vector<Obstacle> box;
  for (int k = 0; k < 12; ++k) box.push_back({0.55 * std::cos(k * M_PI / 6), 0.55 * std::sin(k * M_PI / 6), 0.1});
  EXPECT_FALSE(dwa_step({0, 0, 0}, 0, 0, {5, 0, 0}, box, DwaParams{}));
}

TEST(Dwa, AWallAheadAtSpeedLeavesOnlyTurnsOrNothing) {
  // Driving at 0.5 m/s 0.7 m short of a wall across the path: no arc that
  // keeps going straight is admissible; whatever is chosen turns away.
  std::vector<Obstacle> wall;
  for (double y = -5; y <= 5; y += 0.2) wall.push_back({1.2, y, 0.15});
  const auto cmd = dwa_step({0, 0, 0}, 0.5, 0, {5, 0, 0}, wall, DwaParams{});
  if (cmd) {
    EXPECT_GT(std::abs(cmd->omega) + (0.5 - cmd->v), 0.1);
  }
}

TEST(Dwa, AGoalsYawAndAPathTurnTheChoiceTowardsThem) {
  // A goal straight ahead: the default score goes straight; scored by the
  // goal's own yaw (pointing left) alone, it turns left as hard as the
  // window allows (2 rad/s^2 over a period: 0.133 rad/s).
  DwaParams p;
  const geometry::Pose2 start{0, 0, 0}, goal{1.0, 0, 1.2};
  const auto plain = dwa_step(start, 0.3, 0, goal, {}, p);
  p.heading_weight = p.distance_weight = 0;
  p.goal_heading_weight = 2.0;
  const auto aligned = dwa_step(start, 0.3, 0, goal, {}, p);
  ASSERT_TRUE(plain && aligned);
  EXPECT_NEAR(plain->omega, 0.0, 1e-9);
  EXPECT_NEAR(aligned->omega, p.yaw_accel_max * p.period_s, 1e-9);
  // A path 0.3 m to the left of a goal straight ahead: with path_weight
  // the arc bends towards the path.
  DwaParams q;
  q.path_weight = 5.0;
  const geometry::Polyline2 path({{0, 0.3}, {3, 0.3}});
  const auto on_path = dwa_step(start, 0.3, 0, {1.5, 0, 0}, {}, q, &path);
  const auto no_path = dwa_step(start, 0.3, 0, {1.5, 0, 0}, {}, q);
  ASSERT_TRUE(on_path && no_path);
  EXPECT_NEAR(no_path->omega, 0.0, 1e-9);
  EXPECT_GT(on_path->omega, 0.05);
}

TEST(Dwa, ALongFootprintSeesWhatItsCentreCircleMisses) {
  // An obstacle 0.45 m ahead, 0.3 m aside: clear of one 0.3 m circle at the
  // base, touched by the front circle of a footprint 0.3 m longer.
  DwaParams p;
  p.robot_radius_m = 0.3;
  const std::vector<Obstacle> map{{0.45, 0.3, 0.05}};
  EXPECT_TRUE(dwa_step({0, 0, 0}, 0, 0, {3, 0, 0}, map, p).has_value());
  p.footprint_offsets_m = {-0.3, 0, 0.3};
  EXPECT_FALSE(dwa_step({0, 0, 0}, 0, 0, {3, 0, 0}, map, p).has_value());
}

TEST(Dwa, RolloutsTurnAtTheYawResponse) {
  // A wall 0.8 m to the left of a robot moving forward: turning left at full
  // response reaches it within the horizon; at a response of 0.2 the same
  // commanded turns stay clear, so a sharper left turn becomes admissible
  // and the robot is allowed nearer the goal on the left.
  DwaParams p;
  p.horizon_s = 3.0;
  std::vector<Obstacle> wall;
  for (double x = -1; x <= 3; x += 0.1) wall.push_back({x, 1.3, 0.0});
  const geometry::Pose2 goal{1.0, 1.0, 0};
  const auto full = dwa_step({0, 0, 0}, 0.4, 0.8, goal, wall, p);
  p.yaw_response = 0.2;
  const auto slipping = dwa_step({0, 0, 0}, 0.4, 0.8, goal, wall, p);
  ASSERT_TRUE(full && slipping);
  EXPECT_GT(slipping->omega, full->omega);
}

}  // namespace
}  // namespace lavender::control
