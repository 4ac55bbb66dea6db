#include "lavender/nn/train.h"

#include <cmath>
#include <fstream>
#include <numeric>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "lavender/common/error.h"
#include "lavender/nn/eval.h"
#include "toy_data.h"

namespace lavender::nn {
namespace {

using testing::fresh_dir;

// Small, 96 x 96, 12 training frames in batches of 4: 3 steps an epoch,
// about a second an epoch on two cores, so CI can afford it.
TrainParams tiny_params(int epochs) {
  TrainParams p;
  p.model.arch = "small";
  p.epochs = epochs;
  p.batch = 4;
  p.seed = 5;
  p.val_fraction = 0.25;
  p.input_size = 96;
  p.threads = 1;  // two threads spin-wait badly on a busy shared machine
  p.lr = 1e-3;  // a few steps must show a trend; the shipped models use 3e-4
  return p;
}

double mean(const std::vector<double>& v, std::size_t from, std::size_t to) {
  return std::accumulate(v.begin() + from, v.begin() + to, 0.0) / static_cast<double>(to - from);
}

TEST(Train, LossFallsOnAToyDataset) {
  const auto dir = fresh_dir("train_loss");
  testing::write_toy_dataset(dir / "data", 16, 96, 1);
  std::vector<TrainProgress> reports;
  const TrainResult r = train(dir / "data", dir / "model.pt", tiny_params(6), {},
                              [&](const TrainProgress& p) { reports.push_back(p); });
  ASSERT_EQ(r.step_losses.size(), 18u);
  EXPECT_EQ(r.train_frames, 12);
  EXPECT_EQ(r.val_frames, 4);
  ASSERT_EQ(r.history.size(), 6u);
  // Falls by a clear margin from the first three steps to the last three.
  EXPECT_LT(mean(r.step_losses, 15, 18), 0.8 * mean(r.step_losses, 0, 3))
      << "first " << mean(r.step_losses, 0, 3) << " last " << mean(r.step_losses, 15, 18);
  // One report per step plus one per epoch.
  EXPECT_EQ(reports.size(), 18u + 6u);
  EXPECT_TRUE(reports.back().epoch_done);
  EXPECT_TRUE(std::filesystem::exists(dir / "model.pt"));
  EXPECT_TRUE(std::filesystem::exists(checkpoint_path(dir / "model.pt")));
  EXPECT_TRUE(std::filesystem::exists(dir / "model.pt.json"));
  EXPECT_EQ(SegmentationModel::load(dir / "model.pt").config().arch, "small");
  for (std::size_t i = 0; i < r.step_losses.size(); ++i) std::cout << "step " << i + 1 << " loss " << r.step_losses[i] << "\n";
  for (const auto& e : r.history) std::cout << "epoch " << e.epoch << " loss " << e.train_loss << " val IoU " << e.val_iou << "\n";
}

// Validation IoU is eval-seg's: with no crop in the frames, a model that
// finds none has no IoU (NaN, "n/a"), one that finds some has 0; never 1.
TEST(Train, ValidationIouIsEvalSegsWhereNoFrameHasCrop) {
  const auto dir = fresh_dir("train_no_crop");
  testing::write_toy_dataset(dir / "data", 8, 96, 3);
  for (int i = 0; i < 8; ++i) io::write_gray(mask_path(dir / "data", frame_id(i)), cv::Mat::zeros(96, 96, CV_8U));
  const TrainResult r = train(dir / "data", dir / "model.pt", tiny_params(1), {}, {});
  ASSERT_EQ(r.history.size(), 1u);
  const SegmentationModel model = SegmentationModel::load(dir / "model.pt");
  PixelCounts counts;  // every frame: the validation split is among them
  for (int i = 0; i < 8; ++i) {
    counts.add(cv::Mat::zeros(96, 96, CV_8U), model.predict_mask(io::read_rgb(rgb_path(dir / "data", frame_id(i)))));
  }
  if (counts.fp == 0) {
    EXPECT_TRUE(std::isnan(r.best_val_iou)) << r.best_val_iou;
  } else {
    EXPECT_TRUE(std::isnan(r.best_val_iou) || r.best_val_iou == 0.0) << r.best_val_iou;
  }
  EXPECT_NE(r.best_val_iou, 1.0);
}

TEST(Train, ResumeContinuesExactlyAsAnUninterruptedRun) {
  const auto dir = fresh_dir("train_resume");
  testing::write_toy_dataset(dir / "data", 16, 96, 2);
  const TrainResult straight = train(dir / "data", dir / "a.pt", tiny_params(3));
  train(dir / "data", dir / "b.pt", tiny_params(2));
  TrainOptions resume;
  resume.resume = true;
  const TrainResult resumed = train(dir / "data", dir / "b.pt", tiny_params(3), resume);
  ASSERT_EQ(resumed.history.size(), 3u);
  ASSERT_EQ(resumed.step_losses.size(), 3u);  // only the third epoch ran
  // Same seed, same machine: bit-identical losses.
  for (int k = 0; k < 3; ++k) EXPECT_EQ(resumed.step_losses[k], straight.step_losses[6 + k]) << k;
  EXPECT_EQ(resumed.history[2].val_iou, straight.history[2].val_iou);

  // Other parameters: refused, naming the checkpoint.
  TrainParams other = tiny_params(4);
  other.lr = 2e-3;
  try {
    train(dir / "data", dir / "b.pt", other, resume);
    FAIL() << "resumed with another learning rate";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("b.pt.ckpt"), std::string::npos) << e.what();
  }
}

TEST(Train, InitStartsFromTheGivenWeightsAndRefusesAnotherArchitecture) {
  const auto dir = fresh_dir("train_init");
  testing::write_toy_dataset(dir / "data", 16, 96, 3);
  const TrainResult fresh = train(dir / "data", dir / "a.pt", tiny_params(6));
  TrainOptions init;
  init.init = dir / "a.pt";
  const TrainResult tuned = train(dir / "data", dir / "b.pt", tiny_params(1), init);
  // The same first batch (same seed): from trained weights its loss is well
  // below that of the fresh weights.
  EXPECT_LT(tuned.step_losses.front(), 0.8 * fresh.step_losses.front())
      << "fresh " << fresh.step_losses.front() << " tuned " << tuned.step_losses.front();
  const auto card = nlohmann::json::parse(std::ifstream(dir / "b.pt.json"));
  EXPECT_EQ(card["init"], (dir / "a.pt").string());
  EXPECT_TRUE(nlohmann::json::parse(std::ifstream(dir / "a.pt.json"))["init"].is_null());

  // Resuming must name the same init (the card would lose it otherwise).
  TrainOptions resume_without = {};
  resume_without.resume = true;
  EXPECT_THROW(train(dir / "data", dir / "b.pt", tiny_params(2), resume_without), InputError);

  // Another architecture or low-level stride: refused, naming the file and both.
  for (const auto& [arch, stride] : {std::pair{"large", 4}, {"small", 8}}) {
    TrainParams other = tiny_params(1);
    other.model.arch = arch;
    other.model.low_stride = stride;
    try {
      train(dir / "data", dir / "c.pt", other, init);
      FAIL() << "started a " << arch << " model from a small one";
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("a.pt"), std::string::npos) << what;
      EXPECT_NE(what.find("'small' model with low_stride 4"), std::string::npos) << what;
      EXPECT_NE(what.find("same architecture"), std::string::npos) << what;
    }
    EXPECT_FALSE(std::filesystem::exists(dir / "c.pt")) << arch;
  }
}

TEST(Train, BadDatasetsAreInputErrors) {
  const auto dir = fresh_dir("train_bad");
  EXPECT_THROW(train(dir / "nowhere", dir / "m.pt", tiny_params(1)), InputError);
  testing::write_toy_dataset(dir / "one", 1, 32, 1);
  EXPECT_THROW(train(dir / "one", dir / "m.pt", tiny_params(1)), InputError);
}

}  // namespace
}  // namespace lavender::nn
