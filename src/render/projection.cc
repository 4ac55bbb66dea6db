// The projection matrices (projection.h). No GL.
// Threading: pure functions.
#include "projection.h"

#include <cmath>

namespace lavender::render {

namespace {
constexpr double kDegToRad = M_PI / 180.0;
}

Eigen::Matrix4d gl_from_camera() {
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  m(0, 1) = -1;
  m(1, 2) = 1;
  m(2, 0) = -1;
  m(3, 3) = 1;
  return m;
}

Eigen::Matrix4d perspective(const CameraParams& camera, double near, double far) {
  Eigen::Matrix4d p = Eigen::Matrix4d::Zero();
  p(0, 0) = 1.0 / std::tan(camera.hfov_deg * kDegToRad / 2);
  p(1, 1) = 1.0 / std::tan(camera.vfov_deg * kDegToRad / 2);
  p(2, 2) = -(far + near) / (far - near);
  p(2, 3) = -2 * far * near / (far - near);
  p(3, 2) = -1;
  return p;
}

Eigen::Matrix4d orthographic(double half, double near, double far) {
  Eigen::Matrix4d p = Eigen::Matrix4d::Identity();
  p(0, 0) = 1.0 / half;
  p(1, 1) = 1.0 / half;
  p(2, 2) = -2.0 / (far - near);
  p(2, 3) = -(far + near) / (far - near);
  return p;
}

}  // namespace lavender::render
