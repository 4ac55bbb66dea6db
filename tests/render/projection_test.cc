// The camera's projection and the depth conversion (src/render/projection.h).
#include "../../src/render/projection.h"

#include <cmath>

#include <gtest/gtest.h>

namespace lavender::render {
namespace {

// The window depth (glDepthRange 0..1) of a point `x` m along the optical axis.
double window_depth(const CameraParams& camera, double x, double near, double far) {
  const Eigen::Vector4d clip = perspective(camera, near, far) * gl_from_camera() * Eigen::Vector4d(x, 0, 0, 1);
  return (clip.z() / clip.w() + 1) / 2;
}

TEST(Projection, TheEyeFrameLooksDownMinusZ) {
  const Eigen::Matrix4d m = gl_from_camera();
  EXPECT_TRUE((m * Eigen::Vector4d(1, 0, 0, 1)).isApprox(Eigen::Vector4d(0, 0, -1, 1)));  // forward
  EXPECT_TRUE((m * Eigen::Vector4d(0, 1, 0, 1)).isApprox(Eigen::Vector4d(-1, 0, 0, 1)));  // left
  EXPECT_TRUE((m * Eigen::Vector4d(0, 0, 1, 1)).isApprox(Eigen::Vector4d(0, 1, 0, 1)));   // up
}

TEST(Projection, TheFieldOfViewSpansTheClipSquare) {
  const CameraParams camera;  // 69.4 x 42.5 deg
  const Eigen::Matrix4d p = perspective(camera, 0.05, 300) * gl_from_camera();
  // 2 m ahead, at the right edge: 2 tan(34.7 deg) = 1.3849 m to the right.
  const Eigen::Vector4d right = p * Eigen::Vector4d(2, -2 * std::tan(34.7 * M_PI / 180), 0, 1);
  EXPECT_NEAR(right.x() / right.w(), 1.0, 1e-12);
  const Eigen::Vector4d top = p * Eigen::Vector4d(2, 0, 2 * std::tan(21.25 * M_PI / 180), 1);
  EXPECT_NEAR(top.y() / top.w(), 1.0, 1e-12);
}

TEST(Projection, WindowDepthBackToMetresAlongTheAxis) {
  const CameraParams camera;
  const double near = near_plane_m(camera), far = 300;
  EXPECT_EQ(near, 0.05);  // half of 0.28, at most 0.05
  for (double x : {0.05, 0.28, 1.0, 2.4, 9.99, 150.0}) {
    EXPECT_NEAR(depth_from_window(window_depth(camera, x, near, far), near, far), x, 1e-9 * x * x / near) << x;
  }
  EXPECT_EQ(depth_from_window(1.0, near, far), 0.0);  // the far plane: nothing drawn
  EXPECT_NEAR(depth_from_window(0.0, near, far), near, 1e-15);
  CameraParams close = camera;
  close.depth_min_m = 0.06;
  EXPECT_EQ(near_plane_m(close), 0.03);
}

TEST(Projection, OrthographicMapsTheSquare) {
  const Eigen::Matrix4d o = orthographic(5, 0, 40);
  EXPECT_TRUE((o * Eigen::Vector4d(5, -5, 0, 1)).isApprox(Eigen::Vector4d(1, -1, -1, 1)));
  EXPECT_TRUE((o * Eigen::Vector4d(0, 0, -40, 1)).isApprox(Eigen::Vector4d(0, 0, 1, 1)));
}

}  // namespace
}  // namespace lavender::render
