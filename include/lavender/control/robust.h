// The `robust` row follower (controller.mode: robust, docs/controller.md#robust):
// an addition beside the paper's histogram controller, with its inputs. From
// the mask and the depth image it places the crop in the robot's frame
// (through the camera's calibration: intrinsics and mount), finds the inner
// edge of each row in bins of distance ahead, fits a line to each side and
// follows the corridor's centre line by pure pursuit. These rules make it
// robust where the paper's controller fails:
//   - end of row confirmed: the row ends only once neither side has been seen
//     for end_confirm_m of travel (wheel odometry), so a wide gap, a missing
//     plant or the last plants leaving the view early are not the end;
//   - gap tolerance: a side whose edge jumps (a hole, the next row seen
//     through it) or is too thin to fit is dropped, and the other side,
//     offset by the tracked half-width, gives the centre;
//   - centring with heading: the target point lies on the fitted centre line
//     lookahead_m ahead, so the rows' direction and the offset both steer,
//     with no steady offset;
//   - any pitch, any start: the corridor is first found as the widest free
//     gap around the robot over directions within start_max_heading_deg
//     (so a start heading towards a row is corrected), the half-width is
//     learned only from frames that see both sides, and the near band
//     reaches far enough ahead to see both sides of wide rows;
//   - remembered edges (wide corridors): each side is fitted to its edges
//     of this frame and of earlier ones (moved with the odometry), so that
//     a few irregular plants far ahead do not place the line, the plants
//     passed keep placing it beside the base, and a side out of view still
//     has a line.
// One object per run; step() once per camera frame.
#pragma once

#include <array>
#include <optional>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "lavender/control/controller.h"
#include "lavender/control/params.h"
#include "lavender/geometry/pose.h"

namespace lavender::control {

// The camera's calibration at the controller's image size: pinhole
// intrinsics (pixel centres at u + 0.5; camera frame x along the optical
// axis, y left, z up, depth = x) and the camera's pose in the robot's base
// frame (z up from the ground under the base).
struct CameraGeometry {
  double fx = 0, fy = 0, cx = 0, cy = 0;
  Eigen::Isometry3d base_from_camera = Eigen::Isometry3d::Identity();
};

// A straight line y = y_at_reference + slope * (x - 1.5 m) in the base
// frame (x forward, y left).
// An edge of a row's crop seen in an earlier frame, moved with the odometry.
struct RememberedEdge {
  double x = 0;
  double y = 0;
};

struct CentreLine {
  double y_at_reference_m = 0;
  double slope = 0;
};

class RobustRowController {
 public:
  RobustRowController(const ControllerParams& params, const CameraGeometry& camera);

  // One frame: `mask` CV_8U (nonzero = crop) and `depth_m` CV_32F metres of
  // one size, and the wheel odometry's pose at this frame (nullopt: the robot
  // is taken as not having moved since the last frame). Throws
  // std::invalid_argument for sizes or types that do not match.
  Decision step(const cv::Mat& mask, const cv::Mat& depth_m, const std::optional<geometry::Pose2>& odometry);

  const ControllerParams& params() const { return params_; }

 private:
  void move_by(const geometry::Pose2& odometry);
  void forget_edges();
  double band_range_m() const;

  ControllerParams params_;
  CameraGeometry camera_;
  CentreLine line_;                        // the corridor's centre, in the base frame now
  double half_width_m_ = 0;                // tracked distance from the centre to each row's inner edge
  bool width_known_ = false;               // both sides have been fitted together once (tracking)
  bool seen_once_ = false;                 // a side has been fitted since the start
  double unseen_m_ = 0;                    // travelled since a side was last fitted
  bool seen_last_frame_ = false;           // a side was fitted on the last frame
  double omega_ = 0;                       // the last command's yaw rate (rate limit)
  std::optional<geometry::Pose2> odometry_;  // at the last frame
  // Each side's edges from earlier frames, in the base frame now (x ahead, y left).
  std::array<std::vector<RememberedEdge>, 2> memory_;
};

}  // namespace lavender::control
