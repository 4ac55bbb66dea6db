#include "lavender/nn/dataset.h"

#include <fstream>

#include <gtest/gtest.h>

#include "lavender/common/error.h"
#include "toy_data.h"

namespace lavender::nn {
namespace {

using testing::fresh_dir;

std::string error_of(const std::filesystem::path& dir) {
  try {
    scan_dataset(dir);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Dataset, ScansFramesInIdOrderWithConditions) {
  const auto dir = fresh_dir("dataset_scan");
  testing::write_toy_dataset(dir, 3, 32, 1);
  cv::Mat depth(32, 32, CV_32F, cv::Scalar(1.25));
  io::write_depth_mm_png(depth_path(dir, "000001"), depth);
  std::ofstream(dir / kIndexFile) << R"({"frame": "000002", "conditions": {"lighting": "low_sun", "weeds": true, "stage": 3}, "pose": [1, 2]})"
                                  << "\n\n"
                                  << R"({"frame": "000000"})" << "\n";
  const Dataset data = scan_dataset(dir);
  ASSERT_EQ(data.frames.size(), 3u);
  EXPECT_EQ(data.frames[0].id, "000000");
  EXPECT_EQ(data.frames[2].id, "000002");
  EXPECT_TRUE(data.frames[0].depth.empty());
  EXPECT_EQ(data.frames[1].depth, depth_path(dir, "000001"));
  EXPECT_TRUE(data.frames[0].conditions.empty());
  const std::map<std::string, std::string> want = {{"lighting", "low_sun"}, {"weeds", "true"}, {"stage", "3"}};
  EXPECT_EQ(data.frames[2].conditions, want);

  const LoadedFrame f = load_frame(data.frames[0], 16);
  EXPECT_EQ(f.rgb.size(), cv::Size(16, 16));
  EXPECT_EQ(f.mask.size(), cv::Size(16, 16));
  double hi = 0;
  cv::minMaxLoc(f.mask, nullptr, &hi);
  EXPECT_LE(hi, 1.0);
}

TEST(Dataset, HowItWasMadeComesFromDatasetJson) {
  const auto dir = fresh_dir("dataset_provenance");
  testing::write_toy_dataset(dir, 2, 16, 1);
  EXPECT_FALSE(scan_dataset(dir).command);
  std::ofstream(dir / kProvenanceFile) << "{\"command\": \"lavender dataset --frames 2 --seed 5 --out DIR\", \"seed\": 5}";
  const Dataset data = scan_dataset(dir);
  EXPECT_EQ(data.command, "lavender dataset --frames 2 --seed 5 --out DIR");
  EXPECT_EQ(data.seed, 5u);
}

TEST(Dataset, ErrorsNameTheFolderOrFile) {
  const auto dir = fresh_dir("dataset_errors");
  EXPECT_EQ(error_of(dir / "absent"), (dir / "absent").string() + ": no such folder");
  EXPECT_EQ(error_of(dir), dir.string() + ": the folder is empty");
  std::ofstream(dir / "notes.txt") << "x";
  EXPECT_EQ(error_of(dir / "notes.txt"), (dir / "notes.txt").string() + ": is a file, not a dataset folder");
  EXPECT_NE(error_of(dir).find("no frames"), std::string::npos);

  testing::write_toy_dataset(dir, 2, 16, 1);
  std::filesystem::remove(mask_path(dir, "000001"));
  EXPECT_NE(error_of(dir).find("000001_mask.png"), std::string::npos);

  testing::write_toy_dataset(dir, 2, 16, 1);
  std::ofstream(dir / kIndexFile) << "{\"frame\": \"000007\"}\n";
  EXPECT_NE(error_of(dir).find("index.jsonl:1: frame: no frame 000007"), std::string::npos) << error_of(dir);
  std::ofstream(dir / kIndexFile) << "{\"frame\": \"000000\"}\nnot json\n";
  EXPECT_NE(error_of(dir).find("index.jsonl:2:"), std::string::npos) << error_of(dir);
  std::ofstream(dir / kIndexFile) << "{\"frame\": \"000000\", \"conditions\": {\"a\": [1]}}\n";
  EXPECT_NE(error_of(dir).find("conditions.a"), std::string::npos) << error_of(dir);
  std::ofstream(dir / kIndexFile).close();
  EXPECT_EQ(error_of(dir), (dir / kIndexFile).string() + ": the file is empty");
  std::filesystem::remove(dir / kIndexFile);
  std::ofstream(dir / kProvenanceFile) << "{\"command\": \"lavender dataset\"}";
  EXPECT_NE(error_of(dir).find("dataset.json: must be {\"command\": string, \"seed\": non-negative integer}"),
            std::string::npos) << error_of(dir);
  std::filesystem::remove(dir / kProvenanceFile);

  io::write_gray(mask_path(dir, "000001"), cv::Mat::zeros(8, 8, CV_8U));
  const Dataset data = scan_dataset(dir);
  try {
    load_frame(data.frames[1]);
    FAIL() << "mask of another size accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("000001_mask.png"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace lavender::nn
