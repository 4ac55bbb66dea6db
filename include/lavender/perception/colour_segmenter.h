// The classical baseline that needs no network: HSV thresholds for purple
// flowers and grey-green lavender foliage, then a morphological opening.
#pragma once

#include "lavender/perception/params.h"
#include "lavender/perception/segmenter.h"

namespace lavender::perception {

class ColourSegmenter final : public Segmenter {
 public:
  explicit ColourSegmenter(const ColourParams& params);
  cv::Mat segment(const Frame& frame) override;  // needs frame.rgb
  std::string name() const override { return "colour"; }

 private:
  ColourParams params_;
  cv::Mat kernel_;
};

// The crop decision for one pixel (RGB in [0, 1]); exposed for tests.
bool is_crop_colour(double r, double g, double b, const ColourParams& params);

}  // namespace lavender::perception
