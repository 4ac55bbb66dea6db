// A picture of one controller decision a person can read: the frame (RGB, or
// the mask where there is none) with the crop mask and the depth-cut mask
// tinted, the chosen gap and the frame centre marked, and the column
// histogram below with every zero run and the chosen one.
#pragma once

#include <opencv2/core.hpp>

#include "lavender/control/controller.h"

namespace lavender::replay {

// `background` is RGB (CV_8UC3) or empty; `mask` is the segmenter's 0/1 mask.
// Returns a BGR picture for io::write_bgr.
cv::Mat draw_decision(const cv::Mat& background, const cv::Mat& mask, const control::Decision& decision,
                      const control::ControllerParams& params);

// The size of draw_decision's picture for a mask of `mask_size`.
cv::Size decision_picture_size(cv::Size mask_size);

}  // namespace lavender::replay
