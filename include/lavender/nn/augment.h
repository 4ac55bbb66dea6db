// Training-time augmentations, as in the paper: random crop (resized back),
// horizontal flip, grayscale and colour jitter. Pure functions of the input
// and a seeded generator, so a training run is reproducible.
#pragma once

#include <opencv2/core.hpp>

#include "lavender/common/rng.h"
#include "lavender/config/visit.h"

namespace lavender::nn {

struct AugmentParams {
  bool enabled = true;
  double crop_min_scale = 0.6;  // a crop keeps at least this share of the area
  double flip_p = 0.5;          // horizontal flip probability
  double grayscale_p = 0.1;     // probability of replacing colour by luminance
  double brightness = 0.3;      // multiplier drawn from [1 - b, 1 + b]
  double contrast = 0.3;        // contrast factor drawn from [1 - c, 1 + c]
  double saturation = 0.3;      // saturation factor drawn from [1 - s, 1 + s]
  // Hue shift drawn from [-h, h] of a full turn. Small: lavender's purple is
  // its strongest cue, and a half-turn shift would make it green.
  double hue = 0.03;

  template <class V>
  void visit(V& v) {
    v("enabled", enabled);
    v("crop_min_scale", crop_min_scale, config::in_range(0.05, 1));
    v("flip_p", flip_p, config::in_range(0, 1));
    v("grayscale_p", grayscale_p, config::in_range(0, 1));
    v("brightness", brightness, config::in_range(0, 1));
    v("contrast", contrast, config::in_range(0, 1));
    v("saturation", saturation, config::in_range(0, 1));
    v("hue", hue, config::in_range(0, 0.5));
  }
};

// Augments one frame in place: `rgb` CV_8UC3 (RGB), `mask` CV_8U of the same
// size. Geometric changes apply to both, colour changes to the RGB only.
// Sizes are kept.
void augment(cv::Mat& rgb, cv::Mat& mask, const AugmentParams& params, Rng& rng);

}  // namespace lavender::nn
