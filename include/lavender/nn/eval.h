// Scoring a segmentation model on a dataset folder: IoU, precision and recall
// of the crop class, pooled over all pixels of all frames (not a mean of
// per-frame scores), overall and per condition value from index.jsonl.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>

#include <opencv2/core.hpp>

#include "lavender/nn/dataset.h"
#include "lavender/nn/model.h"
#include "lavender/perception/segmenter.h"

namespace lavender::nn {

struct PixelCounts {
  std::int64_t tp = 0, fp = 0, fn = 0, tn = 0;
  int frames = 0;

  // Adds one frame: `truth` and `pred` CV_8U of the same size, nonzero = crop.
  void add(const cv::Mat& truth, const cv::Mat& pred);
  // NaN when undefined (nothing predicted and nothing true).
  double iou() const;
  double precision() const;
  double recall() const;
};

struct EvalReport {
  PixelCounts overall;
  // condition name -> value -> counts, e.g. by_condition["lighting"]["low_sun"].
  std::map<std::string, std::map<std::string, PixelCounts>> by_condition;
};

struct EvalOptions {
  std::filesystem::path pictures_dir;  // empty: no pictures
  int pictures = 6;                    // side-by-side pictures, spread evenly over the frames
};

EvalReport evaluate(const SegmentationModel& model, const Dataset& data, const EvalOptions& options = {});
// The same for any segmenter that reads the frame's RGB (nn, torchscript, colour).
EvalReport evaluate(perception::Segmenter& segmenter, const Dataset& data, const EvalOptions& options = {});

// A plain-text table of the report, one row per group.
std::string format_report(const EvalReport& report);

// RGB | truth | prediction, side by side, in BGR order for io::write_bgr.
cv::Mat side_by_side(const cv::Mat& rgb, const cv::Mat& truth, const cv::Mat& pred);

}  // namespace lavender::nn
