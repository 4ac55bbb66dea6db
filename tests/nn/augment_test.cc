#include "lavender/nn/augment.h"

#include <gtest/gtest.h>

#include "toy_data.h"

namespace lavender::nn {
namespace {

testing::ToyFrame frame() {
  Rng rng(9);
  return testing::toy_frame(64, rng);
}

TEST(Augment, SameSeedSameResultSizesKept) {
  auto a = frame(), b = frame();
  Rng ra(1), rb(1);
  augment(a.rgb, a.mask, AugmentParams{}, ra);
  augment(b.rgb, b.mask, AugmentParams{}, rb);
  EXPECT_EQ(cv::norm(a.rgb, b.rgb, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(a.mask, b.mask, cv::NORM_INF), 0.0);
  EXPECT_EQ(a.rgb.size(), cv::Size(64, 64));
  EXPECT_EQ(a.mask.type(), CV_8U);
}

TEST(Augment, DisabledChangesNothing) {
  auto a = frame();
  const auto original = frame();
  AugmentParams p;
  p.enabled = false;
  Rng rng(1);
  augment(a.rgb, a.mask, p, rng);
  EXPECT_EQ(cv::norm(a.rgb, original.rgb, cv::NORM_INF), 0.0);
}

// With only the flip on, the mask is the exact mirror and colours are kept
// up to the float round trip.
TEST(Augment, FlipMirrorsImageAndMaskTogether) {
  auto a = frame();
  const auto original = frame();
  AugmentParams p;
  p.crop_min_scale = 1.0;
  p.flip_p = 1.0;
  p.grayscale_p = p.brightness = p.contrast = p.saturation = p.hue = 0.0;
  Rng rng(1);
  augment(a.rgb, a.mask, p, rng);
  cv::Mat mirrored_mask, mirrored_rgb;
  cv::flip(original.mask, mirrored_mask, 1);
  cv::flip(original.rgb, mirrored_rgb, 1);
  EXPECT_EQ(cv::norm(a.mask, mirrored_mask, cv::NORM_INF), 0.0);
  EXPECT_LE(cv::norm(a.rgb, mirrored_rgb, cv::NORM_INF), 1.0);
}

TEST(Augment, GrayscaleHasEqualChannels) {
  auto a = frame();
  AugmentParams p;
  p.grayscale_p = 1.0;
  Rng rng(2);
  augment(a.rgb, a.mask, p, rng);
  std::vector<cv::Mat> ch;
  cv::split(a.rgb, ch);
  EXPECT_EQ(cv::norm(ch[0], ch[1], cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(ch[1], ch[2], cv::NORM_INF), 0.0);
}

}  // namespace
}  // namespace lavender::nn
