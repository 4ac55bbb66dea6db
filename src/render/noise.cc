// Sensor noise on a rendered frame (noise.h). Threading: reentrant.
#include "lavender/render/noise.h"

#include <algorithm>
#include <cmath>

#include <stdexcept>
#include <string>

#include "lavender/common/rng.h"
#include "vertex.h"

namespace lavender::render {

void add_depth_noise(cv::Mat& depth_m, const CameraParams& camera, std::uint64_t frame_seed) {
  const DepthNoiseParams& n = camera.depth_noise;
  if (n.sigma_at_1m_m <= 0 && n.hole_fraction <= 0) return;
  // Named streams: turning holes on does not change the Gaussian draws.
  Rng rng = Rng(frame_seed).stream("depth_noise");
  Rng holes = Rng(frame_seed).stream("depth_holes");
  const float lo = static_cast<float>(camera.depth_min_m), hi = static_cast<float>(camera.depth_max_m);
  for (int r = 0; r < depth_m.rows; ++r) {
    auto* row = depth_m.ptr<float>(r);
    for (int c = 0; c < depth_m.cols; ++c) {
      if (row[c] <= 0) continue;
      float z = row[c];
      if (n.sigma_at_1m_m > 0) z = static_cast<float>(rng.normal(z, n.sigma_at_1m_m * double(z) * z));
      if (n.hole_fraction > 0 && holes.bernoulli(n.hole_fraction)) z = 0;
      row[c] = (z >= lo && z <= hi) ? z : 0.0f;
    }
  }
}

void add_rgb_noise(cv::Mat& rgb, const CameraParams& camera, std::uint64_t frame_seed) {
  if (camera.rgb_noise <= 0) return;
  Rng rng = Rng(frame_seed).stream("rgb_noise");
  for (int r = 0; r < rgb.rows; ++r) {
    auto* row = rgb.ptr<std::uint8_t>(r);
    for (int i = 0; i < rgb.cols * 3; ++i) {
      const double v = std::round(row[i] + rng.normal(0.0, camera.rgb_noise));
      row[i] = static_cast<std::uint8_t>(std::clamp(v, 0.0, 255.0));
    }
  }
}

void apply_channel_gains(cv::Mat& rgb, const std::array<double, 3>& gains) {
  CV_Assert(rgb.type() == CV_8UC3);
  for (double g : gains) {
    if (!std::isfinite(g) || g <= 0) throw std::invalid_argument("apply_channel_gains: gain must be finite and > 0, got " + std::to_string(g));
  }
  const auto encode = [](double c) { return c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055; };
  // One table per channel: 256 decodes, not one per pixel.
  std::array<std::array<std::uint8_t, 256>, 3> lut{};
  for (int ch = 0; ch < 3; ++ch) {
    for (int v = 0; v < 256; ++v) {
      const double linear = std::min(1.0, decode_srgb(static_cast<float>(v / 255.0)) * gains[ch]);
      lut[ch][v] = static_cast<std::uint8_t>(std::clamp(std::lround(encode(linear) * 255.0), 0L, 255L));
    }
  }
  for (int r = 0; r < rgb.rows; ++r) {
    auto* row = rgb.ptr<std::uint8_t>(r);
    for (int i = 0; i < rgb.cols * 3; ++i) row[i] = lut[i % 3][row[i]];
  }
}

}  // namespace lavender::render
