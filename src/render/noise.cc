// Sensor noise on a rendered frame (noise.h). Threading: reentrant.
#include "lavender/render/noise.h"

#include <algorithm>
#include <cmath>

#include "lavender/common/rng.h"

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

}  // namespace lavender::render
