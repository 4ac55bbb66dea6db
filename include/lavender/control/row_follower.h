// The row follower a run uses, by controller.mode: the paper's histogram
// controller (controller.h) or the robust follower (robust.h), behind one
// step() that takes what either needs.
#pragma once

#include <optional>
#include <variant>

#include <opencv2/core.hpp>

#include "lavender/control/controller.h"
#include "lavender/control/params.h"
#include "lavender/control/robust.h"
#include "lavender/geometry/pose.h"

namespace lavender::control {

class RowFollower {
 public:
  // `camera` is read by the robust follower only.
  RowFollower(const ControllerParams& params, const CameraGeometry& camera);

  // One frame; the paper's controller ignores the odometry.
  Decision step(const cv::Mat& mask, const cv::Mat& depth_m, const std::optional<geometry::Pose2>& odometry);

 private:
  std::variant<RowController, RobustRowController> follower_;
};

}  // namespace lavender::control
