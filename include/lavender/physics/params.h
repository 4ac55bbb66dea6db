// Parameters of the physics (config keys under `physics.`) and of the robot
// and its drive (under `robot.`).
#pragma once

#include <string>

#include "lavender/config/visit.h"

namespace lavender::physics {

struct PhysicsParams {
  // Fixed step rate. 240 Hz: 16 ticks per 15 Hz camera frame, and small enough
  // that a 1 m/s robot moves 4 mm a step against 0.05 m plant cores.
  double rate_hz = 240;
  // Sequential-impulse iterations. 10 (Bullet's default) keeps a straight run
  // within 0.01 m over 10 m; more made no measurable difference.
  int solver_iterations = 10;
  // Coulomb coefficient between the wheels and the ground (dry soil: about 1).
  double friction = 1.0;
  double gravity_mps2 = 9.81;

  template <class V>
  void visit(V& v) {
    v("rate_hz", rate_hz, config::in_range(10, 10000));
    v("solver_iterations", solver_iterations, config::int_in_range(1, 1000));
    v("friction", friction, config::positive());
    v("gravity_mps2", gravity_mps2, config::positive());
  }

  double dt_s() const { return 1.0 / rate_hz; }
};

struct RobotParams {
  // The robot description, relative to the repository (or absolute).
  std::string urdf = "assets/husky/husky.urdf";
  // Husky A200 limits from Clearpath's specification and its ROS controller.
  double max_speed_mps = 1.0;
  double max_yaw_rate_radps = 2.0;
  double max_accel_mps2 = 3.0;
  double max_yaw_accel_radps2 = 6.0;
  // Per wheel. 30 N m exceeds what friction can transmit (mu * m g / 4 * r =
  // 1.0 * 122.6 N * 0.165 m = 20 N m), so traction, not the motor, limits a
  // skid turn, as on the real robot.
  double wheel_torque_limit_nm = 30;
  // Multiplies the track in the (v, omega) -> wheel speed conversion. 1.0
  // (off): the yaw rate achieved is what friction allows, about half the
  // command. Clearpath's controller uses 1.875 to compensate for skidding.
  double wheel_separation_multiplier = 1.0;

  template <class V>
  void visit(V& v) {
    v("urdf", urdf);
    v("max_speed_mps", max_speed_mps, config::positive());
    v("max_yaw_rate_radps", max_yaw_rate_radps, config::positive());
    v("max_accel_mps2", max_accel_mps2, config::positive());
    v("max_yaw_accel_radps2", max_yaw_accel_radps2, config::positive());
    v("wheel_torque_limit_nm", wheel_torque_limit_nm, config::positive());
    v("wheel_separation_multiplier", wheel_separation_multiplier, config::in_range(0.1, 10));
  }
};

}  // namespace lavender::physics
