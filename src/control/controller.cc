#include "lavender/control/controller.h"

#include <stdexcept>

namespace lavender::control {

RowController::RowController(const ControllerParams& params) : params_(params) {}

Decision RowController::step(const cv::Mat& mask, const cv::Mat& depth_m) {
  if (mask.type() != CV_8UC1 || depth_m.type() != CV_32FC1 || mask.size() != depth_m.size()) {
    throw std::invalid_argument("RowController::step: needs a CV_8U mask and a CV_32F depth of one size");
  }
  if (!window_.empty() && window_.back().size() != mask.size()) window_.clear();
  window_.push_back(filter_columns(mask, params_.column_background_ratio));
  while (static_cast<int>(window_.size()) > params_.window) window_.pop_front();

  Decision out;
  const int w = mask.cols;
  out.depth_cut = depth_cut(accumulate({window_.begin(), window_.end()}), depth_m, params_.depth_threshold_m);
  out.histogram = column_histogram(out.depth_cut);
  out.cluster = choose_run(zero_runs(out.histogram, params_.min_cluster_columns), w);
  if (!out.cluster) return out;  // no gap: stop
  out.d_px = offset_px(*out.cluster, w);
  out.end_of_row = is_end_of_row(*out.cluster, w, params_.end_of_row_ratio);
  if (!out.end_of_row) out.command = velocity_from_offset(*out.d_px, w, params_.v_max, params_.omega_max);
  return out;
}

}  // namespace lavender::control
