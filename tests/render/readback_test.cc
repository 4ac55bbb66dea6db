// The readback's conversions (src/render/readback.h).
#include "../../src/render/readback.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "../../src/render/projection.h"

namespace lavender::render {
namespace {

// The decode pixel by pixel, as the readback did it before it was vectorised.
float reference_decode(float window, const DepthDecode& d) {
  const double z = depth_from_window(window, d.near, d.far);
  return (z >= d.min_m && z <= d.max_m) ? static_cast<float>(z) : 0.0f;
}

std::uint32_t bits(float f) {
  std::uint32_t b;
  std::memcpy(&b, &f, sizeof b);
  return b;
}

TEST(Readback, DecodesDepthToTheSameBitsAsThePixelByPixelDecode) {
  const CameraParams camera;
  const DepthDecode d{near_plane_m(camera), 300.0, camera.depth_min_m, camera.depth_max_m};
  // Every window depth the range's ends map to and their neighbours, the far
  // plane, nothing drawn, and many in between (odd length: the tail too).
  std::vector<float> window = {0.0f, 1.0f, std::nextafter(1.0f, 0.0f), 0.5f};
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> in(0.0f, 1.0f);
  for (int i = 0; i < 20001; ++i) window.push_back(in(rng));
  for (double m : {d.min_m, d.max_m}) {
    const float at = static_cast<float>((d.far + d.near - 2 * d.near * d.far / m) / (d.far - d.near) / 2 + 0.5);
    float w = std::nextafter(at, 0.0f);
    for (int k = 0; k < 3; ++k, w = std::nextafter(w, 1.0f)) window.push_back(w);
  }
  std::vector<float> metres(window.size(), -1.0f);
  decode_depth_row(window.data(), static_cast<int>(window.size()), d, metres.data());
  int valid = 0;
  for (std::size_t i = 0; i < window.size(); ++i) {
    ASSERT_EQ(bits(metres[i]), bits(reference_decode(window[i], d))) << "window depth " << window[i];
    valid += metres[i] > 0;
  }
  EXPECT_EQ(bits(metres[1]), bits(0.0f));  // the far plane: +0, no reading
  EXPECT_GT(valid, 1000);                  // the range is exercised, not only its outside
}

TEST(Readback, DropsAlpha) {
  const std::vector<std::uint8_t> rgba = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12};
  std::vector<std::uint8_t> rgb(9, 0);
  rgba_row_to_rgb(rgba.data(), 3, rgb.data());
  EXPECT_EQ(rgb, (std::vector<std::uint8_t>{1, 2, 3, 5, 6, 7, 9, 10, 11}));
}

}  // namespace
}  // namespace lavender::render
