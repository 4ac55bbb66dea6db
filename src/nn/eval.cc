#include "lavender/nn/eval.h"

#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <sstream>

#include <opencv2/imgproc.hpp>

#include "lavender/io/images.h"

namespace lavender::nn {
namespace {

double ratio(std::int64_t num, std::int64_t den) {
  return den == 0 ? std::numeric_limits<double>::quiet_NaN() : static_cast<double>(num) / static_cast<double>(den);
}

std::string cell(double v) {
  if (std::isnan(v)) return "   n/a";
  char buf[16];
  std::snprintf(buf, sizeof buf, "%6.4f", v);
  return buf;
}

void row(std::ostringstream& out, const std::string& group, const PixelCounts& c) {
  char name[48];
  std::snprintf(name, sizeof name, "%-32s", group.c_str());
  out << name << " " << cell(c.iou()) << "  " << cell(c.precision()) << "  " << cell(c.recall()) << "  " << c.frames
      << "\n";
}

cv::Mat mask_to_bgr(const cv::Mat& mask) {
  cv::Mat gray = mask != 0, bgr;
  cv::cvtColor(gray, bgr, cv::COLOR_GRAY2BGR);
  return bgr;
}

}  // namespace

void PixelCounts::add(const cv::Mat& truth, const cv::Mat& pred) {
  CV_Assert(truth.type() == CV_8U && pred.type() == CV_8U && truth.size() == pred.size());
  for (int r = 0; r < truth.rows; ++r) {
    const std::uint8_t* t = truth.ptr<std::uint8_t>(r);
    const std::uint8_t* p = pred.ptr<std::uint8_t>(r);
    for (int c = 0; c < truth.cols; ++c) {
      const bool tv = t[c] != 0, pv = p[c] != 0;
      tp += tv && pv;
      fp += !tv && pv;
      fn += tv && !pv;
      tn += !tv && !pv;
    }
  }
  ++frames;
}

double PixelCounts::iou() const { return ratio(tp, tp + fp + fn); }
double PixelCounts::precision() const { return ratio(tp, tp + fp); }
double PixelCounts::recall() const { return ratio(tp, tp + fn); }

namespace {

EvalReport evaluate_masks(const std::function<cv::Mat(const cv::Mat&)>& predict, const Dataset& data,
                          const EvalOptions& options) {
  EvalReport report;
  const int n = static_cast<int>(data.frames.size());
  const int pictures = options.pictures_dir.empty() ? 0 : std::min(options.pictures, n);
  for (int i = 0; i < n; ++i) {
    const FrameRecord& f = data.frames[i];
    const LoadedFrame frame = load_frame(f);
    const cv::Mat pred = predict(frame.rgb);
    PixelCounts one;
    one.add(frame.mask, pred);
    const auto merge = [&one](PixelCounts& into) {
      into.tp += one.tp, into.fp += one.fp, into.fn += one.fn, into.tn += one.tn, into.frames += 1;
    };
    merge(report.overall);
    for (const auto& [key, value] : f.conditions) merge(report.by_condition[key][value]);
    // Pictures spread evenly over the frames (frame i is picked when the
    // running count of pictures steps up).
    if (pictures > 0 && (static_cast<long>(i) * pictures) / n != (static_cast<long>(i + 1) * pictures) / n) {
      io::write_bgr(options.pictures_dir / (f.id + "_compare.png"), side_by_side(frame.rgb, frame.mask, pred));
    }
  }
  return report;
}

}  // namespace

EvalReport evaluate(const SegmentationModel& model, const Dataset& data, const EvalOptions& options) {
  return evaluate_masks([&model](const cv::Mat& rgb) { return model.predict_mask(rgb); }, data, options);
}

EvalReport evaluate(perception::Segmenter& segmenter, const Dataset& data, const EvalOptions& options) {
  return evaluate_masks(
      [&segmenter](const cv::Mat& rgb) {
        perception::Frame frame;
        frame.rgb = rgb;
        return segmenter.segment(frame);
      },
      data, options);
}

std::string format_report(const EvalReport& report) {
  std::ostringstream out;
  out << "group                               IoU  precision  recall  frames\n";
  row(out, "overall", report.overall);
  for (const auto& [key, values] : report.by_condition) {
    for (const auto& [value, counts] : values) row(out, key + "=" + value, counts);
  }
  return out.str();
}

cv::Mat side_by_side(const cv::Mat& rgb, const cv::Mat& truth, const cv::Mat& pred) {
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  cv::Mat out;
  cv::hconcat(std::vector<cv::Mat>{bgr, mask_to_bgr(truth), mask_to_bgr(pred)}, out);
  return out;
}

}  // namespace lavender::nn
