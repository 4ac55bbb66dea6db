#include "lavender/perception/colour_segmenter.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace lavender::perception {
namespace {

// Hue interval [from, to] in degrees; from > to wraps through 0.
bool hue_in(double h, const std::vector<double>& range) {
  return range[0] <= range[1] ? (h >= range[0] && h <= range[1]) : (h >= range[0] || h <= range[1]);
}

}  // namespace

void ColourParams::validate(const config::Checker& c) const {
  if (foliage_saturation[0] > foliage_saturation[1]) {
    c.fail("foliage_saturation", "must be [min, max] with min <= max", foliage_saturation);
  }
  for (double h : flower_hue_deg) {
    if (h < 0 || h > 360) c.fail("flower_hue_deg", "must hold hues in [0, 360]", flower_hue_deg);
  }
  for (double h : foliage_hue_deg) {
    if (h < 0 || h > 360) c.fail("foliage_hue_deg", "must hold hues in [0, 360]", foliage_hue_deg);
  }
}

bool is_crop_colour(double r, double g, double b, const ColourParams& p) {
  const double max = std::max({r, g, b});
  const double min = std::min({r, g, b});
  const double v = max;
  if (v < p.min_value) return false;
  const double chroma = max - min;
  const double s = max > 0 ? chroma / max : 0.0;
  if (chroma <= 0) return false;  // grey: no hue
  double h;
  if (max == r) {
    h = 60.0 * std::fmod((g - b) / chroma + 6.0, 6.0);
  } else if (max == g) {
    h = 60.0 * ((b - r) / chroma + 2.0);
  } else {
    h = 60.0 * ((r - g) / chroma + 4.0);
  }
  const bool flower = hue_in(h, p.flower_hue_deg) && s >= p.flower_min_saturation;
  const bool foliage = hue_in(h, p.foliage_hue_deg) && s >= p.foliage_saturation[0] &&
                       s <= p.foliage_saturation[1];
  return flower || foliage;
}

ColourSegmenter::ColourSegmenter(const ColourParams& params) : params_(params) {
  kernel_ = cv::getStructuringElement(cv::MORPH_RECT, {params.opening_px, params.opening_px});
}

cv::Mat ColourSegmenter::segment(const Frame& frame) {
  if (frame.rgb.empty() || frame.rgb.type() != CV_8UC3) {
    throw std::invalid_argument("colour segmenter needs an 8-bit RGB frame");
  }
  // The decision depends only on the 8-bit colour: a lookup table would be
  // 16 M entries, while computing per pixel costs well under a millisecond.
  cv::Mat mask(frame.rgb.size(), CV_8UC1);
  for (int i = 0; i < mask.rows; ++i) {
    const auto* px = frame.rgb.ptr<cv::Vec3b>(i);
    auto* out = mask.ptr<std::uint8_t>(i);
    for (int j = 0; j < mask.cols; ++j) {
      out[j] = is_crop_colour(px[j][0] / 255.0, px[j][1] / 255.0, px[j][2] / 255.0, params_) ? 1 : 0;
    }
  }
  if (params_.opening_px > 1) cv::morphologyEx(mask, mask, cv::MORPH_OPEN, kernel_);
  return mask;
}

}  // namespace lavender::perception
