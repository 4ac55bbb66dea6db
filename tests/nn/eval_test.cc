#include "lavender/nn/eval.h"

#include <cmath>
#include <fstream>

#include <gtest/gtest.h>

#include "toy_data.h"

namespace lavender::nn {
namespace {

TEST(PixelCounts, HandComputed) {
  // truth 1 1 0 0, prediction 1 0 1 0: one of each outcome.
  const cv::Mat truth = (cv::Mat_<std::uint8_t>(1, 4) << 1, 1, 0, 0);
  const cv::Mat pred = (cv::Mat_<std::uint8_t>(1, 4) << 255, 0, 1, 0);
  PixelCounts c;
  c.add(truth, pred);
  EXPECT_EQ(c.tp, 1);
  EXPECT_EQ(c.fp, 1);
  EXPECT_EQ(c.fn, 1);
  EXPECT_EQ(c.tn, 1);
  EXPECT_DOUBLE_EQ(c.iou(), 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(c.precision(), 0.5);
  EXPECT_DOUBLE_EQ(c.recall(), 0.5);
  EXPECT_TRUE(std::isnan(PixelCounts{}.iou()));
}

TEST(Evaluate, GroupsByConditionAndWritesPictures) {
  const auto dir = testing::fresh_dir("eval");
  testing::write_toy_dataset(dir / "data", 4, 48, 3);
  std::ofstream(dir / "data" / kIndexFile) << R"({"frame": "000000", "conditions": {"lighting": "nominal"}})" "\n"
                                           << R"({"frame": "000001", "conditions": {"lighting": "low_sun"}})" "\n"
                                           << R"({"frame": "000002", "conditions": {"lighting": "nominal"}})" "\n";
  const SegmentationModel model(ModelConfig{"small"}, 1);
  EvalOptions options;
  options.pictures_dir = dir / "pictures";
  options.pictures = 2;
  const EvalReport r = evaluate(model, scan_dataset(dir / "data"), options);
  EXPECT_EQ(r.overall.frames, 4);
  EXPECT_EQ(r.overall.tp + r.overall.fp + r.overall.fn + r.overall.tn, 4 * 48 * 48);
  EXPECT_EQ(r.by_condition.at("lighting").at("nominal").frames, 2);
  EXPECT_EQ(r.by_condition.at("lighting").at("low_sun").frames, 1);
  int pictures = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir / "pictures")) {
    const cv::Mat img = io::read_rgb(e.path());
    EXPECT_EQ(img.size(), cv::Size(3 * 48, 48));
    ++pictures;
  }
  EXPECT_EQ(pictures, 2);
  const std::string table = format_report(r);
  EXPECT_NE(table.find("lighting=low_sun"), std::string::npos) << table;
}

}  // namespace
}  // namespace lavender::nn
