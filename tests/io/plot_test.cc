// io/plot.h: tick choice and labels by hand, and the drawing's layout.
#include "lavender/io/plot.h"

#include <limits>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

namespace lavender::io {
namespace {

TEST(NiceTicks, OneTwoFiveSteps) {
  EXPECT_EQ(nice_ticks(0, 8.3, 4), (std::vector<double>{0, 2, 4, 6, 8}));  // 8.3 / 4 = 2.1 -> 2
  EXPECT_EQ(nice_ticks(0, 8.3, 6).size(), 9u);                                // 1.38 -> 1
  EXPECT_EQ(nice_ticks(0.1, 0.32, 5), (std::vector<double>{0.1, 0.15, 0.2, 0.25, 0.3}));
  EXPECT_EQ(nice_ticks(-0.13, 0.13, 5), (std::vector<double>{-0.1, -0.05, 0, 0.05, 0.1}));
  EXPECT_EQ(nice_ticks(3, 37, 4), (std::vector<double>{10, 20, 30}));
  EXPECT_TRUE(nice_ticks(1, 1).empty());
  EXPECT_TRUE(nice_ticks(0, std::numeric_limits<double>::infinity()).empty());
}

TEST(TickLabel, DecimalsFollowTheStep) {
  EXPECT_EQ(tick_label(0.15, 0.05), "0.15");
  EXPECT_EQ(tick_label(14, 2), "14");
  EXPECT_EQ(tick_label(0.3, 0.1), "0.3");
  EXPECT_EQ(tick_label(-1e-17, 0.1), "0.0");  // never "-0.0"
  EXPECT_EQ(tick_label(-0.2, 0.1), "-0.2");
}

TEST(Plot, AreaHeightSetsThePictureHeight) {
  Plot p(800, 300);
  p.title("t").area_height(123);
  const cv::Rect a = p.area();
  EXPECT_EQ(a.height, 123);
  const cv::Mat img = p.render();
  EXPECT_EQ(img.cols, 800);
  EXPECT_GT(img.rows, a.y + a.height);
  // The frame of the data area lies where area() says.
  EXPECT_EQ(img.at<cv::Vec3b>(a.y + a.height - 1, a.x + 5), cv::Vec3b(0, 0, 0));
  EXPECT_EQ(img.at<cv::Vec3b>(a.y, a.x + a.width - 1), cv::Vec3b(0, 0, 0));
}

TEST(Plot, SeriesAreClippedToTheDataArea) {
  Plot p(400, 300);
  p.x_range(0, 1).y_range(0, 1).legend(LegendPlace::kNone);
  p.line({-5, 5}, {0.5, 0.5}, {colour::kRed, 3, false});
  const cv::Mat img = p.render();
  const cv::Rect a = p.area();
  cv::Mat red;
  cv::inRange(img, cv::Scalar(0, 0, 180), cv::Scalar(80, 80, 255), red);
  EXPECT_GT(cv::countNonZero(red(a)), a.width);  // across the whole area, 3 px thick
  EXPECT_EQ(cv::countNonZero(red) , cv::countNonZero(red(a)));
}

// Long y tick labels (a sweep's RMSE in tenths of a millimetre) widen the
// left margin instead of running off the picture's edge.
TEST(Plot, LongYTickLabelsFitBesideTheAxis) {
  Plot narrow(800, 400), wide(800, 400);
  narrow.ylabel("y").y_range(0, 1).line({0, 1}, {0, 1}, {colour::kRed, 1, false});
  wide.ylabel("RMSE [m]").y_range(0.02340, 0.02352).line({0, 1}, {0.02340, 0.02352}, {colour::kRed, 1, false});
  EXPECT_EQ(narrow.area().x, 80);
  EXPECT_GT(wide.area().x, 80);
  // Nothing but the axis title in the left 30 columns: the labels start right of it.
  const cv::Mat img = wide.render();
  const cv::Rect a = wide.area();
  cv::Mat dark;
  cv::inRange(img(cv::Rect(26, a.y, 4, a.height)), cv::Scalar(0, 0, 0), cv::Scalar(120, 120, 120), dark);
  EXPECT_EQ(cv::countNonZero(dark), 0);
}

TEST(Plot, DashedLinesHaveGaps) {
  Plot solid(400, 200), dashed(400, 200);
  for (Plot* p : {&solid, &dashed}) p->x_range(0, 1).y_range(0, 1).legend(LegendPlace::kNone);
  solid.line({0, 1}, {0.5, 0.5}, {colour::kBlue, 1, false});
  dashed.line({0, 1}, {0.5, 0.5}, {colour::kBlue, 1, true});
  auto blue = [](const cv::Mat& img) {
    cv::Mat m;
    cv::inRange(img, cv::Scalar(150, 40, 0), cv::Scalar(255, 140, 80), m);
    return cv::countNonZero(m);
  };
  const int s = blue(solid.render()), d = blue(dashed.render());
  EXPECT_LT(d, 0.8 * s);  // 8 on, 5 off: about 62 %
  EXPECT_GT(d, 0.4 * s);
}

TEST(Plot, MismatchedSeriesThrow) {
  Plot p(400, 300);
  EXPECT_THROW(p.line({1, 2}, {1}, {}), std::invalid_argument);
  EXPECT_THROW(p.circles({1}, {1}, {}, colour::kGreen, 0.5), std::invalid_argument);
  EXPECT_THROW(Plot(10, 10), std::invalid_argument);
}

}  // namespace
}  // namespace lavender::io
