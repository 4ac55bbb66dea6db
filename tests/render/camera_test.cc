#include "lavender/render/camera.h"

#include <cmath>

#include <gtest/gtest.h>

#include "lavender/common/error.h"
#include "lavender/config/document.h"
#include "lavender/render/noise.h"

namespace lavender::render {
namespace {

constexpr double kDeg = M_PI / 180.0;

TEST(Camera, IntrinsicsFromFieldsOfView) {
  const Intrinsics k = intrinsics(CameraParams{});
  EXPECT_DOUBLE_EQ(k.cx, 112.0);
  EXPECT_DOUBLE_EQ(k.cy, 112.0);
  EXPECT_NEAR(k.fx, 112.0 / std::tan(34.7 * kDeg), 1e-9);
  EXPECT_NEAR(k.fy, 112.0 / std::tan(21.25 * kDeg), 1e-9);
  // Anisotropic at 224 x 224: the 16:9 frame squeezed sideways.
  EXPECT_GT(k.fy / k.fx, 1.7);
}

TEST(Camera, MountPoseFollowsTheBase) {
  MountParams mount;
  mount.forward_m = 0.4;
  mount.height_m = 0.5;
  mount.pitch_deg = 30;
  // Base at (1, 2, 0.1) facing +y.
  const Eigen::Isometry3d base = base_pose(1, 2, 0.1, 0, 0, M_PI / 2);
  const Eigen::Isometry3d cam = world_from_camera(base, mount);
  EXPECT_TRUE(cam.translation().isApprox(Eigen::Vector3d(1, 2.4, 0.6), 1e-12));
  // The optical axis points along +y and 30° down.
  const Eigen::Vector3d axis = cam.linear().col(0);
  EXPECT_TRUE(axis.isApprox(Eigen::Vector3d(0, std::cos(30 * kDeg), -std::sin(30 * kDeg)), 1e-12));
  // The camera's y (left) stays horizontal under pitch.
  EXPECT_NEAR(cam.linear().col(1).z(), 0.0, 1e-12);
}

TEST(Camera, BasePoseRollPitchYawAreRep103) {
  const Eigen::Isometry3d p = base_pose(0, 0, 0, 0.2, 0, 0);
  EXPECT_GT(p.linear().col(1).z(), 0);  // positive roll lifts the left side
  const Eigen::Isometry3d q = base_pose(0, 0, 0, 0, 0.2, 0);
  EXPECT_LT(q.linear().col(0).z(), 0);  // positive pitch puts the nose down
}

TEST(Camera, ConfigRejectsAnEmptyDepthRange) {
  const config::Document doc =
      config::from_string("camera:\n  depth_min_m: 2\n  depth_max_m: 1\n", "cam.yaml");
  CameraParams camera;
  config::Reader reader(doc);
  try {
    reader.read_at("camera", camera);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cam.yaml: camera.depth_max_m: must be > depth_min_m"), std::string::npos)
        << e.what();
  }
}

TEST(Camera, ConfigReadsMountAndNoise) {
  const config::Document doc = config::from_string(
      "camera:\n  width: 640\n  height: 480\n  mount: {pitch_deg: 20}\n  depth_noise: {sigma_at_1m_m: 0.003}\n",
      "cam.yaml");
  CameraParams camera;
  config::Reader reader(doc);
  reader.read_at("camera", camera);
  reader.finish();
  EXPECT_EQ(camera.width, 640);
  EXPECT_EQ(camera.mount.pitch_deg, 20);
  EXPECT_EQ(camera.depth_noise.sigma_at_1m_m, 0.003);
  const config::Document bad = config::from_string("camera:\n  mount: {tilt_deg: 20}\n", "cam.yaml");
  config::Reader bad_reader(bad);
  CameraParams c2;
  bad_reader.read_at("camera", c2);
  EXPECT_THROW(bad_reader.finish(), InputError);
}

TEST(Noise, DepthNoiseGrowsWithDistanceSquaredAndKeepsTheRange) {
  CameraParams camera;
  camera.depth_noise.sigma_at_1m_m = 0.01;
  cv::Mat near(100, 100, CV_32F, cv::Scalar(1.0f)), far(100, 100, CV_32F, cv::Scalar(3.0f));
  add_depth_noise(near, camera, 7);
  add_depth_noise(far, camera, 7);
  cv::Scalar mean_near, sd_near, mean_far, sd_far;
  cv::meanStdDev(near, mean_near, sd_near);
  cv::meanStdDev(far, mean_far, sd_far);
  // 10,000 samples: the standard deviations are within a few per cent.
  EXPECT_NEAR(sd_near[0], 0.01, 0.001);
  EXPECT_NEAR(sd_far[0], 0.09, 0.009);
  cv::Mat none(10, 10, CV_32F, cv::Scalar(0.0f));
  add_depth_noise(none, camera, 7);
  EXPECT_EQ(cv::countNonZero(none), 0);  // no reading stays no reading
}

TEST(Noise, HolesTakeTheirShare) {
  CameraParams camera;
  camera.depth_noise.hole_fraction = 0.1;
  cv::Mat d(100, 100, CV_32F, cv::Scalar(2.0f));
  add_depth_noise(d, camera, 3);
  EXPECT_NEAR(1.0 - cv::countNonZero(d) / 10000.0, 0.1, 0.015);
}

TEST(ChannelGains, UnitGainsKeepEveryLevelAndGainsActInLinearLight) {
  cv::Mat levels(1, 256, CV_8UC3);
  for (int v = 0; v < 256; ++v) levels.at<cv::Vec3b>(0, v) = cv::Vec3b(v, v, v);
  cv::Mat same = levels.clone();
  apply_channel_gains(same, {1.0, 1.0, 1.0});
  EXPECT_EQ(cv::countNonZero(same.reshape(1) != levels.reshape(1)), 0);

  cv::Mat warm = levels.clone();
  apply_channel_gains(warm, {2.0, 1.0, 0.5});
  // sRGB 128 is 0.216 linear: doubled (0.432) it encodes to 176, halved (0.108) to 92.
  EXPECT_NEAR(warm.at<cv::Vec3b>(0, 128)[0], 176, 1);
  EXPECT_EQ(warm.at<cv::Vec3b>(0, 128)[1], 128);  // channels independent
  EXPECT_NEAR(warm.at<cv::Vec3b>(0, 128)[2], 92, 1);
  EXPECT_EQ(warm.at<cv::Vec3b>(0, 0)[0], 0);     // black stays black
  EXPECT_EQ(warm.at<cv::Vec3b>(0, 255)[0], 255);  // clipped, never wrapped
  for (int v = 1; v < 256; ++v) EXPECT_GE(warm.at<cv::Vec3b>(0, v)[0], warm.at<cv::Vec3b>(0, v - 1)[0]) << v;

  EXPECT_THROW(apply_channel_gains(warm, {1.0, 0.0, 1.0}), std::invalid_argument);
  EXPECT_THROW(apply_channel_gains(warm, {1.0, 1.0, NAN}), std::invalid_argument);
}

}  // namespace
}  // namespace lavender::render
