// Segmenters whose mask is given rather than inferred: a recorded mask
// (replay of robot data) and the renderer's exact labels (the oracle, which
// tests the controller alone, with perfect perception).
#pragma once

#include <memory>

#include "lavender/perception/params.h"
#include "lavender/perception/segmenter.h"

namespace lavender::perception {

class MaskSegmenter final : public Segmenter {
 public:
  cv::Mat segment(const Frame& frame) override;  // needs frame.mask
  std::string name() const override { return "mask"; }
};

class OracleSegmenter final : public Segmenter {
 public:
  cv::Mat segment(const Frame& frame) override;  // needs frame.label
  std::string name() const override { return "oracle"; }
};

// Makes the segmenters this module owns (mask, oracle, colour). The network
// lives in its own library (nn); asking for it here throws InputError.
std::unique_ptr<Segmenter> make_basic_segmenter(const PerceptionParams& params);

}  // namespace lavender::perception
