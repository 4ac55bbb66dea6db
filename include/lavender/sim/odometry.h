// Wheel odometry, as the Husky's drive controller computes it: the measured
// surface speeds of the left and right wheels (physics::RobotState's
// wheels_measured, slip included) integrated over the effective track
// (track * wheel_separation_multiplier) from the start pose, which is the
// odom frame's origin. It drifts as a real robot's does: the skid of a
// turn and the slip on rough ground go into it unseen.
//
// Threading: a plain value; one per run.
#pragma once

#include "lavender/geometry/pose.h"
#include "lavender/physics/skid_steer.h"

namespace lavender::sim {

struct Odometry {
  geometry::Pose2 pose;     // base in the odom frame
  double v_mps = 0;         // forward speed from the wheels
  double omega_radps = 0;   // yaw rate from the wheels
  double distance_m = 0;    // path length travelled (|v| integrated)
};

class WheelOdometry {
 public:
  WheelOdometry() = default;
  // `effective_track_m`: track * wheel_separation_multiplier, > 0.
  explicit WheelOdometry(double effective_track_m) : track_m_(effective_track_m) {}

  // One step of dt_s with the wheel speeds measured at its end (second-order
  // Runge-Kutta, as ROS's diff_drive_controller integrates).
  void update(const physics::WheelSpeeds& wheels, double dt_s);

  const Odometry& state() const { return state_; }

 private:
  double track_m_ = 1.0;
  Odometry state_;
};

}  // namespace lavender::sim
