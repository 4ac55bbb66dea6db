// The colour baseline: the per-pixel HSV rule on hand-computed colours, then
// the whole segmenter on a synthetic image (channel order, opening, output).
#include "lavender/perception/colour_segmenter.h"

#include <stdexcept>

#include <gtest/gtest.h>

namespace lavender::perception {
namespace {

// Defaults: flower hue [245, 335] deg with s >= 0.18; foliage hue [65, 175]
// deg with s in [0.06, 0.42]; value >= 0.10. Hue and saturation by hand:
// h from the largest channel, s = (max - min) / max.
TEST(IsCropColour, PurpleFlowerIsCrop) {
  // max b 0.7, min g 0.2: s 0.71, h = 60 * ((r - g) / 0.5 + 4) = 276.
  EXPECT_TRUE(is_crop_colour(0.5, 0.2, 0.7, ColourParams{}));
}

TEST(IsCropColour, GreyGreenFoliageIsCropSaturatedGreenIsNot) {
  // (0.5, 0.6, 0.5): h 120, s 0.17 -> foliage. (0.2, 0.8, 0.2): h 120, s 0.75 -> a weed.
  EXPECT_TRUE(is_crop_colour(0.5, 0.6, 0.5, ColourParams{}));
  EXPECT_FALSE(is_crop_colour(0.2, 0.8, 0.2, ColourParams{}));
}

TEST(IsCropColour, SoilGreyAndDarkAreNot) {
  EXPECT_FALSE(is_crop_colour(0.5, 0.35, 0.2, ColourParams{}));   // brown: h 30
  EXPECT_FALSE(is_crop_colour(0.5, 0.5, 0.5, ColourParams{}));    // grey: no hue
  EXPECT_FALSE(is_crop_colour(0.05, 0.02, 0.08, ColourParams{})); // purple, but v 0.08 < 0.10
  EXPECT_FALSE(is_crop_colour(0.2, 0.2, 0.8, ColourParams{}));    // blue: h 240 < 245
}

TEST(IsCropColour, HueRangeMayWrapThroughZero) {
  // Red (0.8, 0.1, 0.1): h 0, s 0.875. Not a flower by default; it is with [300, 20].
  EXPECT_FALSE(is_crop_colour(0.8, 0.1, 0.1, ColourParams{}));
  ColourParams wrapped;
  wrapped.flower_hue_deg = {300, 20};
  EXPECT_TRUE(is_crop_colour(0.8, 0.1, 0.1, wrapped));
  EXPECT_FALSE(is_crop_colour(0.5, 0.2, 0.7, wrapped));  // 276 lies outside [300, 360] and [0, 20]
}

// A 12 x 12 soil image with a 4 x 4 flower block at rows and columns 2..5
// and one flower pixel alone at (9, 9).
cv::Mat synthetic_rgb() {
  cv::Mat rgb(12, 12, CV_8UC3, cv::Scalar(128, 89, 51));  // brown soil, RGB order
  // RGB (90, 60, 200): h 253, a flower. Read as BGR it would be (200, 60, 90):
  // h 347, not crop, so this block also checks the channel order.
  rgb(cv::Rect(2, 2, 4, 4)).setTo(cv::Scalar(90, 60, 200));
  rgb.at<cv::Vec3b>(9, 9) = cv::Vec3b(90, 60, 200);
  return rgb;
}

TEST(ColourSegmenter, OpeningKeepsTheBlockAndDropsTheSpeck) {
  ASSERT_TRUE(is_crop_colour(90 / 255.0, 60 / 255.0, 200 / 255.0, ColourParams{}));
  ASSERT_FALSE(is_crop_colour(200 / 255.0, 60 / 255.0, 90 / 255.0, ColourParams{}));  // the same bytes as BGR
  ColourSegmenter seg{ColourParams{}};  // opening_px 3
  Frame frame;
  frame.rgb = synthetic_rgb();
  const cv::Mat mask = seg.segment(frame);
  ASSERT_EQ(mask.type(), CV_8UC1);
  ASSERT_EQ(mask.size(), frame.rgb.size());
  EXPECT_EQ(cv::countNonZero(mask), 16);
  EXPECT_EQ(cv::countNonZero(mask(cv::Rect(2, 2, 4, 4))), 16);
  EXPECT_EQ(mask.at<std::uint8_t>(2, 2), 1);  // 0/1, not 0/255
  EXPECT_EQ(mask.at<std::uint8_t>(9, 9), 0);
}

TEST(ColourSegmenter, OpeningOfOneIsOff) {
  ColourParams p;
  p.opening_px = 1;
  ColourSegmenter seg{p};
  Frame frame;
  frame.rgb = synthetic_rgb();
  const cv::Mat mask = seg.segment(frame);
  EXPECT_EQ(cv::countNonZero(mask), 17);
  EXPECT_EQ(mask.at<std::uint8_t>(9, 9), 1);
}

TEST(ColourSegmenter, NeedsAnEightBitRgbFrame) {
  ColourSegmenter seg{ColourParams{}};
  EXPECT_THROW(seg.segment(Frame{}), std::invalid_argument);
  Frame grey;
  grey.rgb = cv::Mat::zeros(4, 4, CV_8UC1);
  EXPECT_THROW(seg.segment(grey), std::invalid_argument);
  EXPECT_EQ(seg.name(), "colour");
}

}  // namespace
}  // namespace lavender::perception
