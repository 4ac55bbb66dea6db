// The segmentation network: a MobileNetV3 backbone (Large or Small) with an
// LR-ASPP head and one logit per pixel (crop vs. not crop), written with
// libtorch. Torch stays behind this plain interface; only src/nn/ sees it.
//
// Inference folds batch norm into the convolutions and prepacks them for
// XNNPACK (dilated ones run with oneDNN), normalises the image channels-last
// in one pass, runs under torch's inference mode and upsamples the logits
// with OpenCV: 2x faster than torch's own kernels for these small layers.
// XNNPACK runs on the calling thread; set_threads() spreads torch's other
// operators. Creating or loading a
// model sets two glibc malloc thresholds for the whole process (activation
// buffers would otherwise be returned to the system and faulted in again on
// every frame, which made inference 2.7x slower on 2-core virtual
// machines); the thread count is process-wide too.
//
// Threading: predict_* may be called from several threads on one model;
// training (train.h) must have the model to itself.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

#include <opencv2/core.hpp>

#include "lavender/config/visit.h"

namespace lavender::nn {

struct ModelConfig {
  std::string arch = "large";  // backbone: "large" (MobileNetV3-Large) or "small" (MobileNetV3-Small)
  // Stride of the LR-ASPP low-level branch, and so of the logits before the
  // final upsampling: 8 as in the LR-ASPP paper, or 4, which resolves the
  // thin flower spikes and stems (a 2-pixel spike is a quarter of an 8 x 8
  // cell) for a few per cent more inference time.
  int low_stride = 4;

  template <class V>
  void visit(V& v) {
    v("arch", arch, config::one_of({"large", "small"}));
    v("low_stride", low_stride, config::int_one_of({4, 8}));
  }
};

// Sets torch's intra-op thread count for the whole process (torch's own
// default on these machines is 1). Throws std::invalid_argument if n < 1.
void set_threads(int n);
int threads();

class SegmentationModel {
 public:
  // A freshly initialised model; weights drawn from `seed` only.
  // Throws InputError for an unknown arch.
  explicit SegmentationModel(const ModelConfig& config, std::uint64_t seed = 0);
  ~SegmentationModel();
  SegmentationModel(SegmentationModel&&) noexcept;
  SegmentationModel& operator=(SegmentationModel&&) noexcept;

  // Throws InputError naming the file when it is missing, unreadable or not
  // a model written by save().
  static SegmentationModel load(const std::filesystem::path& file);
  // Written atomically (temporary file, then rename).
  void save(const std::filesystem::path& file) const;

  const ModelConfig& config() const;
  std::int64_t parameter_count() const;  // trainable parameters (batch-norm statistics excluded)

  // `rgb` is CV_8UC3 in RGB order, any size (224 x 224 is the trained one).
  // Returns CV_32F logits of the same size; > 0 means crop.
  cv::Mat predict_logits(const cv::Mat& rgb) const;
  // Returns a CV_8U 0/1 mask of the same size (logit > 0).
  cv::Mat predict_mask(const cv::Mat& rgb) const;

  // The torch side (src/nn/net.h); for the trainer, not for users.
  struct Impl;
  Impl& impl() const { return *impl_; }

 private:
  explicit SegmentationModel(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace lavender::nn
