// The camera's calibration as a row follower reads it: at the controller's
// image size (the perception size), with the camera's pose on the base.
#pragma once

#include <Eigen/Geometry>

#include "lavender/control/robust.h"
#include "lavender/render/camera.h"

namespace lavender::sim {

// From the scenario's camera settings.
control::CameraGeometry controller_camera(const render::CameraParams& camera, int width, int height);
// From intrinsics at the recorded size and the camera's pose in the base
// frame (a bag's camera_info and tf: lavender replay).
control::CameraGeometry controller_camera(const render::Intrinsics& k, const Eigen::Isometry3d& base_from_camera,
                                          int width, int height);

}  // namespace lavender::sim
