#include "lavender/control/histogram.h"

#include <cmath>
#include <cstdlib>
#include <stdexcept>

namespace lavender::control {

cv::Mat filter_columns(const cv::Mat& mask, double background_ratio) {
  CV_Assert(mask.type() == CV_8UC1);
  cv::Mat out(mask.size(), CV_8UC1);
  const int h = mask.rows;
  std::vector<int> crop(mask.cols, 0);
  for (int i = 0; i < h; ++i) {
    const auto* row = mask.ptr<std::uint8_t>(i);
    for (int j = 0; j < mask.cols; ++j) crop[j] += row[j] != 0;
  }
  std::vector<std::uint8_t> keep(mask.cols);
  for (int j = 0; j < mask.cols; ++j) {
    const double background_share = static_cast<double>(h - crop[j]) / h;
    keep[j] = background_share > background_ratio ? 0 : 1;
  }
  for (int i = 0; i < h; ++i) {
    const auto* in = mask.ptr<std::uint8_t>(i);
    auto* o = out.ptr<std::uint8_t>(i);
    for (int j = 0; j < mask.cols; ++j) o[j] = (in[j] != 0) & keep[j];
  }
  return out;
}

cv::Mat accumulate(const std::vector<cv::Mat>& masks) {
  if (masks.empty()) throw std::invalid_argument("accumulate: no masks");
  cv::Mat out = masks.front().clone();
  for (std::size_t k = 1; k < masks.size(); ++k) cv::bitwise_or(out, masks[k], out);
  return out;
}

cv::Mat depth_cut(const cv::Mat& accumulated, const cv::Mat& depth_m, double threshold_m) {
  CV_Assert(accumulated.type() == CV_8UC1 && depth_m.type() == CV_32FC1);
  CV_Assert(accumulated.size() == depth_m.size());
  // Compared in float, the depth image's own precision: a threshold written
  // as 0.8 then keeps a pixel that reads 800 mm, as it should.
  const float threshold = static_cast<float>(threshold_m);
  cv::Mat out(accumulated.size(), CV_8UC1);
  for (int i = 0; i < out.rows; ++i) {
    const auto* c = accumulated.ptr<std::uint8_t>(i);
    const auto* d = depth_m.ptr<float>(i);
    auto* o = out.ptr<std::uint8_t>(i);
    for (int j = 0; j < out.cols; ++j) {
      o[j] = (c[j] != 0 && d[j] > 0.0f && d[j] <= threshold) ? 1 : 0;
    }
  }
  return out;
}

std::vector<int> column_histogram(const cv::Mat& cut) {
  CV_Assert(cut.type() == CV_8UC1);
  std::vector<int> h(cut.cols, 0);
  for (int i = 0; i < cut.rows; ++i) {
    const auto* row = cut.ptr<std::uint8_t>(i);
    for (int j = 0; j < cut.cols; ++j) h[j] += row[j] != 0;
  }
  return h;
}

std::vector<Run> zero_runs(const std::vector<int>& histogram, int min_length) {
  std::vector<Run> runs;
  const int w = static_cast<int>(histogram.size());
  for (int j = 0; j < w;) {
    if (histogram[j] != 0) {
      ++j;
      continue;
    }
    const int first = j;
    while (j < w && histogram[j] == 0) ++j;
    const Run run{first, j - 1};
    if (run.length() >= min_length) runs.push_back(run);
  }
  return runs;
}

std::optional<Run> choose_run(const std::vector<Run>& runs, int width) {
  std::optional<Run> best;
  for (const Run& r : runs) {  // left to right, so the leftmost wins what remains tied
    if (!best || r.length() > best->length() ||
        (r.length() == best->length() &&
         std::abs(offset_px(r, width)) < std::abs(offset_px(*best, width)))) {
      best = r;
    }
  }
  return best;
}

bool is_end_of_row(const Run& run, int width, double end_of_row_ratio) {
  return run.length() > end_of_row_ratio * width;
}

double offset_px(const Run& run, int width) {
  return (run.first + run.last) / 2.0 - (width - 1) / 2.0;
}

Velocity velocity_from_offset(double d_px, int width, double v_max, double omega_max) {
  const double half = width / 2.0;
  const double q = (d_px * d_px) / (half * half);
  const double sign = d_px >= 0 ? 1.0 : -1.0;
  // At d = 0 the product is -0.0; report the plain zero it means.
  const double omega = q == 0.0 ? 0.0 : -omega_max * sign * q;
  return {v_max * (1.0 - q), omega};
}

}  // namespace lavender::control
