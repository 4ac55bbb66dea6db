// The per-pixel classes of a scene: what the renderer writes as exact labels
// (from geometry, not estimated from colour), what the oracle segmenter reads,
// and what label images on disk hold (8-bit PNG).
#pragma once

#include <cstdint>

namespace lavender::perception {

enum class Label : std::uint8_t {
  kSky = 0,
  kSoil = 1,
  kLavender = 2,
  kWeed = 3,
  kOther = 4,  // the robot, props, anything else
};

inline constexpr int kLabelCount = 5;

}  // namespace lavender::perception
