#include "lavender/perception/label_segmenters.h"

#include <stdexcept>

#include "lavender/common/error.h"
#include "lavender/perception/colour_segmenter.h"
#include "lavender/perception/labels.h"

namespace lavender::perception {

cv::Mat MaskSegmenter::segment(const Frame& frame) {
  if (frame.mask.empty() || frame.mask.type() != CV_8UC1) {
    throw std::invalid_argument("mask segmenter needs an 8-bit recorded mask");
  }
  cv::Mat out = frame.mask != 0;
  return out / 255;
}

cv::Mat OracleSegmenter::segment(const Frame& frame) {
  if (frame.label.empty() || frame.label.type() != CV_8UC1) {
    throw std::invalid_argument("oracle segmenter needs the renderer's label image");
  }
  cv::Mat out = frame.label == static_cast<int>(perception::Label::kLavender);
  return out / 255;
}

std::unique_ptr<Segmenter> make_basic_segmenter(const PerceptionParams& params) {
  if (params.segmenter == "mask") return std::make_unique<MaskSegmenter>();
  if (params.segmenter == "oracle") return std::make_unique<OracleSegmenter>();
  if (params.segmenter == "colour") return std::make_unique<ColourSegmenter>(params.colour);
  throw InputError("perception.segmenter: " + params.segmenter + " is not available here");
}

}  // namespace lavender::perception
