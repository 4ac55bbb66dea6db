// The inference path (batch norm folded, convolutions prepacked for XNNPACK,
// the final upsampling by OpenCV) against the network's plain torch forward,
// on the shipped weights. Includes torch (src/nn/net.h) for the reference.
#include "../../src/nn/net.h"

#include <thread>

#include <gtest/gtest.h>

#include "toy_data.h"

namespace lavender::nn {
namespace {

SegmentationModel shipped(const std::string& arch) {
  return SegmentationModel::load(std::string(LAVENDER_SOURCE_DIR) + "/assets/models/lavender_" + arch + ".pt");
}

// Purple blobs (crop) on brown noise; not square, so that the upsampling's
// scale differs along the two axes.
cv::Mat frame(int rows, int cols, std::uint64_t seed) {
  Rng rng(seed);
  cv::Mat rgb;
  cv::resize(testing::toy_frame(std::max(rows, cols), rng).rgb, rgb, cv::Size(cols, rows), 0, 0, cv::INTER_AREA);
  return rgb;
}

// The network's output through its training-time forward (batch norm in
// eval mode, not folded; torch's upsampling). Only before the model's first
// prediction, which folds batch norm for good.
cv::Mat reference_logits(const SegmentationModel& model, const cv::Mat& rgb) {
  torch::NoGradGuard no_grad;
  detail::LrasppNet& net = model.impl().net;
  net->eval();
  const torch::Tensor out = net->forward(to_input({&rgb})).contiguous();
  net->train();
  return cv::Mat(rgb.rows, rgb.cols, CV_32F, out.data_ptr<float>()).clone();
}

bool same_bytes(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() &&
         std::equal(a.datastart, a.dataend, b.datastart, b.dataend);
}

class Inference : public ::testing::TestWithParam<const char*> {};

TEST_P(Inference, MatchesTheTorchForwardOnTheShippedWeights) {
  const SegmentationModel model = shipped(GetParam());
  const std::vector<cv::Mat> frames = {frame(224, 224, 11), frame(131, 173, 12)};
  std::vector<cv::Mat> references;  // all before the first prediction folds batch norm
  for (const cv::Mat& rgb : frames) references.push_back(reference_logits(model, rgb));
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const cv::Mat &rgb = frames[i], &expected = references[i];
    const cv::Size size = rgb.size();
    const cv::Mat logits = model.predict_logits(rgb);
    ASSERT_EQ(logits.size(), rgb.size());
    double scale = 0, error = 0;
    cv::minMaxLoc(cv::abs(expected), nullptr, &scale);
    cv::minMaxLoc(cv::abs(logits - expected), nullptr, &error);
    // Folding and other kernels reorder float arithmetic only: agreement to
    // ~1e-4 of the output's scale after 50-odd layers (measured: 2e-5 of 12).
    EXPECT_LT(error, 1e-4 * scale) << size << " scale " << scale;
    // Only pixels within that error of the boundary may change side.
    const cv::Mat mask = model.predict_mask(rgb);
    const int crop = cv::countNonZero(expected > 0);
    EXPECT_GT(crop, static_cast<int>(rgb.total() / 20)) << "the frame should have crop to segment";
    EXPECT_LE(cv::countNonZero(mask != (expected > 0) / 255), static_cast<int>(rgb.total() / 1000)) << size;
  }
}

TEST_P(Inference, IsDeterministic) {
  const cv::Mat rgb = frame(224, 224, 12);
  const SegmentationModel model = shipped(GetParam());
  const cv::Mat first = model.predict_logits(rgb);
  EXPECT_TRUE(same_bytes(model.predict_logits(rgb), first));
  EXPECT_TRUE(same_bytes(shipped(GetParam()).predict_logits(rgb), first));
  set_threads(2);
  EXPECT_TRUE(same_bytes(model.predict_logits(rgb), first)) << "the thread count changes the result";
  set_threads(1);
}

// XNNPACK's packed operators hold per-call state; torch locks them, which
// this relies on.
TEST_P(Inference, ConcurrentCallsGiveTheSameResults) {
  const SegmentationModel model = shipped(GetParam());
  const cv::Mat a = frame(224, 224, 13), b = frame(224, 224, 14);
  const cv::Mat expected_a = model.predict_logits(a), expected_b = model.predict_logits(b);
  bool same_a = true, same_b = true;
  std::thread other([&] {
    for (int i = 0; i < 20; ++i) same_a = same_bytes(model.predict_logits(a), expected_a) && same_a;
  });
  for (int i = 0; i < 20; ++i) same_b = same_bytes(model.predict_logits(b), expected_b) && same_b;
  other.join();
  EXPECT_TRUE(same_a);
  EXPECT_TRUE(same_b);
}

INSTANTIATE_TEST_SUITE_P(LargeAndSmall, Inference, ::testing::Values("large", "small"),
                         [](const ::testing::TestParamInfo<const char*>& info) { return std::string(info.param); });

}  // namespace
}  // namespace lavender::nn
