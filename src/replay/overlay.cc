#include "lavender/replay/overlay.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <opencv2/imgproc.hpp>

namespace lavender::replay {
namespace {

constexpr int kScale = 2;           // the frame is drawn at twice its size
constexpr int kHistogramHeight = 110;
constexpr int kTextHeight = 44;

const cv::Scalar kCrop(200, 60, 200);       // BGR magenta: crop mask
const cv::Scalar kCut(0, 215, 255);         // amber: kept by the depth cut
const cv::Scalar kGap(60, 220, 60);         // green: chosen gap
const cv::Scalar kRun(140, 140, 140);       // grey: other zero runs
const cv::Scalar kCentre(255, 255, 255);

void tint(cv::Mat& bgr, const cv::Mat& where01, const cv::Scalar& colour, double alpha) {
  cv::Mat layer(bgr.size(), bgr.type(), colour);
  cv::Mat blended;
  cv::addWeighted(bgr, 1.0 - alpha, layer, alpha, 0.0, blended);
  blended.copyTo(bgr, where01);
}

}  // namespace

cv::Size decision_picture_size(cv::Size mask) {
  return {mask.width * kScale, mask.height * kScale + kHistogramHeight + kTextHeight};
}

cv::Mat draw_decision(const cv::Mat& background, const cv::Mat& mask, const control::Decision& decision,
                      const control::ControllerParams& params) {
  const int w = mask.cols, h = mask.rows;
  cv::Mat frame;
  if (!background.empty()) {
    cv::cvtColor(background, frame, cv::COLOR_RGB2BGR);
  } else {
    cv::Mat gray = mask * 90 + 30;
    cv::cvtColor(gray, frame, cv::COLOR_GRAY2BGR);
  }
  tint(frame, mask, kCrop, 0.45);
  if (!decision.depth_cut.empty()) tint(frame, decision.depth_cut, kCut, 0.6);
  cv::resize(frame, frame, {w * kScale, h * kScale}, 0, 0, cv::INTER_NEAREST);

  const int W = w * kScale;
  cv::Mat out(decision_picture_size(mask.size()), CV_8UC3, cv::Scalar(30, 30, 30));
  frame.copyTo(out(cv::Rect(0, 0, W, h * kScale)));

  const auto col_x = [](double j) { return static_cast<int>((j + 0.5) * kScale); };
  // Frame centre, and the chosen gap as a band with its centre line.
  cv::line(out, {col_x((w - 1) / 2.0), 0}, {col_x((w - 1) / 2.0), h * kScale}, kCentre, 1);
  if (decision.cluster) {
    const int x0 = decision.cluster->first * kScale, x1 = (decision.cluster->last + 1) * kScale - 1;
    cv::rectangle(out, {x0, 0}, {x1, h * kScale - 1}, kGap, 2);
    const double centre = (decision.cluster->first + decision.cluster->last) / 2.0;
    cv::line(out, {col_x(centre), 0}, {col_x(centre), h * kScale}, kGap, 2);
  }

  // Histogram: one bar per column, scaled to the tallest (at least h / 4 so
  // that a nearly empty histogram does not look full).
  const int top = h * kScale;
  // (The robust follower makes no histogram: the band stays empty.)
  const int tallest = decision.histogram.empty()
                          ? 0
                          : *std::max_element(decision.histogram.begin(), decision.histogram.end());
  const int peak = std::max(h / 4, tallest);
  for (int j = 0; j < w && j < static_cast<int>(decision.histogram.size()); ++j) {
    const int bar = decision.histogram[j] * (kHistogramHeight - 10) / std::max(peak, 1);
    cv::rectangle(out, {j * kScale, top + kHistogramHeight - bar}, {(j + 1) * kScale - 1, top + kHistogramHeight - 1},
                  kCut, cv::FILLED);
  }
  for (const auto& run : control::zero_runs(decision.histogram, params.min_cluster_columns)) {
    const bool chosen = decision.cluster && run == *decision.cluster;
    cv::rectangle(out, {run.first * kScale, top + kHistogramHeight - 6}, {(run.last + 1) * kScale - 1, top + kHistogramHeight - 1},
                  chosen ? kGap : kRun, cv::FILLED);
  }

  char line1[160], line2[160];
  if (decision.cluster) {
    std::snprintf(line1, sizeof line1, "gap [%d, %d]  d = %+.1f px%s", decision.cluster->first,
                  decision.cluster->last, *decision.d_px, decision.end_of_row ? "  END OF ROW" : "");
  } else if (decision.row) {
    const control::RowEstimate& r = *decision.row;
    std::snprintf(line1, sizeof line1, "row %+.3f m  heading %+.1f deg  sides %s%s  unseen %.2f m%s", r.lateral_m,
                  r.heading_rad * 180 / M_PI, r.left_seen ? "L" : "-", r.right_seen ? "R" : "-", r.unseen_m,
                  decision.end_of_row ? "  END OF ROW" : "");
  } else {
    std::snprintf(line1, sizeof line1, "no gap");
  }
  std::snprintf(line2, sizeof line2, "v %.3f m/s  omega %+.3f rad/s  cut %.2f m", decision.command.v,
                decision.command.omega, params.depth_threshold_m);
  const int y = top + kHistogramHeight;
  cv::putText(out, line1, {6, y + 18}, cv::FONT_HERSHEY_SIMPLEX, 0.45, kCentre, 1, cv::LINE_AA);
  cv::putText(out, line2, {6, y + 38}, cv::FONT_HERSHEY_SIMPLEX, 0.45, kCentre, 1, cv::LINE_AA);
  return out;
}

}  // namespace lavender::replay
