// Skid-steer drive kinematics: a (v, omega) command, limited in magnitude and
// rate, becomes left and right wheel surface speeds. Pure functions, so the
// limits can be tested without a simulator. The slip that makes a skid-steer
// turn less than commanded is not modelled here: it comes out of the
// wheel-ground friction in PhysicsWorld.
#pragma once

#include "lavender/physics/params.h"

namespace lavender::physics {

struct DriveCommand {
  double v_mps = 0;       // forward
  double omega_radps = 0; // counter-clockwise
};

// Clamps the target to the speed limits, then moves `current` towards it by
// at most one step of the acceleration limits.
DriveCommand rate_limit(const DriveCommand& current, const DriveCommand& target,
                        const RobotParams& robot, double dt_s);

struct WheelSpeeds {
  double left_mps = 0;   // surface speed of the left wheels
  double right_mps = 0;
};

// Ideal differential-drive conversion over an effective track
// (track_m * wheel_separation_multiplier).
WheelSpeeds wheel_speeds(const DriveCommand& command, double track_m,
                         double wheel_separation_multiplier);

}  // namespace lavender::physics
