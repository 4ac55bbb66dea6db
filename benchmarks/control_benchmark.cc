// One step of each row follower at 224 x 224. The paper's, with a window of 3:
// column filter, accumulation, depth cut, histogram, runs, choice, velocity.
#include <benchmark/benchmark.h>

#include "lavender/common/rng.h"
#include <cmath>

#include "lavender/control/controller.h"
#include "lavender/control/robust.h"

namespace {

void BM_ControllerStep(benchmark::State& state) {
  using namespace lavender;
  Rng rng(1);
  // Rows of crop on both sides, a gap in the middle, noise, and depth 0.3-6 m.
  std::vector<cv::Mat> masks;
  for (int k = 0; k < 8; ++k) {
    cv::Mat m = cv::Mat::zeros(224, 224, CV_8UC1);
    m.colRange(0, 70 + k).setTo(1);
    m.colRange(150 + k, 224).setTo(1);
    for (int n = 0; n < 500; ++n) m.at<std::uint8_t>(rng.uniform_int(0, 223), rng.uniform_int(0, 223)) = 1;
    masks.push_back(m);
  }
  cv::Mat depth(224, 224, CV_32FC1);
  for (int i = 0; i < 224; ++i) {
    for (int j = 0; j < 224; ++j) depth.at<float>(i, j) = static_cast<float>(rng.uniform(0.3, 6.0));
  }
  control::ControllerParams params;
  params.window = 3;
  control::RowController controller(params);
  std::size_t t = 0;
  for (auto _ : state) {
    auto decision = controller.step(masks[t++ % masks.size()], depth);
    benchmark::DoNotOptimize(decision);
  }
}
BENCHMARK(BM_ControllerStep)->Unit(benchmark::kMicrosecond);

}  // namespace

namespace {

// One step of the robust follower on a frame worked out by ray casting: two
// walls of crop 0.5 m high at y = +-0.5 m in front of the D435-like camera
// (224 x 224, 69.4 x 42.5 degrees, 0.55 m up, 15 degrees down), ground
// elsewhere; about a third of the pixels are crop with a reading. The
// robot moves 0.033 m a step (0.5 m/s at 15 Hz), so that remembered edges
// pile up as in a run; the argument is edge_memory_m in cm (0: none).
void BM_RobustStep(benchmark::State& state) {
  using namespace lavender;
  const int w = 224, h = 224;
  control::CameraGeometry camera{.fx = (w / 2.0) / std::tan(69.4 / 2 * M_PI / 180),
                                 .fy = (h / 2.0) / std::tan(42.5 / 2 * M_PI / 180),
                                 .cx = w / 2.0,
                                 .cy = h / 2.0};
  const double pitch = 15 * M_PI / 180;
  camera.base_from_camera.translation() = Eigen::Vector3d(0.4, 0, 0.55);
  camera.base_from_camera.linear() = Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()).toRotationMatrix();
  cv::Mat mask = cv::Mat::zeros(h, w, CV_8UC1), depth = cv::Mat::zeros(h, w, CV_32FC1);
  const Eigen::Matrix3d R = camera.base_from_camera.linear();
  const Eigen::Vector3d o = camera.base_from_camera.translation();
  for (int i = 0; i < h; ++i) {
    for (int j = 0; j < w; ++j) {
      const Eigen::Vector3d ray_c(1, -(j + 0.5 - camera.cx) / camera.fx, -(i + 0.5 - camera.cy) / camera.fy);
      const Eigen::Vector3d ray = R * ray_c;  // depth 1 along the optical axis
      double t = ray.z() < 0 ? -o.z() / ray.z() : 1e9;  // the ground
      bool crop = false;
      if (std::abs(ray.y()) > 1e-9) {
        const double tw = ((ray.y() > 0 ? 0.5 : -0.5) - o.y()) / ray.y();
        const double z = o.z() + tw * ray.z();
        if (tw > 0 && tw < t && z > 0 && z < 0.5) t = tw, crop = true;
      }
      if (t < 10) depth.at<float>(i, j) = static_cast<float>(t);
      mask.at<std::uint8_t>(i, j) = crop ? 1 : 0;
    }
  }
  control::ControllerParams params;
  params.mode = "robust";
  params.robust.edge_memory_m = state.range(0) / 100.0;
  params.robust.memory_min_half_width_m = 0;  // the walls' corridor is narrower than the default's threshold
  control::RobustRowController follower(params, camera);
  double x = 0;
  for (auto _ : state) {
    auto decision = follower.step(mask, depth, geometry::Pose2{x += 0.033, 0, 0});
    benchmark::DoNotOptimize(decision);
  }
  state.counters["crop_share"] = cv::countNonZero(mask) / double(w * h);
}
BENCHMARK(BM_RobustStep)->ArgName("edge_memory_cm")->Arg(0)->Arg(100)->Unit(benchmark::kMicrosecond);

}  // namespace
