#include "lavender/video/recorder.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <system_error>
#include <vector>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "lavender/replay/overlay.h"
#include "lavender/sim/coverage.h"

namespace lavender::video {
namespace {

namespace fs = std::filesystem;

constexpr int kTopWidth = 220;  // px of the top view beside the decision
constexpr int kMargin = 10;
// BGR, the top view's (field/top_view.h) darker cousins.
struct Colours {
  cv::Scalar background{30, 30, 30}, soil{60, 75, 95}, canopy{90, 160, 90}, core{30, 55, 95};
  cv::Scalar centerline{255, 180, 0}, path{0, 200, 255}, robot{255, 255, 255};
};
const Colours kColour;

int even(int n) { return n + (n & 1); }

// The corridors seen from above, forward (the row's +x) up, left (+y) left:
// one corridor, or a coverage run's whole route with its headlands.
class TopView {
 public:
  TopView(const field::Field& f, const std::vector<int>& corridors, double pad_x, int height) {
    double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
    for (int corridor : corridors) {
      for (const auto& p : f.corridors.at(static_cast<std::size_t>(corridor)).centerline.points()) {
        x0 = std::min(x0, p.x()), x1 = std::max(x1, p.x()), y0 = std::min(y0, p.y()), y1 = std::max(y1, p.y());
      }
    }
    const double pad_y = std::max(f.row_pitch_m, 0.5);
    x0 -= pad_x, x1 += pad_x, y0 -= pad_y, y1 += pad_y;
    ppm_ = std::min((height - 2.0 * kMargin) / (x1 - x0), (kTopWidth - 2.0 * kMargin) / (y1 - y0));
    x_top_ = x1, y_left_ = y1;
    base_ = cv::Mat(height, kTopWidth, CV_8UC3, kColour.background);
    cv::rectangle(base_, px({x1, y1}), px({x0, y0}), kColour.soil, cv::FILLED);
    for (const field::Instance& p : f.plants) {
      if (p.position.x() < x0 || p.position.x() > x1 || p.position.y() < y0 || p.position.y() > y1) continue;
      const cv::Point c = px(p.position.head<2>());
      cv::circle(base_, c, std::max(1, static_cast<int>(p.canopy_radius_m * ppm_)), kColour.canopy, cv::FILLED, cv::LINE_AA);
      cv::circle(base_, c, std::max(1, static_cast<int>(p.core_radius_m * ppm_)), kColour.core, cv::FILLED, cv::LINE_AA);
    }
    for (int corridor : corridors) {
      std::vector<cv::Point> centre;
      for (const auto& p : f.corridors.at(static_cast<std::size_t>(corridor)).centerline.points()) centre.push_back(px(p));
      cv::polylines(base_, centre, false, kColour.centerline, 1, cv::LINE_AA);
    }
  }

  cv::Point px(const Eigen::Vector2d& p) const {
    return {kMargin + static_cast<int>(std::lround((y_left_ - p.y()) * ppm_)),
            kMargin + static_cast<int>(std::lround((x_top_ - p.x()) * ppm_))};
  }

  // The field with the path so far and the robot at its end.
  cv::Mat draw(const std::vector<cv::Point>& path, const geometry::Pose2& pose) const {
    cv::Mat out = base_.clone();
    if (path.size() > 1) cv::polylines(out, path, false, kColour.path, 2, cv::LINE_AA);
    const cv::Point at = px({pose.x, pose.y});
    const cv::Point ahead = px({pose.x + 0.4 * std::cos(pose.yaw), pose.y + 0.4 * std::sin(pose.yaw)});
    cv::circle(out, at, 4, kColour.robot, cv::FILLED, cv::LINE_AA);
    cv::line(out, at, ahead, kColour.robot, 2, cv::LINE_AA);
    return out;
  }

 private:
  double ppm_ = 1, x_top_ = 0, y_left_ = 0;
  cv::Mat base_;
};

class VideoRecorder final : public sim::RunRecorder {
 public:
  explicit VideoRecorder(const fs::path& run_dir) : part_(run_dir / "run.part.mp4"), final_(run_dir / "run.mp4") {}
  ~VideoRecorder() override {
    if (!writer_.isOpened()) return;
    writer_.release();
    std::error_code ignored;
    fs::remove(part_, ignored);
  }

  void begin(sim::RunState& run) override {
    // The video shows colour even when the segmenter does not read it.
    run.render_all_outputs();
    const cv::Size mask(run.params().perception.width, run.params().perception.height);
    const cv::Size decision = replay::decision_picture_size(mask);
    const FrameSize size = video_frame_size(mask.width, mask.height);
    size_ = {size.width, size.height};
    // A coverage run's whole route, headlands included.
    const field::Field& field = run.world().field;
    const double pad_x = run.params().coverage ? field.headland_m : 0.5;
    top_ = std::make_unique<TopView>(field, run.course().corridors(), pad_x, decision.height);
    // H.264, which browsers play (the results' report.html shows it);
    // MPEG-4 Part 2 where FFmpeg has no H.264 encoder.
    const double fps = run.params().loop.camera_rate_hz;
    if (!writer_.open(part_.string(), cv::CAP_FFMPEG, cv::VideoWriter::fourcc('a', 'v', 'c', '1'), fps, size_) &&
        !writer_.open(part_.string(), cv::CAP_FFMPEG, cv::VideoWriter::fourcc('m', 'p', '4', 'v'), fps, size_)) {
      throw std::runtime_error(part_.string() + ": OpenCV's FFmpeg backend can write neither H.264 nor mp4v video");
    }
  }

  void after(sim::Stage stage, const sim::RunState& run) override {
    if (stage == sim::Stage::kRecord && !run.result().trajectory.empty()) {
      const sim::Sample& s = run.result().trajectory.back();
      const cv::Point p = top_->px({s.pose.x, s.pose.y});
      if (path_.empty() || path_.back() != p) path_.push_back(p);
      return;
    }
    if (stage != sim::Stage::kDecide || !run.camera_tick()) return;
    // Headland frames have no mask (nothing segments them): they are drawn
    // over an empty one of the perception size, so every frame has one size.
    const cv::Size perception(run.params().perception.width, run.params().perception.height);
    const cv::Mat mask = run.mask().empty() ? cv::Mat::zeros(perception, CV_8UC1) : run.mask();
    cv::Mat rgb;
    cv::resize(run.frame().rgb, rgb, perception, 0, 0, cv::INTER_AREA);
    const cv::Mat decision = replay::draw_decision(rgb, mask, run.decision(), run.params().controller);
    cv::Mat frame(size_, CV_8UC3, kColour.background);
    decision.copyTo(frame(cv::Rect(0, 0, decision.cols, decision.rows)));
    const cv::Mat top = top_->draw(path_, run.robot().pose);
    top.copyTo(frame(cv::Rect(decision.cols, 0, top.cols, top.rows)));
    writer_.write(frame);
  }

  void end(const sim::RunResult&) override {
    writer_.release();
    fs::rename(part_, final_);
  }

 private:
  const fs::path part_, final_;
  cv::VideoWriter writer_;
  cv::Size size_;
  std::unique_ptr<TopView> top_;
  std::vector<cv::Point> path_;
};

}  // namespace

FrameSize video_frame_size(int perception_width, int perception_height) {
  const cv::Size d = replay::decision_picture_size({perception_width, perception_height});
  // Even sides: MPEG-4's chroma is subsampled by two.
  return {even(d.width + kTopWidth), even(d.height)};
}

std::unique_ptr<sim::RunRecorder> make_video_recorder(const fs::path& run_dir) {
  return std::make_unique<VideoRecorder>(run_dir);
}

}  // namespace lavender::video
