// The torchscript segmenter through the program: on rendered frames, in a
// closed-loop run and in eval-seg the colour baseline as a TorchScript
// model does what the baseline does; a model that does not fit stops
// `lavender run` at exit status 2 before any run, with nothing written.
#include <fstream>
#include <iterator>

#include <gtest/gtest.h>

#include "cli.h"
#include "lavender/nn/dataset.h"
#include "lavender/nn/torchscript_segmenter.h"
#include "lavender/perception/colour_segmenter.h"
#include "torchscript_models.h"

namespace lavender::nn {
namespace {

using lavender::testing::run_lavender;
using lavender::testing::ScratchDir;

const std::string kSmokeWorld = std::string(LAVENDER_SOURCE_DIR) + "/worlds/smoke.yaml";

std::string bytes(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::filesystem::path colour_model(const ScratchDir& dir) {
  return testing::save_model(dir.path(), "colour.pt", testing::colour_model_source(perception::ColourParams{}));
}

// Rendered frames of the smoke world (lavender dataset: lighting, weeds,
// exposure randomised): the masks are the baseline's, pixel for pixel.
TEST(TorchScriptCli, TheColourModelGivesTheBaselinesMasksOnRenderedFrames) {
  ScratchDir dir("ts_rendered");
  const auto made = run_lavender("dataset --worlds " + kSmokeWorld + " --frames 6 --frames-per-field 3 --seed 11 --out " +
                                 (dir / "data").string());
  ASSERT_EQ(made.status, 0) << made.err;
  perception::TorchScriptParams p;
  p.model = colour_model(dir).string();
  TorchScriptSegmenter ts(p, {224, 224});
  perception::ColourSegmenter builtin{perception::ColourParams{}};
  int crop = 0;
  for (const FrameRecord& f : scan_dataset(dir / "data").frames) {
    perception::Frame frame;
    frame.rgb = load_frame(f).rgb;
    const cv::Mat expected = builtin.segment(frame);
    crop += cv::countNonZero(expected);
    EXPECT_EQ(cv::countNonZero(ts.segment(frame) != expected), 0) << f.id;
  }
  EXPECT_GT(crop, 0);

  // eval-seg scores it: the same table as the baseline's.
  const std::string data = " --data " + (dir / "data").string();
  const auto colour = run_lavender("eval-seg --segmenter colour" + data);
  ASSERT_EQ(colour.status, 0) << colour.err;
  const auto torchscript = run_lavender("eval-seg --segmenter torchscript --model " + p.model + data);
  ASSERT_EQ(torchscript.status, 0) << torchscript.err;
  const auto table = [](const std::string& out) { return out.substr(out.find('\n')); };
  EXPECT_EQ(table(torchscript.out), table(colour.out));
  EXPECT_EQ(torchscript.out.rfind("torchscript model " + p.model, 0), 0u) << torchscript.out;
  const auto bad = run_lavender("eval-seg --segmenter torchscript --model " + p.model + data +
                                " --set perception.torchscript.output=probability");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("perception.torchscript.output: " + p.model + ": expected one channel"), std::string::npos)
      << bad.err;
}

// A closed-loop run decides on the masks alone: the same masks, the same
// run, to the byte.
TEST(TorchScriptCli, ARunWithTheColourModelIsTheColourBaselinesRun) {
  ScratchDir dir("ts_run");
  const std::string model = colour_model(dir).string();
  const auto colour = run_lavender("run smoke --set perception.segmenter=colour --out " + (dir / "colour").string());
  ASSERT_EQ(colour.status, 0) << colour.err;
  const auto ts = run_lavender("run smoke --set perception.segmenter=torchscript --set perception.torchscript.model=" +
                               model + " --out " + (dir / "ts").string());
  ASSERT_EQ(ts.status, 0) << ts.err;
  for (const char* file : {"trajectory.csv", "events.jsonl"}) {
    const auto a = bytes(dir / "colour" / "run_00_seed_1" / file);
    EXPECT_FALSE(a.empty()) << file;
    EXPECT_EQ(a, bytes(dir / "ts" / "run_00_seed_1" / file)) << file;
  }
  // The model is one of the run's inputs, by content.
  const std::string result = bytes(dir / "ts" / "run_00_seed_1" / "result.json");
  EXPECT_NE(result.find("\"torchscript model\""), std::string::npos);
}

TEST(TorchScriptCli, AModelThatDoesNotFitStopsTheRunBeforeAnyRun) {
  ScratchDir dir("ts_bad_run");
  const auto one = testing::save_model(dir.path(), "one.pt", "def forward(self, x):\n    return x[:, 0:1]\n");
  const std::string set = " --set perception.segmenter=torchscript --set perception.torchscript.model=";
  const auto expect_bad = [&](const std::string& args, const std::string& message) {
    const auto r = run_lavender("run smoke" + set + args + " --out " + (dir / "out").string());
    EXPECT_EQ(r.status, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << args << "\n" << r.err;
    EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "out")) << args;
  };
  expect_bad(one.string(), "perception.torchscript.output: " + one.string() + ": expected class logits");
  expect_bad(one.string() + " -j 2", "perception.torchscript.output: " + one.string() + ": expected class logits");
  expect_bad((dir / "missing.pt").string(), "perception.torchscript.model: no such TorchScript model file");
  std::ofstream(dir / "text.pt") << "not a model";
  expect_bad((dir / "text.pt").string(), "perception.torchscript.model: " + (dir / "text.pt").string() + ": expected a TorchScript model");
  // Settings are checked as any other key's.
  expect_bad(one.string() + " --set perception.torchscript.channels=hsv", "perception.torchscript.channels: must be one of rgb, bgr");
  const auto no_model = run_lavender("run smoke --set perception.segmenter=torchscript --out " + (dir / "out").string());
  EXPECT_EQ(no_model.status, 2);
  EXPECT_NE(no_model.err.find("perception.torchscript.model: must name a TorchScript model file"), std::string::npos)
      << no_model.err;
  // With a fitting setting it runs: one channel as a probability.
  const auto fits = run_lavender("run smoke" + set + one.string() + " --set perception.torchscript.output=probability --out " +
                                 (dir / "fits").string());
  EXPECT_EQ(fits.status, 0) << fits.err;
}

}  // namespace
}  // namespace lavender::nn
