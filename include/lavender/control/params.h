// The histogram controller's parameters (docs/controller.md#parameters).
// Keys are the config keys under `controller.`.
#pragma once

#include "lavender/config/visit.h"

namespace lavender::control {

struct ControllerParams {
  // A column whose background share is strictly above this is cleared (paper: 97 %).
  double column_background_ratio = 0.97;
  // Most recent filtered masks OR-ed, the current one included. 3, as in the
  // authors' code: at 15 Hz it spans 0.2 s, enough to bridge a missing plant
  // or a flickering mask without lagging a turn.
  int window = 3;
  // Crop pixels farther than this are dropped. 1.5 m keeps the rows' near
  // part: with the D435's 69° field of view at 224 px, a canopy edge 0.3 m
  // off the centre at 1.5 m falls 32 px from the image centre, so the gap
  // stays clearly inside the frame, while plants past a curve or the row's
  // end no longer close it. A sweep over it is in the results.
  double depth_threshold_m = 1.5;
  // Runs of empty columns shorter than this are discarded (paper: 3).
  int min_cluster_columns = 3;
  // A largest run strictly longer than this share of the width means end of row (paper: 80 %).
  double end_of_row_ratio = 0.8;
  // m/s at zero offset. 0.5, the authors' clamp: half the Husky's top speed.
  double v_max = 0.5;
  // rad/s at an offset of half the image. 3.0, the authors' angular gain:
  // the law is quadratic, so a 1.0 gain corrects a 10 px offset with only
  // 0.008 rad/s and the robot drifts. On paper_sim with the colour segmenter
  // (3 runs each) RMSE fell from 0.046 m at 2.0 to 0.042 m at 3.0 and
  // 0.038 m at 4.0; 3.0 keeps the command within what a 15 Hz loop with a
  // skid-steer that achieves half its yaw command follows without weaving.
  // Commands above the Husky's 2 rad/s are limited by the drive.
  double omega_max = 3.0;

  template <class V>
  void visit(V& v) {
    v("column_background_ratio", column_background_ratio, config::in_range(0, 1));
    v("window", window, config::int_at_least(1));
    v("depth_threshold_m", depth_threshold_m, config::positive());
    v("min_cluster_columns", min_cluster_columns, config::int_at_least(1));
    v("end_of_row_ratio", end_of_row_ratio, config::in_range(0, 1));
    v("v_max", v_max, config::non_negative());
    v("omega_max", omega_max, config::non_negative());
  }
};

}  // namespace lavender::control
