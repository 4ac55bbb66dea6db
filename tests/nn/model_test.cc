#include "lavender/nn/model.h"

#include <fstream>

#include <gtest/gtest.h>

#include "lavender/common/error.h"
#include "lavender/nn/nn_segmenter.h"
#include "toy_data.h"

namespace lavender::nn {
namespace {

using testing::fresh_dir;

cv::Mat toy_rgb(int size, std::uint64_t seed) {
  Rng rng(seed);
  return testing::toy_frame(size, rng).rgb;
}

// Expects `fn` to throw an InputError whose message names `file` (and says `what`).
template <class Fn>
void expect_input_error_naming(Fn fn, const std::filesystem::path& file, const std::string& what = "") {
  try {
    fn();
    FAIL() << "no InputError for " << file;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(file.string() + ": " + what), std::string::npos) << e.what();
  }
}

TEST(SegmentationModel, ParameterCounts) {
  // torchvision's lraspp_mobilenet_v3_large with 21 classes has 3,221,538
  // parameters. With one class only the two 1 x 1 classifiers shrink:
  // low (40 -> 21 + bias) 861 -> 41 and high (128 -> 21 + bias) 2,709 -> 129,
  // 3,400 fewer.
  EXPECT_EQ(SegmentationModel(ModelConfig{"large", 8}).parameter_count(), 3'221'538 - 3'400);
  // Small has no torchvision counterpart; counted by hand from the paper's
  // Table 2 with the same head (low branch 24 channels at stride 8, high 576).
  EXPECT_EQ(SegmentationModel(ModelConfig{"small", 8}).parameter_count(), 1'074'874);
  // At stride 4 the low-level classifier reads 24 channels (Large) or 16
  // (Small) instead of 40 or 24; nothing else changes.
  EXPECT_EQ(SegmentationModel(ModelConfig{"large", 4}).parameter_count(), 3'221'538 - 3'400 - 16);
  EXPECT_EQ(SegmentationModel(ModelConfig{"small", 4}).parameter_count(), 1'074'874 - 8);
}

TEST(SegmentationModel, UnknownArchOrStrideIsInputError) {
  EXPECT_THROW(SegmentationModel(ModelConfig{"medium"}), InputError);
  EXPECT_THROW(SegmentationModel(ModelConfig{"small", 16}), InputError);
}

TEST(SegmentationModel, OutputHasTheInputsSize) {
  const SegmentationModel model(ModelConfig{"small"}, 1);
  for (const cv::Size size : {cv::Size(224, 224), cv::Size(160, 96), cv::Size(75, 101)}) {
    cv::Mat rgb(size, CV_8UC3, cv::Scalar(120, 80, 60));
    const cv::Mat logits = model.predict_logits(rgb);
    EXPECT_EQ(logits.type(), CV_32F);
    EXPECT_EQ(logits.size(), size);
    EXPECT_TRUE(cv::checkRange(logits));
    const cv::Mat mask = model.predict_mask(rgb);
    EXPECT_EQ(mask.type(), CV_8U);
    EXPECT_EQ(mask.size(), size);
  }
  EXPECT_THROW(model.predict_logits(cv::Mat(8, 8, CV_8UC1)), std::invalid_argument);
}

TEST(SegmentationModel, LargeForward) {
  const SegmentationModel model(ModelConfig{"large"}, 1);
  const cv::Mat logits = model.predict_logits(toy_rgb(224, 2));
  EXPECT_EQ(logits.size(), cv::Size(224, 224));
  EXPECT_TRUE(cv::checkRange(logits));
}

TEST(SegmentationModel, InitialWeightsFollowTheSeed) {
  const cv::Mat rgb = toy_rgb(96, 3);
  const cv::Mat a = SegmentationModel(ModelConfig{"small"}, 7).predict_logits(rgb);
  const cv::Mat b = SegmentationModel(ModelConfig{"small"}, 7).predict_logits(rgb);
  const cv::Mat c = SegmentationModel(ModelConfig{"small"}, 8).predict_logits(rgb);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(a, c, cv::NORM_INF), 0.0);
}

TEST(SegmentationModel, SaveLoadRoundTripIsExact) {
  const auto dir = fresh_dir("roundtrip");
  const cv::Mat rgb = toy_rgb(128, 4);
  for (const ModelConfig& config : {ModelConfig{"large", 4}, ModelConfig{"small", 4}, ModelConfig{"small", 8}}) {
    const std::string arch = config.arch + "_" + std::to_string(config.low_stride);
    const SegmentationModel model(config, 11);
    const auto file = dir / (arch + ".pt");
    model.save(file);
    const SegmentationModel loaded = SegmentationModel::load(file);
    EXPECT_EQ(loaded.config().arch, config.arch);
    EXPECT_EQ(loaded.config().low_stride, config.low_stride);
    EXPECT_EQ(loaded.parameter_count(), model.parameter_count());
    // Same machine, same kernels: bit-identical (across machines compare by IoU).
    EXPECT_EQ(cv::norm(model.predict_logits(rgb), loaded.predict_logits(rgb), cv::NORM_INF), 0.0) << arch;
  }
}

TEST(SegmentationModel, MissingOrCorruptWeightsNameTheFile) {
  const auto dir = fresh_dir("corrupt");
  const auto missing = dir / "missing.pt";
  expect_input_error_naming([&] { SegmentationModel::load(missing); }, missing, "no such file");
  expect_input_error_naming([&] { SegmentationModel::load(dir); }, dir, "is a folder, not a model file");
  const auto empty = dir / "empty.pt";
  std::ofstream(empty).close();
  expect_input_error_naming([&] { SegmentationModel::load(empty); }, empty, "the file is empty");

  const auto garbage = dir / "garbage.pt";
  std::ofstream(garbage) << "this is not a model";
  expect_input_error_naming([&] { SegmentationModel::load(garbage); }, garbage, "not a readable model file");

  const auto good = dir / "good.pt";
  SegmentationModel(ModelConfig{"small"}).save(good);
  const auto size = std::filesystem::file_size(good);
  const auto truncated = dir / "truncated.pt";
  std::filesystem::copy_file(good, truncated);
  std::filesystem::resize_file(truncated, size / 2);
  expect_input_error_naming([&] { SegmentationModel::load(truncated); }, truncated);

  // One byte changed inside a record: torch would read it (found by
  // tests/fuzz/: a changed code record crashed its importer); the CRC-32 does not match.
  const auto damaged = dir / "damaged.pt";
  std::filesystem::copy_file(good, damaged);
  {
    std::fstream f(damaged, std::ios::in | std::ios::out | std::ios::binary);
    f.seekg(static_cast<std::streamoff>(size / 2));
    const char byte = static_cast<char>(f.get());
    f.seekp(static_cast<std::streamoff>(size / 2));
    f.put(static_cast<char>(byte ^ 0x5a));
  }
  try {
    SegmentationModel::load(damaged);
    FAIL() << "no InputError for " << damaged;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(damaged.string() + ": not a readable model file (record "), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("fails its CRC-32"), std::string::npos) << e.what();
  }

  expect_input_error_naming([&] { NnSegmenter segmenter(missing); }, missing);
  expect_input_error_naming([&] { NnSegmenter segmenter(garbage); }, garbage);
}

TEST(NnSegmenter, MaskIsZeroOneOfTheFramesSize) {
  const auto dir = fresh_dir("segmenter");
  SegmentationModel(ModelConfig{"small"}, 5).save(dir / "small.pt");
  NnSegmenter segmenter(dir / "small.pt", 1);
  EXPECT_EQ(segmenter.name(), "nn");
  perception::Frame frame;
  frame.rgb = toy_rgb(224, 6);
  const cv::Mat mask = segmenter.segment(frame);
  EXPECT_EQ(mask.type(), CV_8U);
  EXPECT_EQ(mask.size(), frame.rgb.size());
  double lo = 0, hi = 0;
  cv::minMaxLoc(mask, &lo, &hi);
  EXPECT_GE(lo, 0.0);
  EXPECT_LE(hi, 1.0);
  EXPECT_THROW(segmenter.segment(perception::Frame{}), std::invalid_argument);
}

}  // namespace
}  // namespace lavender::nn
