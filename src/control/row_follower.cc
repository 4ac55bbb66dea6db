#include "lavender/control/row_follower.h"

namespace lavender::control {
namespace {

std::variant<RowController, RobustRowController> make(const ControllerParams& params, const CameraGeometry& camera) {
  if (params.mode == "robust") return RobustRowController(params, camera);
  return RowController(params);
}

}  // namespace

RowFollower::RowFollower(const ControllerParams& params, const CameraGeometry& camera)
    : follower_(make(params, camera)) {}

Decision RowFollower::step(const cv::Mat& mask, const cv::Mat& depth_m, const std::optional<geometry::Pose2>& odometry) {
  if (auto* paper = std::get_if<RowController>(&follower_)) return paper->step(mask, depth_m);
  return std::get<RobustRowController>(follower_).step(mask, depth_m, odometry);
}

}  // namespace lavender::control
