// `lavender run --video` writes run.mp4 per run: one frame per camera frame,
// of the size video_frame_size() gives, at the camera rate, and no
// temporary file left behind.
#include <filesystem>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/videoio.hpp>

#include "cli.h"
#include "lavender/video/recorder.h"

namespace lavender {
namespace {

namespace fs = std::filesystem;

TEST(Video, ASmokeRunHasOneFramePerCameraFrame) {
  testing::ScratchDir dir("video_smoke");
  const std::string smoke = std::string(LAVENDER_SOURCE_DIR) + "/scenarios/smoke.yaml";
  const auto r = testing::run_lavender("run " + smoke + " --video --set monitors.time_limit_s=2 --out " +
                                       (dir / "out").string());
  ASSERT_EQ(r.status, 0) << r.err;
  const fs::path run = dir / "out" / "run_00_seed_1";
  ASSERT_TRUE(fs::exists(run / "run.mp4"));
  EXPECT_FALSE(fs::exists(run / "run.part.mp4"));
  EXPECT_FALSE(fs::exists(run / "run.bag"));
  const auto result = nlohmann::json::parse(testing::read_text(run / "result.json"));
  const int frames = result["timing"]["frames"].get<int>();
  ASSERT_GT(frames, 10);

  cv::VideoCapture video((run / "run.mp4").string(), cv::CAP_FFMPEG);
  ASSERT_TRUE(video.isOpened());
  const video::FrameSize size = video::video_frame_size(224, 224);
  EXPECT_EQ(video.get(cv::CAP_PROP_FRAME_WIDTH), size.width);
  EXPECT_EQ(video.get(cv::CAP_PROP_FRAME_HEIGHT), size.height);
  EXPECT_NEAR(video.get(cv::CAP_PROP_FPS), 15.0, 1e-6);
  int read = 0;
  cv::Mat frame, first;
  while (video.read(frame)) {
    ASSERT_EQ(frame.cols, size.width);
    ASSERT_EQ(frame.rows, size.height);
    if (read++ == 0) first = frame.clone();
  }
  EXPECT_EQ(read, frames);
  // Something was drawn: the camera image is not one flat colour.
  cv::Scalar mean, stddev;
  cv::meanStdDev(first(cv::Rect(0, 0, 448, 448)), mean, stddev);
  EXPECT_GT(stddev[0] + stddev[1] + stddev[2], 10.0);
}

}  // namespace
}  // namespace lavender
