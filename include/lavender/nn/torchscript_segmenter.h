// Any TorchScript model as a perception::Segmenter: the closed loop's
// `torchscript` segmenter. The contract (docs/torchscript.md): a float32
// NCHW input (1, 3, height, width) of (rgb / 255 - mean) / std in the
// configured channel order; an output tensor (or a dict whose "out" is one,
// as torchvision's segmentation models return) of shape (1, C, height,
// width): class logits (C >= 2, mask = argmax == crop_class) or one
// channel (a probability or a logit against the threshold). Torch stays
// behind this interface; only src/nn/ sees it.
#pragma once

#include <memory>

#include <opencv2/core.hpp>

#include "lavender/perception/segmenter.h"
#include "lavender/perception/torchscript_params.h"

namespace lavender::nn {

class TorchScriptSegmenter : public perception::Segmenter {
 public:
  // Loads params.model (a path as found: no search here) onto the CPU in
  // eval mode and checks it against the contract with one forward on a zero
  // input of `input`'s size. Throws InputError naming the file and the key
  // (perception.torchscript.*), what was expected and what the model gave,
  // for a file that is missing or not a TorchScript model, a model that
  // raises on the input, or an output that does not fit. `threads` sets
  // torch's process-wide thread count.
  TorchScriptSegmenter(const perception::TorchScriptParams& params, cv::Size input, int threads = 1);
  ~TorchScriptSegmenter() override;

  // Needs frame.rgb (CV_8UC3, RGB); throws std::invalid_argument without it.
  // Returns a CV_8U 0/1 mask of the frame's size.
  cv::Mat segment(const perception::Frame& frame) override;
  std::string name() const override { return "torchscript"; }

  cv::Size input_size() const;
  int output_channels() const;  // C, as the contract check found it

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace lavender::nn
