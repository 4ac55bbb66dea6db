// The camera the closed loop renders from (camera.mount, whose defaults the
// dataset and the shipped networks were made with) is the one the robot's
// URDF describes: one camera, whichever file a reader looks at.
#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>

#include "lavender/physics/urdf_model.h"
#include "lavender/render/camera.h"

namespace lavender {
namespace {

TEST(CameraMount, DefaultIsTheUrdfsCameraLink) {
  const physics::RobotModel husky =
      physics::load_urdf(std::filesystem::path(LAVENDER_SOURCE_DIR) / "assets/husky/husky.urdf");
  const int camera = husky.find_link("camera_link");
  ASSERT_GE(camera, 0);
  // The URDF's root is base_footprint, on the ground under the base, as the
  // renderer's base frame is.
  const Eigen::Isometry3d urdf = husky.base_from_link(camera);
  const Eigen::Isometry3d mount = render::base_from_camera(render::MountParams{});
  EXPECT_LT((urdf.translation() - mount.translation()).norm(), 1e-9);
  // Same axes: x forward along the optical axis, pitched down, y left.
  EXPECT_LT((urdf.linear() - mount.linear()).norm(), 1e-6);
  EXPECT_NEAR(std::asin(-urdf.linear()(2, 0)) * 180 / M_PI, render::MountParams{}.pitch_deg, 1e-4);
}

}  // namespace
}  // namespace lavender
