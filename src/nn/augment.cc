#include "lavender/nn/augment.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace lavender::nn {
namespace {

// Luminance (ITU-R BT.601), as torchvision's grayscale uses.
cv::Mat luminance(const cv::Mat& rgb32) {
  cv::Mat gray;
  cv::cvtColor(rgb32, gray, cv::COLOR_RGB2GRAY);
  return gray;
}

void random_crop(cv::Mat& rgb, cv::Mat& mask, double min_scale, Rng& rng) {
  const double area = static_cast<double>(rgb.rows) * rgb.cols;
  const double scale = rng.uniform(min_scale, 1.0);
  const double aspect = std::exp(rng.uniform(std::log(3.0 / 4.0), std::log(4.0 / 3.0)));
  const int w = std::clamp(static_cast<int>(std::lround(std::sqrt(scale * area * aspect))), 1, rgb.cols);
  const int h = std::clamp(static_cast<int>(std::lround(std::sqrt(scale * area / aspect))), 1, rgb.rows);
  const int x = rng.uniform_int(0, rgb.cols - w);
  const int y = rng.uniform_int(0, rgb.rows - h);
  const cv::Rect roi(x, y, w, h);
  cv::Mat r, m;
  cv::resize(rgb(roi), r, rgb.size(), 0, 0, cv::INTER_LINEAR);
  cv::resize(mask(roi), m, mask.size(), 0, 0, cv::INTER_NEAREST);
  rgb = r;
  mask = m;
}

// Clamps every channel to [0, 1] (threshold works per element on any channel count).
void clamp01(cv::Mat& img) {
  cv::threshold(img, img, 1.0, 1.0, cv::THRESH_TRUNC);
  cv::threshold(img, img, 0.0, 0.0, cv::THRESH_TOZERO);
}

}  // namespace

void augment(cv::Mat& rgb, cv::Mat& mask, const AugmentParams& p, Rng& rng) {
  if (!p.enabled) return;
  CV_Assert(rgb.type() == CV_8UC3 && mask.type() == CV_8U && rgb.size() == mask.size());
  // The colour draws happen whether or not they change anything, so that
  // turning one option off does not shift the others' draws.
  const bool crop = p.crop_min_scale < 1.0;
  const double u_flip = rng.uniform(), u_gray = rng.uniform();
  const double brightness = rng.uniform(1 - p.brightness, 1 + p.brightness);
  const double contrast = rng.uniform(1 - p.contrast, 1 + p.contrast);
  const double saturation = rng.uniform(1 - p.saturation, 1 + p.saturation);
  const double hue = rng.uniform(-p.hue, p.hue);

  if (crop) random_crop(rgb, mask, p.crop_min_scale, rng);
  if (u_flip < p.flip_p) {
    cv::flip(rgb, rgb, 1);
    cv::flip(mask, mask, 1);
  }

  cv::Mat img;
  rgb.convertTo(img, CV_32FC3, 1.0 / 255.0);
  img *= brightness;
  clamp01(img);
  const double mean = cv::mean(luminance(img))[0];
  img = (img - cv::Scalar::all(mean)) * contrast + cv::Scalar::all(mean);
  clamp01(img);
  {
    cv::Mat gray3;
    cv::cvtColor(luminance(img), gray3, cv::COLOR_GRAY2RGB);
    img = gray3 + (img - gray3) * saturation;
    clamp01(img);
  }
  if (hue != 0.0) {
    cv::Mat hsv;
    cv::cvtColor(img, hsv, cv::COLOR_RGB2HSV);  // float: H in [0, 360)
    for (int r = 0; r < hsv.rows; ++r) {
      auto* px = hsv.ptr<cv::Vec3f>(r);
      for (int c = 0; c < hsv.cols; ++c) {
        float h = px[c][0] + static_cast<float>(hue * 360.0);
        px[c][0] = h < 0 ? h + 360.0f : (h >= 360.0f ? h - 360.0f : h);
      }
    }
    cv::cvtColor(hsv, img, cv::COLOR_HSV2RGB);
  }
  if (u_gray < p.grayscale_p) cv::cvtColor(luminance(img), img, cv::COLOR_GRAY2RGB);
  img.convertTo(rgb, CV_8UC3, 255.0);
}

}  // namespace lavender::nn
