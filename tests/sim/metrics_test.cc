// The metrics of docs/metrics.md against hand-computed values.
#include "lavender/sim/metrics.h"

#include <cmath>

#include <gtest/gtest.h>

namespace lavender::sim {
namespace {

Sample at(double s, double lateral, double x = NAN, double y = NAN) {
  Sample p;
  p.s_m = s;
  p.lateral_m = lateral;
  p.pose.x = std::isnan(x) ? s : x;
  p.pose.y = std::isnan(y) ? lateral : y;
  return p;
}

TEST(Rmse, ConstantOffsetIsThatOffset) {
  std::vector<Sample> t{at(0.0, 0.1), at(1.0, 0.1), at(2.0, 0.1)};
  Metrics m;
  compute_rmse(t, 10.0, 0.05, m);
  EXPECT_NEAR(m.rmse_m, 0.1, 1e-12);
  EXPECT_EQ(m.rmse_samples, 41);  // s = 0, 0.05, ..., 2.0
  EXPECT_DOUBLE_EQ(m.s_start_m, 0.0);
  EXPECT_DOUBLE_EQ(m.s_end_m, 2.0);
}

TEST(Rmse, SampledAtUniformArcLengthNotTime) {
  // The robot lingers at s in [0, 1] with error 0.2 (many samples), then
  // covers [1, 2] with error 0 in one step. Uniform arc-length sampling
  // weighs both halves alike; per-time sampling would not.
  std::vector<Sample> t;
  for (int k = 0; k <= 100; ++k) t.push_back(at(k / 100.0, 0.2));
  t.push_back(at(1.0 + 1e-9, 0.0));
  t.push_back(at(2.0, 0.0));
  Metrics m;
  compute_rmse(t, 10.0, 0.5, m);
  // Samples at s = 0, 0.5, 1.0 (error 0.2) and 1.5, 2.0 (error 0).
  EXPECT_EQ(m.rmse_samples, 5);
  EXPECT_NEAR(m.rmse_m, std::sqrt(3 * 0.04 / 5), 1e-6);
}

TEST(Rmse, InterpolatesBetweenSamples) {
  // Error goes linearly from 0 to 0.4 over s in [0, 4]: samples at 0, 1, 2, 3, 4
  // give 0, 0.1, 0.2, 0.3, 0.4 -> rmse = sqrt(0.3 / 5).
  std::vector<Sample> t{at(0.0, 0.0), at(4.0, 0.4)};
  Metrics m;
  compute_rmse(t, 10.0, 1.0, m);
  EXPECT_EQ(m.rmse_samples, 5);
  EXPECT_NEAR(m.rmse_m, std::sqrt(0.3 / 5), 1e-12);
  EXPECT_NEAR(m.max_abs_lateral_m, 0.4, 1e-12);
}

TEST(Rmse, ClampedToTheRow) {
  // Starts before the row (s = -1) and ends past it (s = 3, row of 2 m):
  // only s in [0, 2] is sampled.
  std::vector<Sample> t{at(-1.0, 1.0), at(0.0, 0.1), at(2.0, 0.1), at(3.0, 5.0)};
  Metrics m;
  compute_rmse(t, 2.0, 0.5, m);
  EXPECT_EQ(m.rmse_samples, 5);
  EXPECT_NEAR(m.rmse_m, 0.1, 1e-12);
}

TEST(Rmse, NoProgressNoSamples) {
  std::vector<Sample> t{at(1.0, 0.1), at(1.0, 0.2)};
  Metrics m;
  compute_rmse(t, 10.0, 0.05, m);
  EXPECT_EQ(m.rmse_samples, 0);
  EXPECT_TRUE(std::isnan(m.rmse_m)) << "no samples, no RMSE (null in JSON), not 0";
}

TEST(PathLength, CountsOnlyStepsInsideTheRow) {
  std::vector<Sample> t{at(-0.5, 0, -0.5, 0), at(0.0, 0, 0.0, 0), at(3.0, 0, 3.0, 4.0), at(6.0, 0, 6.0, 4.0)};
  // Inside [0, 5]: only the step (0,0) -> (3,4), of length 5; the last ends outside.
  EXPECT_DOUBLE_EQ(path_length_in_row(t, 5.0), 5.0);
}

TEST(Rmse, StretchesAreNotInterpolatedAcrossTheJump) {
  // Error 0.1 over s in [0, 2], then the supervisor carries the robot to
  // s = 3 where it drives on with error 0.3 to s = 4. Across the jump, one
  // stretch would interpolate 0.1 -> 0.3 over [2, 3]; two stretches sample
  // [0, 2] (5 points at 0.5 m) and [3, 4] (3 points) only.
  std::vector<Sample> t{at(0.0, 0.1), at(2.0, 0.1), at(3.0, 0.3), at(4.0, 0.3)};
  const std::vector<std::size_t> starts{2};
  Metrics m;
  compute_rmse(t, starts, 10.0, 0.5, m);
  EXPECT_EQ(m.rmse_samples, 8);
  EXPECT_NEAR(m.rmse_m, std::sqrt((5 * 0.01 + 3 * 0.09) / 8), 1e-12);
  EXPECT_DOUBLE_EQ(m.s_start_m, 0.0);
  EXPECT_DOUBLE_EQ(m.s_end_m, 4.0);
  EXPECT_NEAR(m.max_abs_lateral_m, 0.3, 1e-12);
  // The jump is no path driven: (0,0.1)->(2,0.1) and (3,0.3)->(4,0.3).
  EXPECT_NEAR(path_length_in_row(t, 10.0, starts), 3.0, 1e-12);
  EXPECT_GT(path_length_in_row(t, 10.0), 4.0);
}

TEST(Rmse, NoStretchesIsTheSingleStretch) {
  std::vector<Sample> t{at(0.0, 0.0), at(1.3, 0.2), at(4.0, 0.4)};
  Metrics one, none;
  compute_rmse(t, 10.0, 0.05, one);
  compute_rmse(t, std::vector<std::size_t>{}, 10.0, 0.05, none);
  EXPECT_EQ(one.rmse_m, none.rmse_m);
  EXPECT_EQ(one.rmse_samples, none.rmse_samples);
}

TEST(MeanStd, SampleStandardDeviation) {
  // The paper's simulation RMSEs: 0.077, 0.073, 0.082.
  const MeanStd m = mean_std({0.077, 0.073, 0.082});
  EXPECT_NEAR(m.mean, 0.077333333333333, 1e-12);
  // deviations -0.000333, -0.004333, 0.004667: sum of squares 4.0667e-5, / 2 -> sd 0.0045092
  EXPECT_NEAR(m.std, 0.0045092497528, 1e-9);
  EXPECT_EQ(mean_std({0.1}).std, 0.0);
}

}  // namespace
}  // namespace lavender::sim
