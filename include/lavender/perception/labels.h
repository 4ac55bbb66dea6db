// Per-pixel class labels: what the renderer writes for each pixel (exact,
// from geometry, not estimated from colour), what the oracle segmenter reads,
// and what label PNGs store (8-bit). A plain enum with no dependencies, so
// that the renderer (which writes them) and perception (which reads them)
// share it without either depending on the other's heavy parts.
// Threading: constants only.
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
