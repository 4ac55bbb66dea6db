// Segmenters turn a camera frame into a crop mask (1 = lavender, 0 = not).
// Implementations: the colour threshold baseline (colour_segmenter.h), a
// mask read from a file or from the renderer's exact labels (oracle), and
// the MobileNetV3 + LR-ASPP network (nn).
#pragma once

#include <string>

#include <opencv2/core.hpp>

namespace lavender::perception {

// What a segmenter may look at. Every field is optional for the caller;
// each segmenter says which it needs and throws std::invalid_argument
// when that one is missing.
struct Frame {
  cv::Mat rgb;     // CV_8UC3, RGB order
  cv::Mat depth_m; // CV_32F, metres, 0 = no reading
  cv::Mat label;   // CV_8U class labels from the renderer (perception/labels.h)
  cv::Mat mask;    // CV_8U recorded mask, nonzero = crop
};

class Segmenter {
 public:
  virtual ~Segmenter() = default;
  // Returns a CV_8U 0/1 mask of the frame's size.
  virtual cv::Mat segment(const Frame& frame) = 0;
  virtual std::string name() const = 0;
};

}  // namespace lavender::perception
