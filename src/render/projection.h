// The camera's projection as GL takes it: the eye frame from the camera
// frame (camera.h), the perspective and orthographic matrices, the near
// plane, and the conversion of window depth back to metres along the optical
// axis. Private to src/render/; no GL.
// Threading: pure functions.
#pragma once

#include <algorithm>

#include <Eigen/Core>

#include "lavender/render/camera.h"
#include "lavender/render/params.h"

namespace lavender::render {

// GL's eye frame from the camera frame: x right = -y, y up = z, looking down -z = x.
Eigen::Matrix4d gl_from_camera();

// A symmetric perspective projection: the principal point is the image centre.
Eigen::Matrix4d perspective(const CameraParams& camera, double near, double far);

// An orthographic projection of the square [-half, half]^2 between the planes.
Eigen::Matrix4d orthographic(double half, double near, double far);

// Half the nearest reading, and at most kNearPlaneMaxM: nothing the camera
// reads is clipped, and the depth buffer keeps its precision.
inline double near_plane_m(const CameraParams& camera) { return std::min(kNearPlaneMaxM, 0.5 * camera.depth_min_m); }

// A window depth (glDepthRange 0..1) of `perspective(camera, near, far)` as
// the distance along the optical axis, 0 on the far plane (nothing drawn).
// Inline: the readback converts every pixel.
inline double depth_from_window(double window_depth, double near, double far) {
  return window_depth >= 1.0 ? 0.0 : 2 * near * far / (far + near - (2 * window_depth - 1) * (far - near));
}

}  // namespace lavender::render
