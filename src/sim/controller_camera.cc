#include "lavender/sim/controller_camera.h"

namespace lavender::sim {

control::CameraGeometry controller_camera(const render::Intrinsics& k, const Eigen::Isometry3d& base_from_camera,
                                          int width, int height) {
  // The controller reads frames resized to the perception size.
  const double sx = static_cast<double>(width) / k.width;
  const double sy = static_cast<double>(height) / k.height;
  return {.fx = k.fx * sx, .fy = k.fy * sy, .cx = k.cx * sx, .cy = k.cy * sy, .base_from_camera = base_from_camera};
}

control::CameraGeometry controller_camera(const render::CameraParams& camera, int width, int height) {
  return controller_camera(render::intrinsics(camera), render::base_from_camera(camera.mount), width, height);
}

}  // namespace lavender::sim
