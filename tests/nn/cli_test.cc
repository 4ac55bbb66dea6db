// lavender dataset, train and eval-seg end to end, through the program.
#include <fstream>
#include <iterator>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli.h"
#include "lavender/io/images.h"
#include "lavender/nn/dataset.h"
#include "toy_data.h"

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
  EXPECT_EQ(files, 6 * 3 + 2);  // rgb, mask, depth per frame, the index and dataset.json

  const Dataset data = scan_dataset(dir / "a");
  EXPECT_EQ(data.command, "lavender dataset --worlds " + kSmoke + " --frames 6 --seed 4 --frames-per-field 3 --out DIR");
  EXPECT_EQ(data.seed, 4u);
  ASSERT_EQ(data.frames.size(), 6u);
  int with_crop = 0;
  for (const auto& f : data.frames) {
    EXPECT_FALSE(f.depth.empty());
    for (const char* key : {"lighting", "growth_stage", "weeds", "weeds_where", "grass", "exposure", "white_balance",
                            "camera_tilt", "world"}) {
      EXPECT_EQ(f.conditions.count(key), 1u) << key;
    }
    const LoadedFrame loaded = load_frame(f);
    EXPECT_EQ(loaded.rgb.size(), cv::Size(224, 224));
    with_crop += cv::countNonZero(loaded.mask) > 0;
  }
  EXPECT_GT(with_crop, 0);
}

// Passing clouds: within one field the sun stays put and the cloud cover
// changes from frame to frame, as in a sequence.
TEST(DatasetCli, PassingCloudsChangeTheCoverWithinAField) {
  ScratchDir dir("nn_dataset_clouds");
  const auto r = run_lavender("dataset --worlds " + kSmoke + " --frames 6 --frames-per-field 6 --seed 3 --lighting passing_clouds --out " +
                              (dir / "data").string());
  ASSERT_EQ(r.status, 0) << r.err;
  std::ifstream index(dir / "data" / kIndexFile);
  std::vector<double> cover, elevation;
  for (std::string line; std::getline(index, line);) {
    const auto j = nlohmann::json::parse(line);
    EXPECT_EQ(j["conditions"]["lighting"], "passing_clouds");
    cover.push_back(j["cloud_cover"]);
    elevation.push_back(j["sun_elevation_deg"]);
  }
  ASSERT_EQ(cover.size(), 6u);
  for (std::size_t k = 1; k < cover.size(); ++k) {
    EXPECT_NE(cover[k], cover[k - 1]) << k;
    EXPECT_EQ(elevation[k], elevation[0]) << k;
  }
}

TEST(DatasetCli, TrainAndEvaluateOnIt) {
  ScratchDir dir("nn_train_cli");
  ASSERT_EQ(run_lavender(dataset_args(dir / "data")).status, 0);
  const auto model = (dir / "small.pt").string();
  const auto trained = run_lavender("train --data " + (dir / "data").string() + " --out " + model +
                                    " --arch small --epochs 1 --batch 3 --set input_size=64");
  ASSERT_EQ(trained.status, 0) << trained.err;
  EXPECT_NE(trained.err.find("epoch 1/1"), std::string::npos) << trained.err;  // plain progress lines: not a tty
  // The model card names the data by how it was made, not by where it lay.
  const auto card = nlohmann::json::parse(bytes(model + ".json"));
  EXPECT_FALSE(card.contains("data"));
  EXPECT_EQ(card["dataset"]["seed"], 4);
  EXPECT_EQ(card["dataset"]["command"], "lavender dataset --worlds " + kSmoke + " --frames 6 --seed 4 --frames-per-field 3 --out DIR");
  const auto eval = run_lavender("eval-seg --model " + model + " --data " + (dir / "data").string() + " --out " +
                                 (dir / "eval").string() + " --pictures 2");
  ASSERT_EQ(eval.status, 0) << eval.err;
  EXPECT_NE(eval.out.find("overall"), std::string::npos) << eval.out;
  EXPECT_NE(eval.out.find("world=smoke"), std::string::npos) << eval.out;
  EXPECT_TRUE(std::filesystem::exists(dir / "eval" / "report.txt"));

  // Fine-tuning: from these weights, recorded in the card; a model of
  // another architecture is refused with exit 2, naming the file.
  const auto tuned = run_lavender("train --data " + (dir / "data").string() + " --out " + (dir / "tuned.pt").string() +
                                  " --init " + model + " --arch small --epochs 1 --batch 3 --set input_size=64");
  ASSERT_EQ(tuned.status, 0) << tuned.err;
  EXPECT_EQ(nlohmann::json::parse(bytes(dir / "tuned.pt.json"))["init"], model);
  const auto other = run_lavender("train --data " + (dir / "data").string() + " --out " + (dir / "large.pt").string() +
                                  " --init " + model + " --arch large --epochs 1 --batch 3 --set input_size=64");
  EXPECT_EQ(other.status, 2);
  EXPECT_NE(other.err.find("small.pt: --init: is a 'small' model"), std::string::npos) << other.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "large.pt"));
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

// Every row: exit status 2, the path and the rule in the message, no
// "internal error", nothing written where the output would go.
void expect_bad(const std::string& args, const std::string& message) {
  const auto r = run_lavender(args);
  EXPECT_EQ(r.status, 2) << args << "\n" << r.err;
  EXPECT_NE(r.err.find(message), std::string::npos) << args << "\n" << r.err;
  EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
}

TEST(DatasetCli, FilesAndFoldersThatCannotBeUsedExitTwo) {
  ScratchDir dir("nn_files_cli");
  const std::string d = dir.path().string();
  std::ofstream(dir / "garbage.pt") << "this is not a model";
  std::ofstream(dir / "empty.pt").close();
  std::filesystem::create_directories(dir / "empty_data");
  testing::write_toy_dataset(dir / "data", 4, 32, 1);
  const std::string data = " --data " + (dir / "data").string();

  expect_bad("eval-seg --model " + d + "/garbage.pt" + data, d + "/garbage.pt: not a readable model file");
  expect_bad("eval-seg --model " + d + "/empty.pt" + data, d + "/empty.pt: the file is empty");
  expect_bad("eval-seg --model " + d + data, d + ": is a folder, not a model file");
  expect_bad("train --data " + d + "/empty_data --out " + d + "/m.pt --epochs 1", d + "/empty_data: the folder is empty");
  expect_bad("train --out " + d + "/m.pt --epochs 1 --data " + d + "/garbage.pt", d + "/garbage.pt: is a file, not a dataset folder");
  expect_bad("train" + data + " --out " + d + "/data --epochs 1", d + "/data: is a folder, not a model file");
  expect_bad("train" + data + " --out /proc/x/m.pt --epochs 1 --set input_size=32",
             "/proc/x: cannot create the folder (No such file or directory)");
  expect_bad("dataset --worlds " + kSmoke + " --frames 1 --out /proc/x", "--out /proc/x: cannot create the folder");
  expect_bad("dataset --worlds " + d + " --frames 1 --out " + d + "/out", d + ": is a folder, not a world file");
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
}

}  // namespace
}  // namespace lavender::nn
