#include "lavender/physics/skid_steer.h"

#include <algorithm>

namespace lavender::physics {

namespace {

double approach(double current, double target, double max_step) {
  return current + std::clamp(target - current, -max_step, max_step);
}

}  // namespace

DriveCommand rate_limit(const DriveCommand& current, const DriveCommand& target,
                        const RobotParams& robot, double dt_s) {
  const double v = std::clamp(target.v_mps, -robot.max_speed_mps, robot.max_speed_mps);
  const double w = std::clamp(target.omega_radps, -robot.max_yaw_rate_radps, robot.max_yaw_rate_radps);
  return {approach(current.v_mps, v, robot.max_accel_mps2 * dt_s),
          approach(current.omega_radps, w, robot.max_yaw_accel_radps2 * dt_s)};
}

WheelSpeeds wheel_speeds(const DriveCommand& command, double track_m,
                         double wheel_separation_multiplier) {
  const double half = 0.5 * track_m * wheel_separation_multiplier;
  return {command.v_mps - command.omega_radps * half, command.v_mps + command.omega_radps * half};
}

}  // namespace lavender::physics
