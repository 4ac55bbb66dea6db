// The paper's histogram controller with its memory: the window of recent
// filtered masks. One object per run; step() once per camera frame.
#pragma once

#include <deque>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "lavender/control/histogram.h"
#include "lavender/control/params.h"

namespace lavender::control {

// The robust follower's view of the corridor on one frame (robust.h), in the
// robot's base frame.
struct RowEstimate {
  double lateral_m = 0;      // the centre line's y at the base: > 0, the centre is left of the robot
  double heading_rad = 0;    // the centre line's direction: > 0, the row turns left
  double half_width_m = 0;   // tracked, centre to each row's inner edge
  bool left_seen = false;    // fitted on this frame
  bool right_seen = false;
  double unseen_m = 0;       // travelled since a side was last fitted
};

// What the controller decided on one frame, and why.
struct Decision {
  std::optional<Run> cluster;  // the chosen run, nullopt when no gap was found
  bool end_of_row = false;
  std::optional<double> d_px;  // offset of the chosen run, when there is one
  Velocity command;            // (0, 0) on no gap and on end of row
  std::vector<int> histogram;  // step 4's output, for pictures and logs
  cv::Mat depth_cut;           // step 3's output (0/1, CV_8U), for pictures
  std::optional<RowEstimate> row;  // robust mode: the corridor, once seen (cluster stays empty)
  // A driver's own word on whether it sees the row (an external
  // controller's reply); unset, the gap or corridor estimate says.
  std::optional<bool> sees_row;
  // A driver's own values for this frame, for events.jsonl (an external
  // controller's debug values).
  std::vector<std::pair<std::string, double>> debug;

  // The decision found where the row goes (a gap, or a corridor estimate).
  bool row_seen() const { return sees_row ? *sees_row : (cluster.has_value() || row.has_value()); }
};

class RowController {
 public:
  explicit RowController(const ControllerParams& params);

  // One frame: `mask` CV_8U (nonzero = crop), `depth_m` CV_32F metres, same size.
  // Throws std::invalid_argument if the sizes or types do not match.
  Decision step(const cv::Mat& mask, const cv::Mat& depth_m);

  void reset() { window_.clear(); }
  const ControllerParams& params() const { return params_; }

 private:
  ControllerParams params_;
  std::deque<cv::Mat> window_;  // filtered masks, newest at the back
};

}  // namespace lavender::control
