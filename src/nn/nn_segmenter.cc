#include "lavender/nn/nn_segmenter.h"

#include <stdexcept>

namespace lavender::nn {

NnSegmenter::NnSegmenter(const std::filesystem::path& weights, int threads)
    : model_(std::make_shared<const SegmentationModel>(SegmentationModel::load(weights))) {
  set_threads(threads);
}

NnSegmenter::NnSegmenter(std::shared_ptr<const SegmentationModel> model) : model_(std::move(model)) {
  if (!model_) throw std::invalid_argument("NnSegmenter: no model");
}

cv::Mat NnSegmenter::segment(const perception::Frame& frame) {
  if (frame.rgb.empty()) throw std::invalid_argument("nn segmenter: needs the frame's RGB image");
  return model_->predict_mask(frame.rgb);
}

}  // namespace lavender::nn
