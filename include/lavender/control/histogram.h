// The steps of the paper's histogram controller as pure functions on images
// (docs/controller.md#steps). Masks are CV_8U (nonzero = crop), depth is
// CV_32F in metres (0 = no reading); both h x w.
#pragma once

#include <optional>
#include <vector>

#include <opencv2/core.hpp>

namespace lavender::control {

// Step 1: every column whose share of zero pixels is strictly above
// `background_ratio` is set to zero. Returns a 0/1 mask.
cv::Mat filter_columns(const cv::Mat& mask, double background_ratio);

// Step 2: OR of the given masks (all the same size, at least one).
cv::Mat accumulate(const std::vector<cv::Mat>& masks);

// Step 3: 1 where the accumulated mask is set and 0 < depth <= threshold
// (compared in float, the precision of the depth image).
cv::Mat depth_cut(const cv::Mat& accumulated, const cv::Mat& depth_m, double threshold_m);

// Step 4: the number of set pixels in each column.
std::vector<int> column_histogram(const cv::Mat& cut);

// A maximal run of consecutive columns [first, last] whose histogram is zero.
struct Run {
  int first = 0;
  int last = 0;
  int length() const { return last - first + 1; }
  bool operator==(const Run&) const = default;
};

// Step 5: the maximal zero runs, left to right, dropping those shorter than
// `min_length`.
std::vector<Run> zero_runs(const std::vector<int>& histogram, int min_length);

// Step 6: the longest run; ties go to the run whose centre is nearest the
// frame centre, then to the leftmost. nullopt when `runs` is empty.
std::optional<Run> choose_run(const std::vector<Run>& runs, int width);

// Step 7: end of row when the run is strictly longer than ratio * width.
bool is_end_of_row(const Run& run, int width, double end_of_row_ratio);

// Step 8: the run's centre minus the frame's centre, in pixels, positive = right.
double offset_px(const Run& run, int width);

// Step 9: the parabolic velocity laws.
struct Velocity {
  double v = 0;      // m/s, forward
  double omega = 0;  // rad/s, positive turns left
};
Velocity velocity_from_offset(double d_px, int width, double v_max, double omega_max);

}  // namespace lavender::control
