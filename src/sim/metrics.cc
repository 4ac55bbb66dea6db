#include "lavender/sim/metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace lavender::sim {

geometry::Projection locate(const geometry::Polyline2& centerline, const Eigen::Vector2d& base_xy) {
  return centerline.project(base_xy);
}

void compute_rmse(const std::vector<Sample>& trajectory, double row_length_m, double spacing_m, Metrics& out) {
  out.rmse_spacing_m = spacing_m;
  out.rmse_m = std::numeric_limits<double>::quiet_NaN();  // until a sample is taken
  out.rmse_samples = 0;
  out.max_abs_lateral_m = 0;
  if (trajectory.empty()) return;
  double reached = trajectory.front().s_m;
  for (const auto& p : trajectory) reached = std::max(reached, p.s_m);
  const double s0 = std::clamp(trajectory.front().s_m, 0.0, row_length_m);
  const double s1 = std::clamp(reached, 0.0, row_length_m);
  out.s_start_m = s0;
  out.s_end_m = s1;
  if (s1 <= s0) return;

  double sum_sq = 0;
  std::size_t i = 0;  // trajectory samples [i, i + 1] bracket the current s
  // Integer sample index, so that no spacing error accumulates.
  for (int k = 0;; ++k) {
    const double s = s0 + k * spacing_m;
    if (s > s1 + 1e-12) break;
    // The first segment whose far end reaches s (the robot's first passage).
    while (i + 1 < trajectory.size() && trajectory[i + 1].s_m < s) ++i;
    double lateral;
    if (i + 1 >= trajectory.size() || trajectory[i].s_m >= s) {
      lateral = trajectory[i].lateral_m;  // at the start, or s is the last sample's
    } else {
      const Sample& a = trajectory[i];
      const Sample& b = trajectory[i + 1];
      const double t = (s - a.s_m) / (b.s_m - a.s_m);
      lateral = a.lateral_m + t * (b.lateral_m - a.lateral_m);
    }
    sum_sq += lateral * lateral;
    out.max_abs_lateral_m = std::max(out.max_abs_lateral_m, std::abs(lateral));
    ++out.rmse_samples;
  }
  out.rmse_m = std::sqrt(sum_sq / out.rmse_samples);
}

double path_length_in_row(const std::vector<Sample>& trajectory, double row_length_m) {
  double total = 0;
  const auto inside = [row_length_m](const Sample& p) { return p.s_m >= 0 && p.s_m <= row_length_m; };
  for (std::size_t i = 1; i < trajectory.size(); ++i) {
    if (inside(trajectory[i - 1]) && inside(trajectory[i])) {
      total += std::hypot(trajectory[i].pose.x - trajectory[i - 1].pose.x, trajectory[i].pose.y - trajectory[i - 1].pose.y);
    }
  }
  return total;
}

MeanStd mean_std(const std::vector<double>& values) {
  MeanStd out;
  if (values.empty()) return out;
  for (double v : values) out.mean += v;
  out.mean /= static_cast<double>(values.size());
  if (values.size() < 2) return out;
  double ss = 0;
  for (double v : values) ss += (v - out.mean) * (v - out.mean);
  out.std = std::sqrt(ss / static_cast<double>(values.size() - 1));
  return out;
}

}  // namespace lavender::sim
