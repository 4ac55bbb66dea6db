// One 224 x 224 inference of the segmentation network (RGB in, mask out), for
// Large and Small at 1 and 2 torch threads: freshly initialised with the
// low-level branch at stride 4 (the default) and 8 (the LR-ASPP paper's),
// and the shipped weights (assets/models), loaded as the closed loop loads
// them. Run with --benchmark_repetitions=N --benchmark_report_aggregates_only=true
// for medians.
#include <benchmark/benchmark.h>

#include <string>

#include <opencv2/core.hpp>

#include "lavender/nn/model.h"

namespace {

const char* arch_of(const benchmark::State& state) { return state.range(0) == 0 ? "large" : "small"; }

// Times predict_mask, the closed loop's call (NnSegmenter::segment).
void time_predict_mask(benchmark::State& state, const lavender::nn::SegmentationModel& model) {
  cv::Mat rgb(224, 224, CV_8UC3);
  cv::randu(rgb, 0, 255);   // speed does not depend on the content
  model.predict_mask(rgb);  // first call folds batch norm and packs the weights; not timed
  for (auto _ : state) benchmark::DoNotOptimize(model.predict_mask(rgb).data);
}

void BM_Inference(benchmark::State& state) {
  const char* arch = arch_of(state);
  lavender::nn::set_threads(static_cast<int>(state.range(1)));
  const int low_stride = static_cast<int>(state.range(2));
  time_predict_mask(state, lavender::nn::SegmentationModel(lavender::nn::ModelConfig{arch, low_stride}, 1));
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

void BM_ShippedModel(benchmark::State& state) {
  const std::string arch = arch_of(state);
  lavender::nn::set_threads(static_cast<int>(state.range(1)));
  time_predict_mask(state, lavender::nn::SegmentationModel::load(std::string(LAVENDER_SOURCE_DIR) +
                                                                 "/assets/models/lavender_" + arch + ".pt"));
  state.SetLabel("lavender_" + arch + ".pt, " + std::to_string(state.range(1)) + " thread(s)");
}

BENCHMARK(BM_ShippedModel)
    ->ArgNames({"small", "threads"})
    ->Args({1, 1})
    ->Args({1, 2})
    ->Args({0, 1})
    ->Args({0, 2})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0);

}  // namespace
