// A dynamic window approach (DWA) controller for driving outside the rows,
// as the paper's navigation stack does on the headland (Fox, Burgard and
// Thrun, 1997): each step, the velocities the robot can reach within one
// control period (the dynamic window of its acceleration limits, inside its
// speed limits) are sampled; each is rolled out as a constant (v, omega) arc
// over `horizon_s`; arcs that hit an obstacle, or could not stop before one,
// are inadmissible; the rest are scored by heading to the goal, clearance
// and speed, and the best is commanded. No admissible velocity: stop.
//
// A command (v, omega) is rolled out as the arc (v, yaw_response * omega):
// the yaw rate the robot really reaches.
//
// Obstacles are circles in the plane (plant cores and canopies from the
// field's map, points from the depth image near row ends), in the same frame
// as the robot's pose. Pure functions of their inputs: no state, no clock.
#pragma once

#include <optional>
#include <vector>

#include "lavender/config/visit.h"
#include "lavender/geometry/polyline.h"
#include "lavender/geometry/pose.h"

namespace lavender::control {

struct DwaParams {
  double v_max = 0.5;             // m/s, forward only
  double omega_max = 1.0;         // rad/s either way
  double accel_max = 1.0;         // m/s^2: the window's half-width in v is accel_max * period_s
  double yaw_accel_max = 2.0;     // rad/s^2
  double period_s = 1.0 / 15;     // one control step (the camera's rate)
  double horizon_s = 2.0;         // each arc is rolled out this long
  double rollout_dt_s = 0.1;      // and checked every this often
  int v_samples = 7;              // samples across the window in v
  int omega_samples = 15;         // and in omega
  double yaw_response = 1.0;      // the yaw rate the robot reaches per commanded yaw rate, for the rollouts (a skid-steer slips: about 0.5)
  double robot_radius_m = 0.5;    // the footprint: circles of this radius (the Husky: 0.99 x 0.67 m, half-diagonal 0.6)
  std::vector<double> footprint_offsets_m{0.0};  // their centres, this far ahead of the base along its heading
  double min_clearance_m = 0.05;  // arcs nearer than this are inadmissible: covers the path between checks
  double clearance_cap_m = 1.0;   // clearance beyond this scores no better
  double heading_weight = 1.0;    // cost of the angle between the arc's end heading and the goal's bearing (rad)
  double goal_heading_weight = 0; // cost of the angle between the arc's end heading and the goal's own yaw (rad): for a goal on a path, its direction there
  double distance_weight = 1.0;   // cost of the arc end's distance to the goal (m)
  double path_weight = 0;         // cost of the arc end's distance from the path (m), when a path is given
  double clearance_weight = 0.3;  // reward of the arc's least clearance (m, capped)
  double speed_weight = 0.2;      // reward of speed (m/s)

  template <class V>
  void visit(V& v) {
    v("v_max", v_max, config::positive());
    v("omega_max", omega_max, config::positive());
    v("accel_max", accel_max, config::positive());
    v("yaw_accel_max", yaw_accel_max, config::positive());
    v("period_s", period_s, config::positive());
    v("horizon_s", horizon_s, config::positive());
    v("rollout_dt_s", rollout_dt_s, config::positive());
    v("v_samples", v_samples, config::int_at_least(2));
    v("omega_samples", omega_samples, config::int_at_least(3));
    v("yaw_response", yaw_response, config::in_range(0.05, 1.0));
    v("robot_radius_m", robot_radius_m, config::positive());
    // At least one circle, or nothing is checked; each costs a clearance query per rollout point.
    v("footprint_offsets_m", footprint_offsets_m, config::size_in_range(1, 16));
    v("min_clearance_m", min_clearance_m, config::non_negative());
    v("clearance_cap_m", clearance_cap_m, config::positive());
    v("heading_weight", heading_weight, config::non_negative());
    v("goal_heading_weight", goal_heading_weight, config::non_negative());
    v("distance_weight", distance_weight, config::non_negative());
    v("path_weight", path_weight, config::non_negative());
    v("clearance_weight", clearance_weight, config::non_negative());
    v("speed_weight", speed_weight, config::non_negative());
  }
};

struct Obstacle {
  double x = 0, y = 0;
  double radius_m = 0;
};

struct DwaCommand {
  double v = 0;       // m/s
  double omega = 0;   // rad/s, positive turns left
  double clearance_m = 0;  // the chosen arc's least distance from the footprint to an obstacle, at most clearance_cap_m
};

// The best admissible (v, omega) from the current velocities towards the
// goal's position (and its yaw, with goal_heading_weight), or nullopt when no velocity in the window is admissible
// (the caller stops). `v_now`, `omega_now`: the robot's measured velocities.
// `path`: the path the goal lies on, for path_weight (may be null).
std::optional<DwaCommand> dwa_step(const geometry::Pose2& pose, double v_now, double omega_now,
                                   const geometry::Pose2& goal, const std::vector<Obstacle>& obstacles,
                                   const DwaParams& params, const geometry::Polyline2* path = nullptr);

}  // namespace lavender::control
