// The `torchscript` segmenter's settings (config keys under
// `perception.torchscript.`): which TorchScript file, and the contract its
// input and output follow (docs/torchscript.md).
#pragma once

#include <string>
#include <vector>

#include "lavender/config/visit.h"

namespace lavender::perception {

struct TorchScriptParams {
  // A file written by torch.jit.save (or torch::jit::Module::save); found
  // like perception.model: the scenario's folder, then the search path.
  std::string model;
  // The model's input size; 0 = perception.width / perception.height. A
  // frame of another size is resized to it (bilinear, cv::INTER_LINEAR) and
  // the mask back to the frame's size (nearest).
  int width = 0;
  int height = 0;
  // Input = (rgb / 255 - mean) / std per channel, in the channel order below.
  std::vector<double> mean{0, 0, 0};
  std::vector<double> std{1, 1, 1};
  std::string channels = "rgb";  // the input tensor's channel order: rgb or bgr
  // logits: C >= 2 class scores, mask = (argmax == crop_class);
  // probability: one channel, mask = (value > threshold);
  // logit: one channel before a sigmoid, mask = (value > ln(t / (1 - t))),
  // i.e. sigmoid(value) > threshold: the default 0.5 is value > 0.
  std::string output = "logits";
  int crop_class = 1;
  double threshold = 0.5;  // a probability, for the one-channel forms

  template <class V>
  void visit(V& v) {
    v("model", model);
    v("width", width, config::int_in_range(0, 4096));
    v("height", height, config::int_in_range(0, 4096));
    v("mean", mean, config::size_is(3));
    v("std", std, config::size_is(3));
    v("channels", channels, config::one_of({"rgb", "bgr"}));
    v("output", output, config::one_of({"logits", "probability", "logit"}));
    v("crop_class", crop_class, config::int_at_least(0));
    v("threshold", threshold, config::in_open_range(0, 1));
  }
  void validate(const config::Checker& c) const;

  // The model's input size for a perception size.
  int input_width(int perception_width) const { return width > 0 ? width : perception_width; }
  int input_height(int perception_height) const { return height > 0 ? height : perception_height; }
};

}  // namespace lavender::perception
