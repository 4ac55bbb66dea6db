// Perception settings (config keys under `perception.`): which segmenter
// turns frames into crop masks, at what resolution, and the colour
// baseline's thresholds.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "lavender/config/visit.h"
#include "lavender/external/params.h"
#include "lavender/perception/torchscript_params.h"

namespace lavender::perception {

// Thresholds of the colour baseline, in HSV with hue in degrees [0, 360) and
// saturation and value in [0, 1]. A pixel is crop when it is a flower
// (purple hue, saturated enough) or lavender foliage (grey-green: green hue
// but low saturation, unlike the saturated green of weeds and grass).
struct ColourParams {
  std::vector<double> flower_hue_deg{245, 335};       // [from, to]
  double flower_min_saturation = 0.18;
  std::vector<double> foliage_hue_deg{65, 175};       // [from, to]
  std::vector<double> foliage_saturation{0.06, 0.42}; // [min, max]
  double min_value = 0.10;  // darker pixels (deep shadow) are not judged crop
  int opening_px = 3;       // morphological opening removes speckle; 1 = off

  template <class V>
  void visit(V& v) {
    v("flower_hue_deg", flower_hue_deg, config::size_is(2));
    v("flower_min_saturation", flower_min_saturation, config::in_range(0, 1));
    v("foliage_hue_deg", foliage_hue_deg, config::size_is(2));
    v("foliage_saturation", foliage_saturation, config::size_is(2));
    v("min_value", min_value, config::in_range(0, 1));
    v("opening_px", opening_px, config::int_in_range(1, 31));
  }
  void validate(const config::Checker& c) const;
};

// The weights an empty `perception.model` means: the shipped Small model,
// found on the search path (config/search_path.h).
inline constexpr const char* kShippedModel = "assets/models/lavender_small.pt";

// perception.external: a segmenter process (docs/external.md). It gets the
// colour frame by default, and is kept per worker: a mask depends on its
// frame only.
struct ExternalSegmenterParams : external::ProcessParams {
  ExternalSegmenterParams() {
    inputs = {"rgb"};
    keep = "worker";
  }
};

struct PerceptionParams {
  // mask: recorded masks (replay only; `lavender run` refuses it in planning);
  // oracle: the renderer's exact labels; colour: the HSV baseline; nn: the
  // MobileNetV3 + LR-ASPP network; torchscript: any TorchScript model
  // (perception.torchscript.*, docs/torchscript.md); external: a process of
  // the user's (perception.external.*, docs/external.md).
  std::string segmenter = "nn";  // as in the paper
  int width = 224;   // the network's and the controller's input size
  int height = 224;
  std::string model;  // nn weights file; empty = kShippedModel
  ColourParams colour;
  // Absent unless given, so that the settings of runs of other segmenters
  // stay as they were.
  std::optional<TorchScriptParams> torchscript;
  std::optional<ExternalSegmenterParams> external;

  template <class V>
  void visit(V& v) {
    v("segmenter", segmenter, config::one_of({"mask", "oracle", "colour", "nn", "torchscript", "external"}));
    v("width", width, config::int_in_range(8, 4096));
    v("height", height, config::int_in_range(8, 4096));
    v("model", model);
    v("colour", colour);
    v("torchscript", torchscript);
    v("external", external);
  }
  void validate(const config::Checker& c) const;  // torchscript and external need their blocks
};

}  // namespace lavender::perception
