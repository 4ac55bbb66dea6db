#include "lavender/bag/recorder.h"

#include <system_error>

#include "lavender/bag/topics.h"
#include "lavender/io/images.h"
#include "lavender/render/camera.h"
#include "ros_io.h"

namespace lavender::bag {
namespace {

namespace fs = std::filesystem;

// The renderer's intrinsics in ROS's convention: its pixel centres are at
// half-integers (render/camera.h), ROS's at whole numbers, so the principal
// point moves by half a pixel; fx and fy are the same numbers.
ros_io::CameraInfo camera_info(const render::CameraParams& camera) {
  const render::Intrinsics k = render::intrinsics(camera);
  return {k.width, k.height, k.fx, k.fy, k.cx - 0.5, k.cy - 0.5, frame::kOptical};
}

// camera_link (x forward, y left, z up) from the optical frame (z forward,
// x right, y down): the columns are the optical axes.
Eigen::Isometry3d camera_from_optical() {
  Eigen::Matrix3d r;
  r << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = r;
  return t;
}

// Depth in mm as the bag holds it, with one exception: a pixel whose
// rounding would move it across the controller's depth cut (within half a
// mm of controller.depth_threshold_m) is rounded to its own side instead,
// one mm off at most, so that a replay of the bag decides as the loop did.
cv::Mat depth_mm_keeping_cut(const cv::Mat& depth_m, double threshold_m) {
  cv::Mat mm = io::depth_mm_from_m(depth_m);
  const float cut = static_cast<float>(threshold_m);  // as control/histogram.cc compares
  const auto kept = [cut](float m) { return m > 0.0f && m <= cut; };
  for (int i = 0; i < mm.rows; ++i) {
    const float* d = depth_m.ptr<float>(i);
    auto* o = mm.ptr<std::uint16_t>(i);
    for (int j = 0; j < mm.cols; ++j) {
      const bool want = kept(d[j]);
      // The value replay reads back (io::depth_m_from_mm).
      const auto back = [&] { return static_cast<float>(o[j] / 1000.0); };
      if (kept(back()) == want || o[j] == 0) continue;
      if (want) --o[j]; else ++o[j];
    }
  }
  return mm;
}

class BagRecorder final : public sim::RunRecorder {
 public:
  explicit BagRecorder(const fs::path& run_dir) : part_(run_dir / "run.bag.part"), final_(run_dir / "run.bag") {}
  ~BagRecorder() override {
    if (!bag_) return;
    // The run threw: no bag.
    try {
      bag_->close();
    } catch (...) {
    }
    std::error_code ignored;
    fs::remove(part_, ignored);
  }

  void begin(const sim::World&, sim::RunState& run) override {
    // The bag holds colour even when the segmenter does not read it.
    run.outputs = render::RenderOutputs::kAll;
    every_ = run.params.loop.trajectory_every_ticks;
    bag_ = std::make_unique<ros_io::Writer>(part_.string());
    bag_->tf(topics_.tf_static, 0,
             {{frame::kBase, frame::kCamera, render::base_from_camera(run.params.camera.mount)},
              {frame::kCamera, frame::kOptical, camera_from_optical()}});
  }

  void after(sim::Stage stage, const sim::World&, const sim::RunState& run) override {
    const double t = run.t_s();
    switch (stage) {
      case sim::Stage::kSense:
        if (!run.camera_tick) return;
        bag_->image(topics_.rgb, t, run.frame.rgb, "rgb8", frame::kOptical);
        bag_->image(topics_.depth, t, depth_mm_keeping_cut(run.frame.depth_m, run.params.controller.depth_threshold_m),
                    "16UC1", frame::kOptical);
        bag_->camera_info(topics_.camera_info, t, camera_info(run.params.camera));
        bag_->image(topics_.labels, t, run.frame.label, "mono8", frame::kOptical);
        return;
      case sim::Stage::kPerceive:
        // A coverage run has no mask on the headland (nothing segments there).
        if (run.camera_tick && !run.mask.empty()) bag_->image(topics_.mask, t, run.mask * 255, "mono8", frame::kOptical);
        return;
      case sim::Stage::kDecide:
        if (run.camera_tick) bag_->twist(topics_.cmd_vel, t, run.decision.command.v, run.decision.command.omega);
        return;
      case sim::Stage::kRecord:
        // The rows of trajectory.csv: the sample of tick k is its row k - 1.
        if ((run.tick - 1) % every_ == 0) write_poses(run, t);
        return;
      default:
        return;
    }
  }

  void end(const sim::RunResult&) override {
    bag_->close();
    bag_.reset();
    fs::rename(part_, final_);
  }

 private:
  void write_poses(const sim::RunState& run, double t) {
    const physics::RobotState& s = run.physics->robot_state();
    bag_->odometry(topics_.ground_truth, t, {frame::kWorld, frame::kBase, s.world_from_base}, s.velocity_in_base,
                   s.angular_velocity_in_base);
    // Wheel odometry (sim/odometry.h): planar, from the start pose, drifting.
    const sim::Odometry& o = run.odometry.state();
    Eigen::Isometry3d odom_from_base = Eigen::Isometry3d::Identity();
    odom_from_base.translate(Eigen::Vector3d(o.pose.x, o.pose.y, 0.0));
    odom_from_base.rotate(Eigen::AngleAxisd(o.pose.yaw, Eigen::Vector3d::UnitZ()));
    const ros_io::Transform odom{frame::kOdom, frame::kBase, odom_from_base};
    bag_->odometry(topics_.odom, t, odom, {o.v_mps, 0, 0}, {0, 0, o.omega_radps});
    bag_->tf(topics_.tf, t, {odom});
  }

  const fs::path part_, final_;
  const Topics topics_;
  std::unique_ptr<ros_io::Writer> bag_;
  std::int64_t every_ = 1;
};

}  // namespace

std::unique_ptr<sim::RunRecorder> make_bag_recorder(const fs::path& run_dir) {
  return std::make_unique<BagRecorder>(run_dir);
}

}  // namespace lavender::bag
