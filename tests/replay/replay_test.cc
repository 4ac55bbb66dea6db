// `lavender replay` end to end: random recordings with all seven controller
// keys varied, checked frame by frame against a second, deliberately plain
// implementation of the steps in docs/controller.md, written from the
// description, not from src/control.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "cli.h"
#include "lavender/common/rng.h"

namespace lavender {
namespace {

using ::testing::HasSubstr;
using testing::run_lavender;
using testing::ScratchDir;

struct Keys {
  double column_background_ratio, depth_threshold_m, end_of_row_ratio, v_max, omega_max;
  int window, min_cluster_columns;
  std::string as_flags() const {
    std::ostringstream s;
    s.precision(17);
    s << " --set controller.column_background_ratio=" << column_background_ratio
      << " --set controller.window=" << window << " --set controller.depth_threshold_m=" << depth_threshold_m
      << " --set controller.min_cluster_columns=" << min_cluster_columns
      << " --set controller.end_of_row_ratio=" << end_of_row_ratio << " --set controller.v_max=" << v_max
      << " --set controller.omega_max=" << omega_max;
    return s.str();
  }
};

// A frame as stored: 0/1 mask and depth in millimetres.
struct RawFrame {
  std::vector<std::vector<int>> mask;       // [row][col]
  std::vector<std::vector<int>> depth_mm;   // [row][col]
};

struct Expected {
  bool has_cluster = false;
  int first = 0, last = 0;
  bool end_of_row = false;
  double d = 0, v = 0, omega = 0;
};

// docs/controller.md#steps, step by step, on plain vectors.
class ReferenceController {
 public:
  explicit ReferenceController(const Keys& k) : k_(k) {}
  Expected step(const RawFrame& f) {
    const int h = static_cast<int>(f.mask.size()), w = static_cast<int>(f.mask[0].size());
    auto filtered = f.mask;
    for (int j = 0; j < w; ++j) {  // 1. column filter
      int zeros = 0;
      for (int i = 0; i < h; ++i) zeros += f.mask[i][j] == 0;
      if (static_cast<double>(zeros) / h > k_.column_background_ratio) {
        for (int i = 0; i < h; ++i) filtered[i][j] = 0;
      }
    }
    history_.push_back(filtered);  // 2. accumulate
    if (static_cast<int>(history_.size()) > k_.window) history_.erase(history_.begin());
    std::vector<int> hist(w, 0);
    for (int i = 0; i < h; ++i) {
      for (int j = 0; j < w; ++j) {
        int c = 0;
        for (const auto& m : history_) c |= m[i][j];
        const float depth = static_cast<float>(f.depth_mm[i][j]) / 1000.0f;  // as numpy float32 would
        const bool kept = c == 1 && depth > 0 && depth <= static_cast<float>(k_.depth_threshold_m);  // 3.
        hist[j] += kept;  // 4.
      }
    }
    std::vector<std::pair<int, int>> runs;  // 5.
    for (int j = 0; j < w; ++j) {
      if (hist[j] != 0) continue;
      int e = j;
      while (e + 1 < w && hist[e + 1] == 0) ++e;
      if (e - j + 1 >= k_.min_cluster_columns) runs.push_back({j, e});
      j = e;
    }
    Expected out;
    if (runs.empty()) return out;
    auto best = runs[0];  // 6.
    const auto len = [](std::pair<int, int> r) { return r.second - r.first + 1; };
    const auto dist = [w](std::pair<int, int> r) { return std::fabs((r.first + r.second) / 2.0 - (w - 1) / 2.0); };
    for (const auto& r : runs) {
      if (len(r) > len(best) || (len(r) == len(best) && dist(r) < dist(best))) best = r;
    }
    out.has_cluster = true;
    out.first = best.first;
    out.last = best.second;
    out.d = (best.first + best.second) / 2.0 - (w - 1) / 2.0;  // 8.
    out.end_of_row = len(best) > k_.end_of_row_ratio * w;      // 7.
    if (!out.end_of_row) {                                     // 9.
      const double q = out.d * out.d / ((w / 2.0) * (w / 2.0));
      out.v = k_.v_max * (1 - q);
      out.omega = -k_.omega_max * (out.d >= 0 ? 1.0 : -1.0) * q;
    }
    return out;
  }

 private:
  Keys k_;
  std::vector<std::vector<std::vector<int>>> history_;
};

// Crop bands of random widths with ragged heights (so some columns fall
// just either side of the column filter), random holes and speckle.
RawFrame random_frame(Rng& rng, int h, int w, const Keys& k) {
  RawFrame f;
  f.mask.assign(h, std::vector<int>(w, 0));
  f.depth_mm.assign(h, std::vector<int>(w, 0));
  const int bands = rng.uniform_int(0, 4);
  for (int b = 0; b < bands; ++b) {
    const int from = rng.uniform_int(0, w - 1), to = std::min(w - 1, from + rng.uniform_int(0, w / 2));
    for (int j = from; j <= to; ++j) {
      const int filled = rng.uniform_int(0, 12) < 3 ? rng.uniform_int(4, 9) : rng.uniform_int(0, h);
      for (int i = h - filled; i < h; ++i) f.mask[i][j] = 1;
    }
  }
  const int thr_mm = static_cast<int>(std::lround(k.depth_threshold_m * 1000));
  for (int i = 0; i < h; ++i) {
    for (int j = 0; j < w; ++j) {
      if (rng.bernoulli(0.01)) f.mask[i][j] = 1;
      const double u = rng.uniform();
      // Holes, depths around the threshold (exactly on it included), and far.
      f.depth_mm[i][j] = u < 0.08 ? 0 : u < 0.2 ? thr_mm + rng.uniform_int(-1, 1) : rng.uniform_int(200, 6000);
    }
  }
  return f;
}

void write_frame(const std::filesystem::path& dir, int index, const RawFrame& f) {
  const int h = static_cast<int>(f.mask.size()), w = static_cast<int>(f.mask[0].size());
  cv::Mat mask(h, w, CV_8UC1), depth(h, w, CV_16UC1);
  for (int i = 0; i < h; ++i) {
    for (int j = 0; j < w; ++j) {
      mask.at<std::uint8_t>(i, j) = f.mask[i][j] ? 255 : 0;
      depth.at<std::uint16_t>(i, j) = static_cast<std::uint16_t>(f.depth_mm[i][j]);
    }
  }
  char stem[16];
  std::snprintf(stem, sizeof stem, "%06d", index);
  cv::imwrite((dir / (std::string(stem) + "_mask.png")).string(), mask);
  cv::imwrite((dir / (std::string(stem) + "_depth.png")).string(), depth);
}

std::vector<nlohmann::json> lines_of(const std::string& out) {
  std::vector<nlohmann::json> lines;
  std::istringstream in(out);
  for (std::string line; std::getline(in, line);) lines.push_back(nlohmann::json::parse(line));
  return lines;
}

TEST(Replay, AgreesWithAPlainImplementationOnRandomRecordings) {
  Rng rng(20261212);
  int frames_checked = 0, end_of_rows = 0, no_gaps = 0;
  for (int c = 0; c < 24; ++c) {
    const Keys k{rng.uniform(0.9, 0.995), rng.uniform_int(0, 3) == 0 ? 1.5 : rng.uniform(0.5, 4.0),
                 rng.uniform(0.3, 0.95),  rng.uniform(0.1, 1.0), rng.uniform(0.2, 2.0),
                 rng.uniform_int(1, 5),   rng.uniform_int(1, 10)};
    const int h = c % 3 == 0 ? 224 : rng.uniform_int(16, 80), w = c % 3 == 0 ? 224 : rng.uniform_int(16, 120);
    ScratchDir dir("replay_random_" + std::to_string(c));
    const int n = rng.uniform_int(3, 9);
    ReferenceController ref(k);
    std::vector<Expected> expected;
    for (int t = 0; t < n; ++t) {
      const RawFrame f = random_frame(rng, h, w, k);
      write_frame(dir.path(), t, f);
      expected.push_back(ref.step(f));
    }
    const auto r = run_lavender("replay " + dir.path().string() + " --segmenter mask --set perception.width=" +
                                std::to_string(w) + " --set perception.height=" + std::to_string(h) + k.as_flags());
    ASSERT_EQ(r.status, 0) << r.err;
    const auto lines = lines_of(r.out);
    ASSERT_EQ(lines.size(), expected.size());
    for (int t = 0; t < n; ++t) {
      const auto& j = lines[t];
      const auto& e = expected[t];
      SCOPED_TRACE("case " + std::to_string(c) + " frame " + std::to_string(t));
      EXPECT_EQ(j["frame"], t);
      ASSERT_EQ(!j["cluster"].is_null(), e.has_cluster);
      if (e.has_cluster) {
        EXPECT_EQ(j["cluster"][0], e.first);
        EXPECT_EQ(j["cluster"][1], e.last);
        EXPECT_DOUBLE_EQ(j["d"].get<double>(), e.d);
      } else {
        EXPECT_TRUE(j["d"].is_null());
      }
      EXPECT_EQ(j["end_of_row"], e.end_of_row);
      EXPECT_DOUBLE_EQ(j["v"].get<double>(), e.v);
      EXPECT_DOUBLE_EQ(j["omega"].get<double>(), e.omega);
      ++frames_checked;
      end_of_rows += e.end_of_row;
      no_gaps += !e.has_cluster;
    }
  }
  // The random recordings must reach every branch, or the check means little.
  EXPECT_GT(frames_checked, 100);
  EXPECT_GT(end_of_rows, 3);
  EXPECT_GT(no_gaps, 3);
}

TEST(Replay, ResizesLargerFramesWithNearestNeighbour) {
  // 448 x 448 frames whose crop lies on whole 2 x 2 blocks: nearest
  // neighbour halves them exactly, so the decision is known.
  ScratchDir dir("replay_resize");
  cv::Mat mask = cv::Mat::zeros(448, 448, CV_8UC1), depth(448, 448, CV_16UC1, cv::Scalar(1000));
  mask.colRange(0, 100).setTo(255);    // columns 0..49 at 224
  mask.colRange(300, 448).setTo(255);  // columns 150..223 at 224
  cv::imwrite((dir / "000000_mask.png").string(), mask);
  cv::imwrite((dir / "000000_depth.png").string(), depth);
  const auto r = run_lavender("replay " + dir.path().string() + " --segmenter mask");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = lines_of(r.out).at(0);
  EXPECT_EQ(j["cluster"], nlohmann::json::array({50, 149}));
  EXPECT_DOUBLE_EQ(j["d"].get<double>(), 99.5 - 111.5);
  EXPECT_GT(j["omega"].get<double>(), 0);  // gap on the left: turn left
}

TEST(Replay, DepthThresholdKeepsAPixelReadingExactlyTheThreshold) {
  // 800 mm with a threshold of 0.8 m: kept (0 < D <= threshold), so the
  // crop band closes the left of the frame.
  ScratchDir dir("replay_threshold");
  cv::Mat mask = cv::Mat::zeros(224, 224, CV_8UC1), depth(224, 224, CV_16UC1, cv::Scalar(800));
  mask.colRange(0, 150).setTo(255);
  cv::imwrite((dir / "000000_mask.png").string(), mask);
  cv::imwrite((dir / "000000_depth.png").string(), depth);
  auto r = run_lavender("replay " + dir.path().string() + " --segmenter mask --set controller.depth_threshold_m=0.8");
  EXPECT_EQ(lines_of(r.out).at(0)["cluster"], nlohmann::json::array({150, 223}));
  r = run_lavender("replay " + dir.path().string() + " --segmenter mask --set controller.depth_threshold_m=0.799");
  EXPECT_EQ(lines_of(r.out).at(0)["cluster"], nlohmann::json::array({0, 223}));
}

TEST(Replay, ColourSegmenterAndOverlays) {
  // Purple flowers on the left and right, brown soil in the middle.
  ScratchDir dir("replay_colour");
  cv::Mat bgr(224, 224, CV_8UC3, cv::Scalar(50, 80, 120));  // soil, BGR
  bgr.colRange(0, 70).setTo(cv::Scalar(200, 90, 150));      // lavender purple, BGR
  bgr.colRange(160, 224).setTo(cv::Scalar(200, 90, 150));
  cv::Mat depth(224, 224, CV_16UC1, cv::Scalar(1200));
  for (int t = 0; t < 2; ++t) {
    cv::imwrite((dir / ("00000" + std::to_string(t) + "_rgb.png")).string(), bgr);
    cv::imwrite((dir / ("00000" + std::to_string(t) + "_depth.png")).string(), depth);
  }
  const auto r = run_lavender("replay " + dir.path().string() + " --segmenter colour --overlay " + (dir / "overlay").string());
  ASSERT_EQ(r.status, 0) << r.err;
  const auto lines = lines_of(r.out);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0]["cluster"], nlohmann::json::array({70, 159}));
  EXPECT_TRUE(std::filesystem::exists(dir / "overlay/000000_overlay.png"));
  EXPECT_TRUE(std::filesystem::exists(dir / "overlay/000001_overlay.png"));
}

TEST(Replay, RobustModeReportsItsCorridorEstimateAndDrawsIt) {
  // Rendered frames of a field (lavender dataset's layout feeds replay); the
  // robust follower reads masks, depth and the camera's calibration.
  ScratchDir dir("replay_robust");
  const auto made = run_lavender("dataset --worlds worlds/paper_sim.yaml --frames 4 --frames-per-field 4 --seed 3 --out " +
                                 (dir / "data").string());
  ASSERT_EQ(made.status, 0) << made.err;
  const auto r = run_lavender("replay " + (dir / "data").string() +
                              " --segmenter mask --set controller.mode=robust --overlay " + (dir / "overlay").string());
  ASSERT_EQ(r.status, 0) << r.err;
  const auto lines = lines_of(r.out);
  ASSERT_EQ(lines.size(), 4u);
  int with_row = 0;
  for (const auto& l : lines) {
    EXPECT_TRUE(l["cluster"].is_null());  // the paper's gap is not the robust follower's
    if (!l.contains("row")) continue;
    ++with_row;
    EXPECT_GT(l["row"]["half_width_m"].get<double>(), 0.1);
    EXPECT_LT(std::abs(l["row"]["lateral_m"].get<double>()), 1.0);
  }
  EXPECT_GT(with_row, 0);
  EXPECT_TRUE(std::filesystem::exists(dir / "overlay/000003_overlay.png"));
}

// Bad input: exit status 2 and a message naming the file; nothing on stdout.
class ReplayBadInput : public ::testing::Test {
 protected:
  ScratchDir dir{"replay_bad"};
  void write_depth(const std::string& name, int type = CV_16UC1, int w = 32) {
    cv::imwrite((dir / name).string(), cv::Mat(24, w, type, cv::Scalar(1000)));
  }
  void expect_bad(const std::string& args, const std::string& message) {
    const auto r = run_lavender(args);
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_THAT(r.err, HasSubstr(message));
    EXPECT_EQ(r.out, "");
  }
};

TEST_F(ReplayBadInput, MissingFolder) { expect_bad("replay /nonexistent/rec", "/nonexistent/rec: no such folder"); }

TEST_F(ReplayBadInput, EmptyFolderOrAFile) {
  expect_bad("replay " + dir.path().string(), dir.path().string() + ": the folder is empty");
  std::ofstream(dir / "notes.txt") << "no frames here";
  expect_bad("replay " + (dir / "notes.txt").string(), "notes.txt: is a file, not a recording folder");
}

TEST_F(ReplayBadInput, NoFrames) {
  std::ofstream(dir / "notes.txt") << "no frames here";
  expect_bad("replay " + dir.path().string(), "no frames");
}

TEST_F(ReplayBadInput, EmptyImageFile) {
  write_depth("000000_depth.png");
  std::ofstream(dir / "000000_mask.png").close();
  expect_bad("replay " + dir.path().string() + " --segmenter mask", "000000_mask.png: the file is empty");
}

TEST_F(ReplayBadInput, OverlayFolderThatCannotBeCreated) {
  write_depth("000000_depth.png");
  cv::imwrite((dir / "000000_mask.png").string(), cv::Mat::zeros(24, 32, CV_8UC1));
  expect_bad("replay " + dir.path().string() + " --segmenter mask --overlay /proc/x",
             "--overlay /proc/x: cannot create the folder (No such file or directory)");
}

TEST_F(ReplayBadInput, MissingPartnerFiles) {
  write_depth("000000_depth.png");
  expect_bad("replay " + dir.path().string() + " --segmenter mask", "000000_mask.png: missing");
  expect_bad("replay " + dir.path().string() + " --segmenter colour", "000000_rgb.png: missing");
  cv::imwrite((dir / "000000_mask.png").string(), cv::Mat::zeros(24, 32, CV_8UC1));
  cv::imwrite((dir / "000001_mask.png").string(), cv::Mat::zeros(24, 32, CV_8UC1));
  expect_bad("replay " + dir.path().string() + " --segmenter mask", "000001_depth.png: missing");
}

// no_mask.txt (what export-bag writes for a coverage bag's headland frames):
// with the recorded masks, its frames are skipped and counted, the others
// need their mask; the colour segmenter replays them all.
TEST(Replay, FramesListedWithoutAMaskAreSkippedWithTheirReason) {
  ScratchDir dir{"replay_no_mask"};
  for (int i = 0; i < 4; ++i) {
    char stem[16];
    std::snprintf(stem, sizeof stem, "%06d", i);
    cv::imwrite((dir / (std::string(stem) + "_depth.png")).string(), cv::Mat(24, 32, CV_16UC1, cv::Scalar(1000)));
    cv::imwrite((dir / (std::string(stem) + "_rgb.png")).string(), cv::Mat(24, 32, CV_8UC3, cv::Scalar(40, 160, 60)));
    if (i == 0 || i == 3) cv::imwrite((dir / (std::string(stem) + "_mask.png")).string(), cv::Mat::zeros(24, 32, CV_8UC1));
  }
  std::ofstream(dir / "no_mask.txt") << "000001\n000002\n";
  auto r = run_lavender("replay " + dir.path().string() + " --segmenter mask");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("2 frame(s) without a mask skipped (recorded where nothing segmented"));
  EXPECT_THAT(r.out, HasSubstr("\"frame\":0,"));
  EXPECT_THAT(r.out, HasSubstr("\"frame\":3,"));
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 2);
  r = run_lavender("replay " + dir.path().string() + " --segmenter colour");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 4);
}

TEST_F(ReplayBadInput, MaskMissingFromAFrameThatNoMaskListDoesNotList) {
  write_depth("000000_depth.png");
  write_depth("000001_depth.png");
  cv::imwrite((dir / "000000_mask.png").string(), cv::Mat::zeros(24, 32, CV_8UC1));
  const std::string d = dir.path().string();
  expect_bad("replay " + d + " --segmenter mask", "000001_mask.png: missing (frame 000001 has other files but not "
                                                  "this one, and no_mask.txt does not list it");
  std::ofstream(dir / "no_mask.txt") << "000000\n";
  expect_bad("replay " + d + " --segmenter mask", "no_mask.txt: lists frame 000000, which has 000000_mask.png");
  std::ofstream(dir / "no_mask.txt") << "000001\n7\n";
  expect_bad("replay " + d + " --segmenter mask", "no_mask.txt:2: '7' is not a frame of the folder");
  std::ofstream(dir / "no_mask.txt") << "frame 1\n";
  expect_bad("replay " + d + " --segmenter mask", "no_mask.txt:1: 'frame 1' is not a frame number");
}

TEST_F(ReplayBadInput, DepthThatIsNot16Bit) {
  write_depth("000000_depth.png", CV_8UC1);
  cv::imwrite((dir / "000000_mask.png").string(), cv::Mat::zeros(24, 32, CV_8UC1));
  expect_bad("replay " + dir.path().string() + " --segmenter mask", "000000_depth.png: depth must be a single-channel 16-bit PNG");
}

TEST_F(ReplayBadInput, SizesDifferWithinAFrame) {
  write_depth("000000_depth.png");
  cv::imwrite((dir / "000000_mask.png").string(), cv::Mat::zeros(24, 30, CV_8UC1));
  expect_bad("replay " + dir.path().string() + " --segmenter mask", "000000_mask.png: is 30x24 but its depth image");
}

TEST_F(ReplayBadInput, UnreadableFile) {
  write_depth("000000_depth.png");
  std::ofstream(dir / "000000_mask.png") << "not a png";
  expect_bad("replay " + dir.path().string() + " --segmenter mask", "000000_mask.png: not a PNG image");
}

TEST_F(ReplayBadInput, BadKeysAndOptions) {
  write_depth("000000_depth.png");
  cv::imwrite((dir / "000000_mask.png").string(), cv::Mat::zeros(24, 32, CV_8UC1));
  const std::string d = dir.path().string();
  expect_bad("replay " + d + " --segmenter mask --set controller.window=0", "--set: controller.window: must be an integer >= 1, got 0");
  expect_bad("replay " + d + " --segmenter mask --set controller.windw=3", "--set: controller.windw: unknown key");
  expect_bad("replay " + d + " --segmenter magic", "perception.segmenter: must be one of");
  expect_bad("replay " + d + " --frobnicate", "unknown option --frobnicate");
  expect_bad("replay " + d + " --config /nonexistent.yaml", "/nonexistent.yaml: no such file");
  std::ofstream(dir / "empty.yaml") << "# nothing\n";
  expect_bad("replay " + d + " --segmenter mask --config " + (dir / "empty.yaml").string(), "empty.yaml: the file is empty");
  std::ofstream(dir / "c.yaml") << "controller:\n  depth_threshold_m: -1\n";
  expect_bad("replay " + d + " --segmenter mask --config " + (dir / "c.yaml").string(),
             "c.yaml: controller.depth_threshold_m: must be > 0, got -1");
}

}  // namespace
}  // namespace lavender
