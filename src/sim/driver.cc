#include "lavender/sim/driver.h"

#include "lavender/sim/controller_camera.h"

namespace lavender::sim {

RowFollowerDriver::RowFollowerDriver(const ScenarioParams& params)
    : params_(params.controller),
      camera_(controller_camera(params.camera, params.perception.width, params.perception.height)),
      follower_(params_, camera_) {}

control::Decision RowFollowerDriver::decide(const DriverInput& in) {
  return follower_.step(in.mask, in.depth_m, in.odometry.pose);
}

void RowFollowerDriver::reset() { follower_ = control::RowFollower(params_, camera_); }

}  // namespace lavender::sim
