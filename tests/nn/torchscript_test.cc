// The torchscript segmenter: the colour baseline as a TorchScript model
// gives its masks pixel for pixel; the input contract (size, resize,
// normalisation, channel order); the output forms (logits, probability,
// logit); and every refusal of a model that does not fit, before any frame.
#include "lavender/nn/torchscript_segmenter.h"

#include <fstream>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "lavender/common/error.h"
#include "lavender/common/rng.h"
#include "lavender/nn/model.h"
#include "lavender/nn/segmenters.h"
#include "lavender/perception/colour_segmenter.h"
#include "toy_data.h"
#include "torchscript_models.h"

namespace lavender::nn {
namespace {

using testing::colour_model_source;
using testing::fresh_dir;
using testing::save_model;

perception::TorchScriptParams params_for(const std::filesystem::path& model) {
  perception::TorchScriptParams p;
  p.model = model.string();
  return p;
}

perception::Frame frame_of(const cv::Mat& rgb) {
  perception::Frame f;
  f.rgb = rgb;
  return f;
}

cv::Mat noise(int rows, int cols, std::uint64_t seed) {
  Rng rng(seed);
  cv::Mat rgb(rows, cols, CV_8UC3);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      for (int k = 0; k < 3; ++k) rgb.at<cv::Vec3b>(r, c)[k] = static_cast<std::uint8_t>(rng.uniform_int(0, 255));
    }
  }
  return rgb;
}

void expect_same_mask(const cv::Mat& a, const cv::Mat& b, const std::string& what) {
  ASSERT_EQ(a.type(), CV_8U) << what;
  ASSERT_EQ(b.type(), CV_8U) << what;
  ASSERT_EQ(a.size(), b.size()) << what;
  EXPECT_EQ(cv::countNonZero(a != b), 0) << what;
}

// The target: a TorchScript model made from a built-in segmenter gives its
// masks exactly, on frames with every kind of colour.
TEST(TorchScriptSegmenter, TheColourBaselineAsTorchScriptGivesItsMasksPixelForPixel) {
  const auto dir = fresh_dir("ts_colour");
  for (int opening : {1, 3, 5}) {
    perception::ColourParams colour;
    colour.opening_px = opening;
    const auto file = save_model(dir, "colour" + std::to_string(opening) + ".pt", colour_model_source(colour));
    TorchScriptSegmenter ts(params_for(file), {224, 224});
    EXPECT_EQ(ts.output_channels(), 2);
    perception::ColourSegmenter builtin(colour);
    Rng rng(7);
    for (int i = 0; i < 4; ++i) {
      const cv::Mat toy = testing::toy_frame(224, rng).rgb;
      expect_same_mask(ts.segment(frame_of(toy)), builtin.segment(frame_of(toy)), "toy frame " + std::to_string(i));
      const cv::Mat random = noise(224, 224, 100 + i);
      const cv::Mat expected = builtin.segment(frame_of(random));
      if (opening == 1) {
        EXPECT_GT(cv::countNonZero(expected), 1000);
      }
      expect_same_mask(ts.segment(frame_of(random)), expected, "noise frame " + std::to_string(i));
    }
  }
  // Thresholds that wrap through 0 as well.
  perception::ColourParams wrapped;
  wrapped.flower_hue_deg = {300, 20};
  const auto file = save_model(dir, "wrapped.pt", colour_model_source(wrapped));
  TorchScriptSegmenter ts(params_for(file), {224, 224});
  perception::ColourSegmenter builtin(wrapped);
  const cv::Mat random = noise(224, 224, 5);
  expect_same_mask(ts.segment(frame_of(random)), builtin.segment(frame_of(random)), "wrapped hues");
}

// Input = (v / 255 - mean) / std, channels in the configured order: a model
// that passes channel 0 through as a probability shows what it was fed.
TEST(TorchScriptSegmenter, InputIsNormalisedInTheConfiguredChannelOrder) {
  const auto dir = fresh_dir("ts_input");
  const auto first = save_model(dir, "first.pt", "def forward(self, x):\n    return x[:, 0:1]\n");
  cv::Mat rgb(8, 8, CV_8UC3, cv::Scalar(200, 10, 90));  // R 200, G 10, B 90
  rgb(cv::Rect(0, 0, 4, 8)).setTo(cv::Scalar(60, 10, 220));

  perception::TorchScriptParams p = params_for(first);  // R / 255 > 0.5: the right half
  p.output = "probability";
  cv::Mat mask = TorchScriptSegmenter(p, {8, 8}).segment(frame_of(rgb));
  EXPECT_EQ(cv::countNonZero(mask(cv::Rect(0, 0, 4, 8))), 0);
  EXPECT_EQ(cv::countNonZero(mask(cv::Rect(4, 0, 4, 8))), 32);

  p.channels = "bgr";  // channel 0 is B now: B / 255 > 0.5 on the left half
  mask = TorchScriptSegmenter(p, {8, 8}).segment(frame_of(rgb));
  EXPECT_EQ(cv::countNonZero(mask(cv::Rect(0, 0, 4, 8))), 32);
  EXPECT_EQ(cv::countNonZero(mask(cv::Rect(4, 0, 4, 8))), 0);

  // mean and std in the tensor's channel order: (90 / 255 - 0.3) / 0.1 = 0.53 > 0.5,
  // (220 / 255 - 0.3) / 0.1 = 5.6 > 0.5: both halves; with mean 0.32, 0.33 < 0.5.
  p.mean = {0.3, 0, 0};
  p.std = {0.1, 1, 1};
  EXPECT_EQ(cv::countNonZero(TorchScriptSegmenter(p, {8, 8}).segment(frame_of(rgb))), 64);
  p.mean = {0.32, 0, 0};
  EXPECT_EQ(cv::countNonZero(TorchScriptSegmenter(p, {8, 8}).segment(frame_of(rgb))), 32);
}

// A frame of another size is resized to the input's (bilinear), the mask
// back to the frame's (nearest).
TEST(TorchScriptSegmenter, FramesAreResizedToTheInputAndMasksBack) {
  const auto dir = fresh_dir("ts_resize");
  const auto file = save_model(dir, "first.pt", "def forward(self, x):\n    return x[:, 0:1]\n");
  perception::TorchScriptParams p = params_for(file);
  p.output = "probability";
  TorchScriptSegmenter ts(p, {16, 12});
  EXPECT_EQ(ts.input_size(), cv::Size(16, 12));
  const cv::Mat rgb = noise(30, 40, 3);
  const cv::Mat mask = ts.segment(frame_of(rgb));
  cv::Mat small, expected;
  cv::resize(rgb, small, {16, 12}, 0, 0, cv::INTER_LINEAR);
  std::vector<cv::Mat> planes;
  cv::split(small, planes);
  cv::resize(planes[0] > 127, expected, rgb.size(), 0, 0, cv::INTER_NEAREST);  // v / 255 > 0.5 <=> v >= 128
  expect_same_mask(mask, expected / 255, "resized");
}

TEST(TorchScriptSegmenter, LogitsGiveTheArgmaxAgainstTheCropClass) {
  const auto dir = fresh_dir("ts_logits");
  // Three classes: the channels themselves; the brightest one wins, the
  // lowest class of equal ones (as torch.argmax).
  const auto file = save_model(dir, "rgb.pt", "def forward(self, x):\n    return x * 1.0\n");
  cv::Mat rgb(1, 4, CV_8UC3);
  rgb.at<cv::Vec3b>(0, 0) = {200, 10, 10};
  rgb.at<cv::Vec3b>(0, 1) = {10, 200, 10};
  rgb.at<cv::Vec3b>(0, 2) = {10, 10, 200};
  rgb.at<cv::Vec3b>(0, 3) = {50, 50, 50};
  perception::TorchScriptParams p = params_for(file);
  for (int crop = 0; crop < 3; ++crop) {
    p.crop_class = crop;
    TorchScriptSegmenter ts(p, {4, 1});
    EXPECT_EQ(ts.output_channels(), 3);
    const cv::Mat mask = ts.segment(frame_of(rgb));
    for (int c = 0; c < 4; ++c) EXPECT_EQ(mask.at<std::uint8_t>(0, c), c == crop || (c == 3 && crop == 0) ? 1 : 0) << crop << c;
  }
  // torchvision's segmentation models return {"out": logits, "aux": ...}.
  const auto dict = save_model(dir, "dict.pt", "def forward(self, x):\n    return {'out': x * 1.0, 'aux': x[:, 0:1]}\n");
  p.model = dict.string();
  p.crop_class = 2;
  EXPECT_EQ(cv::countNonZero(TorchScriptSegmenter(p, {4, 1}).segment(frame_of(rgb))), 1);
}

TEST(TorchScriptSegmenter, OneChannelIsAProbabilityOrALogitAgainstTheThreshold) {
  const auto dir = fresh_dir("ts_single");
  cv::Mat rgb(1, 256, CV_8UC3);
  for (int c = 0; c < 256; ++c) rgb.at<cv::Vec3b>(0, c) = cv::Vec3b(static_cast<std::uint8_t>(c), 0, 0);
  // probability R / 255 > 0.8: R >= 205.
  perception::TorchScriptParams p = params_for(save_model(dir, "p.pt", "def forward(self, x):\n    return x[:, 0:1]\n"));
  p.output = "probability";
  p.threshold = 0.8;
  EXPECT_EQ(cv::countNonZero(TorchScriptSegmenter(p, {256, 1}).segment(frame_of(rgb))), 256 - 205);
  // logit 10 R / 255 - 5: > 0 (threshold 0.5) from R = 128; > ln 4 (threshold
  // 0.8: sigmoid > 0.8) from R / 255 > 0.6386, R = 163.
  p = params_for(save_model(dir, "l.pt", "def forward(self, x):\n    return x[:, 0:1] * 10.0 - 5.0\n"));
  p.output = "logit";
  EXPECT_EQ(cv::countNonZero(TorchScriptSegmenter(p, {256, 1}).segment(frame_of(rgb))), 256 - 128);
  p.threshold = 0.8;
  EXPECT_EQ(cv::countNonZero(TorchScriptSegmenter(p, {256, 1}).segment(frame_of(rgb))), 256 - 163);
}

// The refusal's message: the key, the file, what was expected, what came.
void expect_refused(const perception::TorchScriptParams& p, cv::Size input, const std::vector<std::string>& parts) {
  try {
    TorchScriptSegmenter ts(p, input);
    ADD_FAILURE() << p.model << ": accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    for (const auto& part : parts) EXPECT_NE(what.find(part), std::string::npos) << "'" << part << "' in: " << what;
  }
}

TEST(TorchScriptSegmenter, OutputsThatDoNotFitAreRefusedSayingWhatWasExpectedAndGot) {
  const auto dir = fresh_dir("ts_refused");
  const auto model = [&](const std::string& name, const std::string& body) {
    return params_for(save_model(dir, name, "def forward(self, x):\n" + body));
  };
  const cv::Size in{32, 24};
  expect_refused(model("one.pt", "    return x[:, 0:1]\n"), in,
                 {"perception.torchscript.output: ", "one.pt", "expected class logits (1, C, 24, 32) with C >= 2",
                  "got (1, 1, 24, 32)", "output probability or logit"});
  perception::TorchScriptParams p = model("three.pt", "    return x * 1.0\n");
  p.output = "probability";
  expect_refused(p, in, {"perception.torchscript.output: ", "expected one channel for output probability, (1, 1, 24, 32)",
                         "got (1, 3, 24, 32)", "output logits"});
  p = model("two.pt", "    return x[:, 0:2]\n");
  p.crop_class = 2;
  expect_refused(p, in, {"perception.torchscript.crop_class: ", "two.pt", "expected a class of the output's 2 (0 to 1), got 2"});
  expect_refused(model("rank.pt", "    return x[0]\n"), in,
                 {"perception.torchscript.output: ", "expected an output of shape (1, C, 24, 32)", "got (3, 24, 32)"});
  expect_refused(model("small.pt", "    return x[:, 0:2, ::2, ::2]\n"), in,
                 {"perception.torchscript.output: ", "got (1, 2, 12, 16)", "upsample to the input's size"});
  expect_refused(model("int.pt", "    return (x > 0.5).long()[:, 0:2]\n"), in,
                 {"perception.torchscript.output: ", "expected a floating-point output, got Long"});
  expect_refused(model("tuple.pt", "    return (x, x)\n"), in,
                 {"perception.torchscript.output: ", "expected a tensor (1, C, 24, 32)", "got a Tuple"});
  expect_refused(model("dict.pt", "    return {'aux': x}\n"), in,
                 {"perception.torchscript.output: ", "got a dict without a tensor under \"out\""});
  // A model made for another input size raises on this one.
  expect_refused(model("fixed.pt", "    return x.view(1, 3, 100, 100)[:, 0:2]\n"), in,
                 {"perception.torchscript.model: ", "fixed.pt", "expected forward() to take a float32 tensor (1, 3, 24, 32)",
                  "but it raised", "shape '[1, 3, 100, 100]' is invalid"});
  // It fits at its own size.
  EXPECT_NO_THROW(TorchScriptSegmenter(model("fixed2.pt", "    return x.view(1, 3, 100, 100)[:, 0:2]\n"), {100, 100}));
}

TEST(TorchScriptSegmenter, FilesThatAreNoTorchScriptModelAreRefused) {
  const auto dir = fresh_dir("ts_files");
  std::ofstream(dir / "text.pt") << "def forward(self, x): return x\n";
  expect_refused(params_for(dir / "text.pt"), {8, 8},
                 {"perception.torchscript.model: ", "text.pt", "expected a TorchScript model (torch.jit.save's zip archive)",
                  "not a zip archive, as torch.jit.save writes: it is a text file"});
  std::ofstream(dir / "empty.pt").close();
  expect_refused(params_for(dir / "empty.pt"), {8, 8}, {"perception.torchscript.model: ", "empty.pt", "empty"});
  expect_refused(params_for(dir / "missing.pt"), {8, 8}, {"perception.torchscript.model: ", "missing.pt"});
  expect_refused(params_for(dir), {8, 8}, {"perception.torchscript.model: ", "is a folder"});
  // A model file of lavender train is a zip torch reads, but no TorchScript module.
  SegmentationModel(ModelConfig{"small", 8}).save(dir / "nn.pt");
  expect_refused(params_for(dir / "nn.pt"), {8, 8}, {"perception.torchscript.model: ", "nn.pt", "expected a module with a forward method, got one without"});
  // A damaged record fails its CRC-32 before torch reads it.
  const auto good = save_model(dir, "good.pt", "def forward(self, x):\n    return x[:, 0:2]\n");
  std::string bytes;
  {
    std::ifstream in(good, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  const auto at = bytes.find("forward");
  ASSERT_NE(at, std::string::npos);
  bytes[at] = 'F';
  std::ofstream(dir / "damaged.pt", std::ios::binary) << bytes;
  expect_refused(params_for(dir / "damaged.pt"), {8, 8}, {"perception.torchscript.model: ", "damaged.pt", "CRC-32"});
}

// make_segmenter finds the model as a command-line path and takes the
// input size from perception.width / height unless the model's own is set.
TEST(TorchScriptSegmenter, MakeSegmenterBuildsItFromThePerceptionSettings) {
  const auto dir = fresh_dir("ts_make");
  const auto file = save_model(dir, "first.pt", "def forward(self, x):\n    return x[:, 0:1]\n");
  perception::PerceptionParams p;
  p.segmenter = "torchscript";
  p.width = 40;
  p.height = 30;
  p.torchscript = params_for(file);
  p.torchscript->output = "probability";
  auto seg = make_segmenter(p);
  EXPECT_EQ(seg->name(), "torchscript");
  EXPECT_EQ(dynamic_cast<TorchScriptSegmenter&>(*seg).input_size(), cv::Size(40, 30));
  p.torchscript->width = 20;
  p.torchscript->height = 10;
  EXPECT_EQ(dynamic_cast<TorchScriptSegmenter&>(*make_segmenter(p)).input_size(), cv::Size(20, 10));
  p.torchscript->model = (dir / "nope.pt").string();
  try {
    make_segmenter(p);
    ADD_FAILURE() << "a missing model was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("perception.torchscript.model: no such TorchScript model file"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace lavender::nn
