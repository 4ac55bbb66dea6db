// Each step of the controller (docs/controller.md#steps) against
// hand-computed values at its edges.
#include "lavender/control/histogram.h"

#include <gtest/gtest.h>

#include "lavender/control/controller.h"

namespace lavender::control {
namespace {

// Inside a TEST body, `Run` would name testing::Test::Run.
using ZeroRun = Run;

constexpr int kW = 224, kH = 224;

cv::Mat zeros(int h = kH, int w = kW) { return cv::Mat::zeros(h, w, CV_8UC1); }
cv::Mat depth_everywhere(double d, int h = kH, int w = kW) { return cv::Mat(h, w, CV_32FC1, cv::Scalar(d)); }

TEST(ColumnFilter, SixCropPixelsOf224AreClearedSevenAreKept) {
  // 218 / 224 = 0.9732 > 0.97 -> cleared; 217 / 224 = 0.96875 -> kept.
  cv::Mat mask = zeros();
  for (int i = 0; i < 6; ++i) mask.at<std::uint8_t>(i * 30, 10) = 1;
  for (int i = 0; i < 7; ++i) mask.at<std::uint8_t>(i * 30, 20) = 255;  // any nonzero is crop
  const cv::Mat out = filter_columns(mask, 0.97);
  EXPECT_EQ(cv::countNonZero(out.col(10)), 0);
  EXPECT_EQ(cv::countNonZero(out.col(20)), 7);
  EXPECT_EQ(out.at<std::uint8_t>(0, 20), 1);  // output is 0/1
}

TEST(ColumnFilter, RatioIsStrict) {
  // h = 100, ratio 0.97: 3 crop pixels -> background share exactly 0.97, not above: kept.
  cv::Mat mask = zeros(100, 4);
  for (int i = 0; i < 3; ++i) mask.at<std::uint8_t>(i, 1) = 1;
  for (int i = 0; i < 2; ++i) mask.at<std::uint8_t>(i, 2) = 1;
  const cv::Mat out = filter_columns(mask, 0.97);
  EXPECT_EQ(cv::countNonZero(out.col(1)), 3);
  EXPECT_EQ(cv::countNonZero(out.col(2)), 0);
}

TEST(Accumulate, OrsTheMasks) {
  cv::Mat a = zeros(2, 2), b = zeros(2, 2);
  a.at<std::uint8_t>(0, 0) = 1;
  b.at<std::uint8_t>(1, 1) = 1;
  const cv::Mat c = accumulate({a, b});
  EXPECT_EQ(c.at<std::uint8_t>(0, 0), 1);
  EXPECT_EQ(c.at<std::uint8_t>(1, 1), 1);
  EXPECT_EQ(c.at<std::uint8_t>(0, 1), 0);
}

TEST(DepthCut, KeepsCropWithinThresholdAndDropsNoReading) {
  cv::Mat mask = zeros(1, 5);
  mask.setTo(1);
  cv::Mat depth(1, 5, CV_32FC1);
  depth.at<float>(0, 0) = 0.0f;    // no reading: dropped
  depth.at<float>(0, 1) = 0.5f;    // near: kept
  depth.at<float>(0, 2) = 1.5f;    // exactly the threshold: kept (<=)
  depth.at<float>(0, 3) = 1.5001f; // beyond: dropped
  depth.at<float>(0, 4) = 1.0f;
  mask.at<std::uint8_t>(0, 4) = 0;  // not crop: dropped whatever the depth
  const cv::Mat cut = depth_cut(mask, depth, 1.5);
  EXPECT_EQ(cut.at<std::uint8_t>(0, 0), 0);
  EXPECT_EQ(cut.at<std::uint8_t>(0, 1), 1);
  EXPECT_EQ(cut.at<std::uint8_t>(0, 2), 1);
  EXPECT_EQ(cut.at<std::uint8_t>(0, 3), 0);
  EXPECT_EQ(cut.at<std::uint8_t>(0, 4), 0);
}

TEST(Histogram, CountsPerColumn) {
  cv::Mat cut = zeros(3, 3);
  cut.at<std::uint8_t>(0, 0) = 1;
  cut.at<std::uint8_t>(1, 0) = 1;
  cut.at<std::uint8_t>(2, 2) = 1;
  EXPECT_EQ(column_histogram(cut), (std::vector<int>{2, 0, 1}));
}

TEST(ZeroRuns, DropsRunsShorterThanTheMinimum) {
  //            0  1  2  3  4  5  6  7  8
  std::vector<int> h{0, 0, 1, 0, 0, 0, 1, 0, 0};
  EXPECT_EQ(zero_runs(h, 3), (std::vector<ZeroRun>{{3, 5}}));
  EXPECT_EQ(zero_runs(h, 2), (std::vector<ZeroRun>{{0, 1}, {3, 5}, {7, 8}}));
  EXPECT_EQ(zero_runs(h, 4), (std::vector<ZeroRun>{}));
}

TEST(ZeroRuns, RunsTouchingTheEdges) {
  std::vector<int> h(10, 0);
  EXPECT_EQ(zero_runs(h, 3), (std::vector<ZeroRun>{{0, 9}}));
}

TEST(ChooseRun, LongestWins) {
  EXPECT_EQ(choose_run({{0, 9}, {50, 70}, {200, 205}}, kW), (ZeroRun{50, 70}));
}

TEST(ChooseRun, TieGoesToTheRunNearestTheCentre) {
  // Centre of the frame: 111.5. ZeroRun [10, 19] is 96.5 away; [150, 159] is 43 away.
  EXPECT_EQ(choose_run({{10, 19}, {150, 159}}, kW), (ZeroRun{150, 159}));
}

TEST(ChooseRun, FullTieGoesToTheLeftmost) {
  // [100, 109] centre 104.5 and [114, 123] centre 118.5 are both 7 from 111.5.
  EXPECT_EQ(choose_run({{100, 109}, {114, 123}}, kW), (ZeroRun{100, 109}));
}

TEST(ChooseRun, NoRunNoChoice) { EXPECT_FALSE(choose_run({}, kW).has_value()); }

TEST(EndOfRow, OneHundredSeventyNineOf224IsNotEndOfRowOneHundredEightyIs) {
  // 0.8 * 224 = 179.2.
  EXPECT_FALSE(is_end_of_row(ZeroRun{0, 178}, kW, 0.8));
  EXPECT_TRUE(is_end_of_row(ZeroRun{0, 179}, kW, 0.8));
}

TEST(Offset, PixelsFromTheFrameCentrePositiveRight) {
  EXPECT_DOUBLE_EQ(offset_px(ZeroRun{0, 2}, kW), -110.5);
  EXPECT_DOUBLE_EQ(offset_px(ZeroRun{100, 123}, kW), 0.0);
  EXPECT_DOUBLE_EQ(offset_px(ZeroRun{221, 223}, kW), 110.5);
  EXPECT_DOUBLE_EQ(offset_px(ZeroRun{1, 3}, 5), 0.0);  // odd width: centre column 2
}

TEST(Velocity, ParabolicLaws) {
  // d = 56 = (w/2)/2 -> d^2/(w/2)^2 = 0.25.
  const Velocity right = velocity_from_offset(56, kW, 0.5, 1.0);
  EXPECT_DOUBLE_EQ(right.v, 0.375);
  EXPECT_DOUBLE_EQ(right.omega, -0.25);  // gap on the right -> turn right
  const Velocity left = velocity_from_offset(-56, kW, 0.5, 1.0);
  EXPECT_DOUBLE_EQ(left.v, 0.375);
  EXPECT_DOUBLE_EQ(left.omega, 0.25);
  const Velocity centre = velocity_from_offset(0, kW, 0.5, 1.0);
  EXPECT_DOUBLE_EQ(centre.v, 0.5);
  EXPECT_DOUBLE_EQ(centre.omega, 0.0);
  const Velocity edge = velocity_from_offset(112, kW, 0.5, 2.0);
  EXPECT_DOUBLE_EQ(edge.v, 0.0);
  EXPECT_DOUBLE_EQ(edge.omega, -2.0);
}

// A mask with crop in the given columns (all rows), depth 1 m everywhere.
cv::Mat crop_columns(int from, int to) {
  cv::Mat m = zeros();
  m.colRange(from, to + 1).setTo(1);
  return m;
}

TEST(RowController, GapOnTheRightTurnsRight) {
  ControllerParams p;
  RowController c(p);
  // Crop on columns [0, 149] and [200, 223]: the gap is [150, 199], right of centre.
  cv::Mat mask = crop_columns(0, 149);
  mask.colRange(200, 224).setTo(1);
  const Decision d = c.step(mask, depth_everywhere(1.0));
  ASSERT_TRUE(d.cluster);
  EXPECT_EQ(*d.cluster, (ZeroRun{150, 199}));
  EXPECT_DOUBLE_EQ(*d.d_px, 174.5 - 111.5);
  EXPECT_FALSE(d.end_of_row);
  EXPECT_LT(d.command.omega, 0);
  EXPECT_GT(d.command.v, 0);
}

TEST(RowController, NoGapStops) {
  RowController c(ControllerParams{});
  const Decision d = c.step(crop_columns(0, 223), depth_everywhere(1.0));
  EXPECT_FALSE(d.cluster);
  EXPECT_FALSE(d.d_px);
  EXPECT_EQ(d.command.v, 0.0);
  EXPECT_EQ(d.command.omega, 0.0);
}

TEST(RowController, EndOfRowStops) {
  RowController c(ControllerParams{});
  // Crop on [180, 223] only: the run [0, 179] has 180 columns > 179.2.
  const Decision d = c.step(crop_columns(180, 223), depth_everywhere(1.0));
  ASSERT_TRUE(d.cluster);
  EXPECT_EQ(*d.cluster, (ZeroRun{0, 179}));
  EXPECT_TRUE(d.end_of_row);
  EXPECT_EQ(d.command.v, 0.0);
  EXPECT_EQ(d.command.omega, 0.0);
  // One column more of crop: 179 columns, not end of row.
  RowController c2(ControllerParams{});
  EXPECT_FALSE(c2.step(crop_columns(179, 223), depth_everywhere(1.0)).end_of_row);
}

TEST(RowController, WindowOrsTheLastMasksOnly) {
  ControllerParams p;
  p.window = 2;
  RowController c(p);
  const cv::Mat depth = depth_everywhere(1.0);
  c.step(crop_columns(0, 99), depth);     // t0: crop left
  c.step(crop_columns(124, 223), depth);  // t1: crop right
  // t1 with t0 in the window: crop on both sides -> gap [100, 123].
  RowController c_check(p);
  c_check.step(crop_columns(0, 99), depth);
  EXPECT_EQ(*c_check.step(crop_columns(124, 223), depth).cluster, (ZeroRun{100, 123}));
  // t2 = empty mask; window {t1, t2}: t0 has left, so the gap is [0, 123].
  const Decision d = c.step(zeros(), depth);
  EXPECT_EQ(*d.cluster, (ZeroRun{0, 123}));
}

TEST(RowController, DepthCutUsesTheCurrentDepthOnly) {
  RowController c(ControllerParams{});  // threshold 1.5 m
  cv::Mat mask = crop_columns(0, 99);
  mask.colRange(124, 224).setTo(1);
  cv::Mat depth = depth_everywhere(1.0);
  depth.colRange(124, 224).setTo(3.0);  // the right crop is beyond the cut
  const Decision d = c.step(mask, depth);
  EXPECT_EQ(*d.cluster, (ZeroRun{100, 223}));
}

TEST(RowController, RejectsMismatchedInputs) {
  RowController c(ControllerParams{});
  EXPECT_THROW(c.step(zeros(10, 10), depth_everywhere(1.0, 10, 11)), std::invalid_argument);
  EXPECT_THROW(c.step(zeros(10, 10), zeros(10, 10)), std::invalid_argument);
}

}  // namespace
}  // namespace lavender::control
