// Runs many runs, N at a time, each in its own process.
//
// A process per run isolates runs completely: each has its own GL context
// (one per thread is the rule), its own Bullet world and its own memory, and
// a run that crashes (a signal, an abort in a library) is recorded with its
// reason while the others go on. Each run writes its files atomically into
// its folder; result.json is written last, so a run with a result.json is
// finished, and --resume skips it when its configuration is unchanged.
#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <vector>

#include "lavender/perception/params.h"
#include "lavender/perception/segmenter.h"
#include "lavender/sim/run.h"

namespace lavender::sim {

using SegmenterFactory = std::function<std::unique_ptr<perception::Segmenter>(const perception::PerceptionParams&)>;

struct BatchOptions {
  int jobs = 1;            // runs at once
  bool resume = false;     // skip runs whose result.json matches their configuration
  bool progress_bar = false;  // a live bar (a terminal); else one line per finished run
};

// Runs `runs` with results under `dir`/<run id>/; returns them in run order,
// without trajectories for resumed runs (read_trajectory() brings them back).
std::vector<RunResult> run_batch(const std::vector<RunPlan>& runs, const std::filesystem::path& dir,
                                 const BatchOptions& options, const SegmenterFactory& make_segmenter);

// One run in this process: load the world, build renderer and segmenter,
// simulate (reporting to `progress`, see simulate()), and write its files.
// Exceptions propagate.
RunResult run_here(const RunPlan& run, const std::filesystem::path& run_dir, const SegmenterFactory& make_segmenter,
                   const ProgressFn& progress = {});

}  // namespace lavender::sim
