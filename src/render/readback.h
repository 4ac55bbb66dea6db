// The CPU side of the readback: the framebuffer's rows, which GL gives
// bottom-up, into the frame's images, top-down (frame.h), with window depth
// decoded to metres. Private to src/render/; no GL.
// Threading: pure functions.
#pragma once

#include <cstdint>

namespace lavender::render {

// What decoding a window depth takes: the projection's planes and the
// camera's valid range, in metres.
struct DepthDecode {
  double near = 0, far = 0;
  double min_m = 0, max_m = 0;
};

// `n` window depths as metres along the optical axis: depth_from_window()
// (projection.h) where that lies within [min_m, max_m], else 0; the same
// bits as that function, in a loop without branches that the compiler
// vectorises (half the time of a pixel-by-pixel decode).
void decode_depth_row(const float* window, int n, const DepthDecode& decode, float* metres);

// `n` RGBA pixels as RGB.
void rgba_row_to_rgb(const std::uint8_t* rgba, int n, std::uint8_t* rgb);

}  // namespace lavender::render
