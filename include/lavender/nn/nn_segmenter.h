// The network as a perception::Segmenter: the closed loop's `nn` segmenter.
#pragma once

#include <filesystem>
#include <memory>

#include "lavender/nn/model.h"
#include "lavender/perception/segmenter.h"

namespace lavender::nn {

class NnSegmenter : public perception::Segmenter {
 public:
  // Loads the weights; throws InputError naming the file when they are
  // missing or corrupt. `threads` sets torch's process-wide thread count.
  explicit NnSegmenter(const std::filesystem::path& weights, int threads = 1);
  // Shares weights loaded once between several segmenters (several runs).
  explicit NnSegmenter(std::shared_ptr<const SegmentationModel> model);

  // Needs frame.rgb (CV_8UC3, RGB); throws std::invalid_argument without it.
  cv::Mat segment(const perception::Frame& frame) override;
  std::string name() const override { return "nn"; }

  const SegmentationModel& model() const { return *model_; }

 private:
  std::shared_ptr<const SegmentationModel> model_;
};

}  // namespace lavender::nn
