#include "lavender/sim/odometry.h"

#include <cmath>

namespace lavender::sim {

void WheelOdometry::update(const physics::WheelSpeeds& wheels, double dt_s) {
  state_.v_mps = 0.5 * (wheels.left_mps + wheels.right_mps);
  state_.omega_radps = (wheels.right_mps - wheels.left_mps) / track_m_;
  const double heading = state_.pose.yaw + 0.5 * state_.omega_radps * dt_s;
  state_.pose.x += state_.v_mps * dt_s * std::cos(heading);
  state_.pose.y += state_.v_mps * dt_s * std::sin(heading);
  state_.pose.yaw = geometry::wrap_angle(state_.pose.yaw + state_.omega_radps * dt_s);
  state_.distance_m += std::abs(state_.v_mps) * dt_s;
}

}  // namespace lavender::sim
