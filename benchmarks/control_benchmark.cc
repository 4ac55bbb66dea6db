// One step of the histogram controller at 224 x 224 with a window of 3:
// column filter, accumulation, depth cut, histogram, runs, choice, velocity.
#include <benchmark/benchmark.h>

#include "lavender/common/rng.h"
#include "lavender/control/controller.h"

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
