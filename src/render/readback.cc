// The readback's conversions (readback.h). No GL.
// Threading: pure functions.
#include "readback.h"

#include <bit>

namespace lavender::render {

void decode_depth_row(const float* window, int n, const DepthDecode& d, float* metres) {
  // depth_from_window()'s terms, grouped as it groups them: the same bits.
  const double num = 2 * d.near * d.far, sum = d.far + d.near, diff = d.far - d.near;
  for (int i = 0; i < n; ++i) {
    const double w = window[i];
    const double z = num / (sum - (2 * w - 1) * diff);
    // A window depth of 1 is the far plane: nothing drawn. The tests are
    // combined with & and applied as a bit mask (+0 where one fails), not
    // branched on, so that the loop vectorises.
    const bool valid = (w < 1.0) & (z >= d.min_m) & (z <= d.max_m);
    const std::uint32_t keep = -static_cast<std::uint32_t>(valid);
    metres[i] = std::bit_cast<float>(std::bit_cast<std::uint32_t>(static_cast<float>(z)) & keep);
  }
}

void rgba_row_to_rgb(const std::uint8_t* rgba, int n, std::uint8_t* rgb) {
  for (int c = 0; c < n; ++c) {
    rgb[3 * c] = rgba[4 * c];
    rgb[3 * c + 1] = rgba[4 * c + 1];
    rgb[3 * c + 2] = rgba[4 * c + 2];
  }
}

}  // namespace lavender::render
