// The torch side of the segmentation network (private to src/nn/; every file
// including this pays torch's compile cost, so only model.cc and train.cc do).
//
// MobileNetV3 (Howard et al. 2019) with the LR-ASPP segmentation head, laid
// out as torchvision's lraspp_mobilenet_v3_large: a dilated last stage
// (output stride 16), the low-level branch taken at stride 8, a 128-channel
// 1 x 1 branch gated by a global-pooled sigmoid, one logit per pixel.
#pragma once

#include <array>
#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <torch/torch.h>

#include "lavender/nn/model.h"

namespace lavender::nn::detail {

enum class Act { kNone, kRelu, kHardswish };

// A convolution prepacked for XNNPACK (torch's prepacked::conv2d_clamp_*
// operators), for inference: weights reordered once, NHWC activations, ReLU
// fused as a clamp. Empty until packed, and where torch lacks XNNPACK.
class PackedConv {
 public:
  PackedConv() = default;
  PackedConv(const torch::Tensor& weight, const torch::Tensor& bias, int stride, int padding, int dilation,
             int groups, bool relu);
  // x: channels-last float input; returns the channels-last output. Safe
  // from several threads.
  torch::Tensor run(const torch::Tensor& x) const;
  explicit operator bool() const { return packed_ != nullptr; }

 private:
  struct Packed {
    c10::IValue context;  // torch.classes.xnnpack.Conv2dOpContext
    // An XNNPACK operator is set up with each call's buffers, then run: one
    // call at a time (not every torch version locks it).
    std::mutex mutex;
  };
  std::shared_ptr<Packed> packed_;
};

// Packs one of the network's plain 1 x 1 convolutions (conv1x1() in
// model.cc: stride 1, no padding), optionally followed by a ReLU.
PackedConv pack_1x1(const torch::nn::Conv2d& conv, bool relu = false);

// Convolution + batch norm + activation. After fuse(), one convolution with
// the batch norm folded in (inference only; unfuse() before training again).
class ConvBnImpl : public torch::nn::Module {
 public:
  ConvBnImpl(int in, int out, int kernel, int stride, int dilation, int groups, Act act);
  torch::Tensor forward(const torch::Tensor& x);
  void fuse();
  void unfuse();

 private:
  torch::nn::Conv2d conv_{nullptr};
  torch::nn::BatchNorm2d bn_{nullptr};
  Act act_;
  int stride_, padding_, dilation_, groups_;
  bool fused_ = false;
  torch::Tensor fused_weight_, fused_bias_;  // not registered: never saved
  PackedConv packed_;                        // the folded convolution, when XNNPACK is the faster one
};
TORCH_MODULE(ConvBn);

class SqueezeExciteImpl : public torch::nn::Module {
 public:
  SqueezeExciteImpl(int channels, int squeezed);
  torch::Tensor forward(const torch::Tensor& x);
  void fuse();
  void unfuse();

 private:
  torch::nn::Conv2d fc1_{nullptr}, fc2_{nullptr};
  PackedConv fc1_packed_, fc2_packed_;  // after fuse()
};
TORCH_MODULE(SqueezeExcite);

// One row of the MobileNetV3 tables: input, kernel, expanded and output
// channels, squeeze-excite, activation, stride, dilation.
struct BlockSpec {
  int in, kernel, expanded, out;
  bool se;
  Act act;
  int stride, dilation;
};

class InvertedResidualImpl : public torch::nn::Module {
 public:
  explicit InvertedResidualImpl(const BlockSpec& spec);
  torch::Tensor forward(const torch::Tensor& x);

 private:
  ConvBn expand_{nullptr}, depthwise_{nullptr}, project_{nullptr};
  SqueezeExcite se_{nullptr};
  bool residual_;
};
TORCH_MODULE(InvertedResidual);

class LrasppNetImpl : public torch::nn::Module {
 public:
  LrasppNetImpl(const std::string& arch, int low_stride);
  // x: N x 3 x H x W floats in [0, 1] (RGB), ideally channels-last.
  // Returns N x 1 x H x W logits.
  torch::Tensor forward(const torch::Tensor& x);
  // The logits before the final upsampling (at the low-level branch's
  // stride) from a normalised channels-last input (normalised_input()).
  torch::Tensor low_logits(const torch::Tensor& x);
  // One CV_8UC3 RGB frame converted and normalised in one pass, for
  // inference: 1 x 3 x H x W channels-last, in memory that XNNPACK reads
  // without a copy.
  torch::Tensor normalised_input(const cv::Mat& rgb) const;
  // Folds batch norm and prepacks the convolutions for inference, or undoes it.
  void set_fused(bool fused);

 private:
  ConvBn stem_{nullptr}, last_{nullptr};
  std::vector<InvertedResidual> blocks_;
  int low_block_ = 0;  // index in blocks_ whose output feeds the low-level branch
  ConvBn head_cbr_{nullptr};
  torch::nn::Conv2d head_scale_{nullptr}, low_classifier_{nullptr}, high_classifier_{nullptr};
  PackedConv head_scale_packed_, low_classifier_packed_, high_classifier_packed_;  // after set_fused(true)
  torch::Tensor mean_, inv_std_;  // input normalisation, not registered
  std::array<float, 3> input_scale_{}, input_offset_{};  // the same for normalised_input()
};
TORCH_MODULE(LrasppNet);

}  // namespace lavender::nn::detail

namespace lavender::nn {

struct SegmentationModel::Impl {
  ModelConfig config;
  detail::LrasppNet net{nullptr};

  // Inference needs eval mode and folded batch norm; training the opposite.
  // Switching is guarded so that predictions from several threads are safe.
  void prepare_inference();
  void prepare_training();

  std::mutex mutex;
  bool inference_ready = false;
};

// The model's input tensor for a batch of RGB frames (CV_8UC3, same size):
// N x 3 x H x W floats in [0, 1], channels-last.
torch::Tensor to_input(const std::vector<const cv::Mat*>& rgb);

// Archives on disk (the model, the training checkpoint). Saving is atomic
// (temporary file, then rename) and creates the folder; loading checks the
// file first (io::check_input_file) and turns torch's refusal into an
// InputError "<file>: not a readable <what> (corrupt or truncated?)".
void save_archive(torch::serialize::OutputArchive& archive, const std::filesystem::path& file);
void load_archive(torch::serialize::InputArchive& archive, const std::filesystem::path& file, const std::string& what);

}  // namespace lavender::nn
