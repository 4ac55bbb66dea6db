// lavender dataset, train and eval-seg end to end, through the program.
#include <fstream>
#include <iterator>

#include <gtest/gtest.h>

#include "cli.h"
#include "lavender/io/images.h"
#include "lavender/nn/dataset.h"

namespace lavender::nn {
namespace {

using lavender::testing::run_lavender;
using lavender::testing::ScratchDir;

const std::string kSmoke = std::string(LAVENDER_SOURCE_DIR) + "/worlds/smoke.yaml";

std::string bytes(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string dataset_args(const std::filesystem::path& out) {
  return "dataset --worlds " + kSmoke + " --frames 6 --frames-per-field 3 --seed 4 --out " + out.string();
}

TEST(DatasetCli, IsAFunctionOfItsSeedInTheSharedLayout) {
  ScratchDir dir("nn_dataset_cli");
  ASSERT_EQ(run_lavender(dataset_args(dir / "a")).status, 0);
  const auto again = run_lavender(dataset_args(dir / "b"));
  ASSERT_EQ(again.status, 0) << again.err;
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir / "a")) {
    EXPECT_EQ(bytes(e.path()), bytes(dir / "b" / e.path().filename())) << e.path();
    ++files;
  }
  EXPECT_EQ(files, 6 * 3 + 1);  // rgb, mask, depth per frame, and the index

  const Dataset data = scan_dataset(dir / "a");
  ASSERT_EQ(data.frames.size(), 6u);
  int with_crop = 0;
  for (const auto& f : data.frames) {
    EXPECT_FALSE(f.depth.empty());
    for (const char* key : {"lighting", "growth_stage", "weeds", "world"}) EXPECT_EQ(f.conditions.count(key), 1u) << key;
    const LoadedFrame loaded = load_frame(f);
    EXPECT_EQ(loaded.rgb.size(), cv::Size(224, 224));
    with_crop += cv::countNonZero(loaded.mask) > 0;
  }
  EXPECT_GT(with_crop, 0);
}

TEST(DatasetCli, TrainAndEvaluateOnIt) {
  ScratchDir dir("nn_train_cli");
  ASSERT_EQ(run_lavender(dataset_args(dir / "data")).status, 0);
  const auto model = (dir / "small.pt").string();
  const auto trained = run_lavender("train --data " + (dir / "data").string() + " --out " + model +
                                    " --arch small --epochs 1 --batch 3 --set input_size=64");
  ASSERT_EQ(trained.status, 0) << trained.err;
  EXPECT_NE(trained.err.find("epoch 1/1"), std::string::npos) << trained.err;  // plain progress lines: not a tty
  const auto eval = run_lavender("eval-seg --model " + model + " --data " + (dir / "data").string() + " --out " +
                                 (dir / "eval").string() + " --pictures 2");
  ASSERT_EQ(eval.status, 0) << eval.err;
  EXPECT_NE(eval.out.find("overall"), std::string::npos) << eval.out;
  EXPECT_NE(eval.out.find("world=smoke"), std::string::npos) << eval.out;
  EXPECT_TRUE(std::filesystem::exists(dir / "eval" / "report.txt"));
}

TEST(DatasetCli, BadInputExitsTwoNamingTheProblem) {
  ScratchDir dir("nn_bad_cli");
  const auto no_worlds = run_lavender("dataset --frames 2 --out " + (dir / "x").string());
  EXPECT_EQ(no_worlds.status, 2);
  const auto missing = run_lavender("dataset --worlds " + (dir / "nope.yaml").string() + " --frames 2 --out " +
                                    (dir / "x").string());
  EXPECT_EQ(missing.status, 2);
  EXPECT_NE(missing.err.find("nope.yaml"), std::string::npos) << missing.err;
  const auto lighting = run_lavender("dataset --worlds " + kSmoke + " --frames 2 --lighting dusk --out " +
                                     (dir / "x").string());
  EXPECT_EQ(lighting.status, 2);
  const auto model = run_lavender("eval-seg --model " + (dir / "none.pt").string() + " --data " + (dir / "x").string());
  EXPECT_EQ(model.status, 2);
  EXPECT_NE(model.err.find("none.pt"), std::string::npos) << model.err;
}

}  // namespace
}  // namespace lavender::nn
