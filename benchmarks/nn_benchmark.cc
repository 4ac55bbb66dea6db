// One 224 x 224 inference of the segmentation network (RGB in, mask out), for
// Large and Small at 1 and 2 torch threads, with the low-level branch at
// stride 4 (the default) and 8 (the LR-ASPP paper's). Targets on the 2-core CI machine:
// Large <= 10 ms, Small <= 4 ms median at one thread. Run with
// --benchmark_repetitions=N --benchmark_report_aggregates_only=true for medians.
#include <benchmark/benchmark.h>

#include <opencv2/core.hpp>

#include "lavender/nn/model.h"

namespace {

void BM_Inference(benchmark::State& state) {
  const char* arch = state.range(0) == 0 ? "large" : "small";
  lavender::nn::set_threads(static_cast<int>(state.range(1)));
  const int low_stride = static_cast<int>(state.range(2));
  const lavender::nn::SegmentationModel model(lavender::nn::ModelConfig{arch, low_stride}, 1);
  cv::Mat rgb(224, 224, CV_8UC3);
  cv::randu(rgb, 0, 255);  // speed does not depend on the content
  model.predict_mask(rgb);  // first call folds batch norm; not timed
  for (auto _ : state) benchmark::DoNotOptimize(model.predict_mask(rgb).data);
  state.SetLabel(std::string(arch) + ", " + std::to_string(state.range(1)) + " thread(s), low stride " +
                 std::to_string(low_stride));
}

BENCHMARK(BM_Inference)
    ->ArgNames({"small", "threads", "low_stride"})
    ->Args({0, 1, 4})
    ->Args({0, 2, 4})
    ->Args({1, 1, 4})
    ->Args({1, 2, 4})
    ->Args({0, 1, 8})
    ->Args({1, 1, 8})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0);

}  // namespace
