// Per-pixel class labels written by the renderer (exact, from geometry, not
// estimated from colour) and stored as 8-bit PNG.
#pragma once

#include <cstdint>

namespace lavender::render {

enum class Label : std::uint8_t {
  kSky = 0,
  kSoil = 1,
  kLavender = 2,
  kWeed = 3,
  kOther = 4,  // the robot, props, anything else
};

inline constexpr int kLabelCount = 5;

}  // namespace lavender::render
