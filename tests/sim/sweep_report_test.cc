// sweep_report.h: one CSV row per variant, one picture per numeric key.
#include "lavender/sim/sweep_report.h"

#include <cstdlib>
#include <sstream>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "fake_runs.h"

namespace lavender::sim {
namespace {

using testing::fake_run;

std::vector<VariantResult> grid() {
  std::vector<VariantResult> v;
  int index = 0;
  for (const char* depth : {"1.5", "2.0", "2.5"}) {
    for (const char* window : {"3", "5"}) {
      VariantResult var{{{"controller.depth_threshold_m", depth}, {"controller.window", window}}, {}};
      for (int k = 0; k < 2; ++k, ++index) var.runs.push_back(fake_run(index, 0.05 + 0.01 * k + 0.001 * index, 8, k == 0));
      v.push_back(var);
    }
  }
  return v;
}

TEST(SweepCsv, OneRowPerVariantWithItsStats) {
  const auto variants = grid();
  std::istringstream in(sweep_csv(variants));
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "variant,controller.depth_threshold_m,controller.window,runs,successes,success_rate,rmse_mean_m,"
                  "rmse_std_m");
  std::getline(in, line);
  // Variant 0: runs 0 and 1 with RMSE 0.050 and 0.061; one success of two.
  const double mean = (0.050 + 0.061) / 2, std = std::sqrt(2 * 0.0055 * 0.0055);
  std::ostringstream expected;
  expected << "0,1.5,3,2,1,0.5,";
  EXPECT_EQ(line.rfind(expected.str(), 0), 0u) << line;
  const auto tail = line.substr(expected.str().size());
  const auto comma = tail.find(',');
  EXPECT_NEAR(std::stod(tail.substr(0, comma)), mean, 1e-15);
  EXPECT_NEAR(std::stod(tail.substr(comma + 1)), std, 1e-15);
  int rows = 1;
  while (std::getline(in, line)) ++rows;
  EXPECT_EQ(rows, 6);
}

TEST(SweepCsv, MissingKeysAndNoRmseAreEmptyCells) {
  std::vector<VariantResult> v = {{{{"a", "1"}}, {}}, {{{"b", "x,y"}}, {}}};
  EXPECT_EQ(sweep_csv(v), "variant,a,b,runs,successes,success_rate,rmse_mean_m,rmse_std_m\n"
                          "0,1,,0,0,0,,\n"
                          "1,,\"x,y\",0,0,0,,\n");
}

TEST(SweepPlots, OnePicturePerNumericKey) {
  auto variants = grid();
  for (auto& v : variants) v.values.push_back({"perception.segmenter", "oracle"});
  const auto plots = sweep_plots(variants);
  ASSERT_EQ(plots.size(), 2u);
  EXPECT_EQ(plots[0].first, "sweep_controller.depth_threshold_m.png");
  EXPECT_EQ(plots[1].first, "sweep_controller.window.png");
  EXPECT_EQ(plots[0].second.type(), CV_8UC3);
  EXPECT_EQ(plots[0].second.cols, 900);
  if (const char* out = std::getenv("LAVENDER_PLOT_DIR")) {
    for (const auto& [name, img] : plots) cv::imwrite(std::string(out) + "/" + name, img);
  }
}

TEST(SweepPlots, NonNumericKeysDrawOneSeriesPerValueSideBySide) {
  // The same grid under two controller modes: still one picture per numeric
  // key, now with a series (and a legend entry) per mode.
  std::vector<VariantResult> one_mode = grid(), two_modes;
  for (const char* mode : {"paper", "robust"}) {
    for (auto v : grid()) {
      v.values.push_back({"controller.mode", mode});
      two_modes.push_back(v);
    }
  }
  const auto single = sweep_plots(one_mode);
  const auto side_by_side = sweep_plots(two_modes);
  ASSERT_EQ(side_by_side.size(), 2u);
  EXPECT_EQ(side_by_side[0].first, "sweep_controller.depth_threshold_m.png");
  ASSERT_EQ(side_by_side[0].second.size(), single[0].second.size());
  // Differently drawn: the two series and their legend.
  EXPECT_GT(cv::norm(side_by_side[0].second, single[0].second, cv::NORM_L1), 0);
}

TEST(SweepPlots, KeyNamesBecomeSafeFileNames) {
  std::vector<VariantResult> v = {{{{"world/rows pitch", "0.8"}}, {fake_run(0, 0.1, 8)}}};
  const auto plots = sweep_plots(v);
  ASSERT_EQ(plots.size(), 1u);
  EXPECT_EQ(plots[0].first, "sweep_world_rows_pitch.png");
}

}  // namespace
}  // namespace lavender::sim
