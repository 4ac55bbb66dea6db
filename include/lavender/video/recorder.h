// A run as a video (run.mp4 in the run's folder, H.264 'avc1' through OpenCV's
// FFmpeg backend (libx264), or MPEG-4 Part 2 'mp4v' where FFmpeg has no H.264
// encoder, at the camera rate): per camera frame, the
// decision's picture as `lavender replay --overlay` draws it (the frame with
// the mask and the depth cut tinted, the chosen gap, the histogram, d, v and
// omega) beside a top view of the corridor with the path so far. Written as
// the run goes, under a temporary name (run.part.mp4: FFmpeg picks the
// container by extension) renamed at the end: a killed run leaves no run.mp4.
#pragma once

#include <filesystem>
#include <memory>

#include "lavender/sim/recorder.h"

namespace lavender::video {

std::unique_ptr<sim::RunRecorder> make_video_recorder(const std::filesystem::path& run_dir);

// The size of the video's frames for a perception size (width x height).
struct FrameSize {
  int width = 0, height = 0;
};
FrameSize video_frame_size(int perception_width, int perception_height);

}  // namespace lavender::video
