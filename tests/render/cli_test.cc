// `lavender render`, run as a user runs it.
#include <gtest/gtest.h>

#include "cli.h"
#include "lavender/io/files.h"
#include "lavender/io/images.h"

namespace lavender::render {
namespace {

using lavender::testing::run_lavender;
using lavender::testing::ScratchDir;

const std::string kWorld = std::string(LAVENDER_SOURCE_DIR) + "/worlds/smoke.yaml";

TEST(RenderCommand, WritesTheFramesAndRepeatsThemExactly) {
  ScratchDir dir("render_cli");
  // At the row start, in the corridor (y = pitch / 2), facing along it.
  const std::string args = "render " + kWorld + " --pose 0.2,0.725,0 --seed 3 --out ";
  const auto a = run_lavender(args + (dir / "a").string());
  ASSERT_EQ(a.status, 0) << a.err;
  const auto b = run_lavender(args + (dir / "b").string());
  ASSERT_EQ(b.status, 0) << b.err;
  for (const char* f : {"rgb.png", "depth.png", "label.png", "depth_vis.png", "label_vis.png", "render.json"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / "a" / f)) << f;
  }
  for (const char* f : {"rgb.png", "depth.png", "label.png"}) {
    EXPECT_EQ(io::read_file(dir / "a" / f), io::read_file(dir / "b" / f)) << f;
  }
  const cv::Mat depth = io::read_depth_mm_png(dir / "a/depth.png");
  ASSERT_EQ(depth.rows, 224);
  ASSERT_EQ(depth.cols, 224);
  double lo = 0, hi = 0;
  cv::minMaxLoc(depth, &lo, &hi);
  EXPECT_EQ(lo, 0.0);   // the sky reads nothing
  EXPECT_LE(hi, 10.0);  // nor does anything past depth_max_m
  EXPECT_GT(hi, 1.0);
}

TEST(RenderCommand, OtherSizesOnRequest) {
  ScratchDir dir("render_cli_size");
  const auto r = run_lavender("render " + kWorld + " --pose 0.2,0.725,0 --set camera.width=640 --set camera.height=480 --out " +
                              dir.path().string());
  ASSERT_EQ(r.status, 0) << r.err;
  const cv::Mat rgb = io::read_rgb(dir / "rgb.png");
  EXPECT_EQ(rgb.cols, 640);
  EXPECT_EQ(rgb.rows, 480);
}

TEST(RenderCommand, BadInputExitsWithStatus2) {
  ScratchDir dir("render_cli_bad");
  const std::string out = " --out " + dir.path().string();
  auto r = run_lavender("render " + kWorld + " --pose 1,2" + out);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--pose: must be x,y,yaw"), std::string::npos) << r.err;
  r = run_lavender("render " + kWorld + " --pose 1,2,0 --set camera.widht=3" + out);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("camera.widht: unknown key"), std::string::npos) << r.err;
  r = run_lavender("render " + kWorld + " --pose 1,2,0 --set camera.depth_min_m=20" + out);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("camera.depth_max_m: must be > depth_min_m"), std::string::npos) << r.err;
  r = run_lavender("render " + kWorld + " --pose 1,2,0 --set render.lod_far_m=2" + out);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--set: render.lod_far_m: must be >= lod_coarse_m (3), got 2"), std::string::npos) << r.err;
  r = run_lavender("render " + kWorld + " --pose 1,2,0" + out + " --seed -1");
  EXPECT_EQ(r.status, 2);
  r = run_lavender("render " + kWorld + " --pose 1,2,0");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--out DIR is required"), std::string::npos) << r.err;
  r = run_lavender("render " + kWorld + " --pose 1,2,0 --out /proc/x");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--out /proc/x: cannot create the folder (No such file or directory)"), std::string::npos) << r.err;
  r = run_lavender("render " + dir.path().string() + " --pose 1,2,0 --out " + (dir / "out").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find(dir.path().string() + ": is a folder, not a world file"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
}

}  // namespace
}  // namespace lavender::render
