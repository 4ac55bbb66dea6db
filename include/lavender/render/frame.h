// One rendered RGB-D frame with exact labels, in the project's in-memory
// image conventions (docs/conventions.md, io/images.h): row 0 at the top;
// and what a frame cost to draw.
// Threading: plain values.
#pragma once

#include <array>
#include <cstdint>

#include <opencv2/core.hpp>

namespace lavender::render {

struct RgbdFrame {
  cv::Mat rgb;      // CV_8UC3, RGB order
  cv::Mat depth_m;  // CV_32F, metres along the optical axis; 0 = no reading (sky, out of range, hole)
  cv::Mat label;    // CV_8U, a perception::Label per pixel (perception/labels.h), from geometry
};

// What one render call drew, for the budget: on llvmpipe the cost follows
// the triangles drawn.
struct RenderStats {
  std::int64_t triangles = 0;         // camera pass: terrain + plants + weeds
  std::int64_t terrain_triangles = 0; // the terrain's part of `triangles` (skirts included)
  std::int64_t shadow_triangles = 0;  // shadow-map pass
  int instances_drawn = 0;            // plants and weeds in the camera pass
  std::array<int, 5> instances_per_level{};  // of those, at the fine, medium, coarse, far and distant level
  int instances_culled = 0;           // outside the view frustum
  int terrain_chunks_drawn = 0;
  int draw_calls = 0;                 // both passes
  std::int64_t total_triangles() const { return triangles + shadow_triangles; }
};

}  // namespace lavender::render
