// A long-lived worker's runs: each opened from its RunCache (open_run.h),
// which keeps the render Context, segmenters, robot models, plant meshes
// and the last few fields from run to run, and its files written into the
// run's folder. A run gives the same bytes whether its worker is fresh or
// has run many others (tests/campaign/worker_test.cc). With
// controller.mode external, its runs' drivers are processes it starts and,
// with keep: worker, keeps (sim/external_driver.h).
//
// Threading: one thread at a time (the render Context's rule).
#pragma once

#include <cstddef>
#include <filesystem>
#include <vector>

#include "lavender/sim/external_driver.h"
#include "lavender/sim/open_run.h"
#include "lavender/sim/recorder.h"
#include "lavender/sim/report.h"
#include "lavender/sim/run_plan.h"

namespace lavender::campaign {

// Writes an ended run's folder into `run_dir` (made if missing):
// trajectory.csv, trajectory.tum, events.jsonl (a row every `every_ticks`
// ticks, report.h), trajectory.png and, last, result.json, whose presence
// marks the run finished; sets result.timing.output_s. Returns the texts
// written.
sim::RunFileTexts write_run_folder(const std::filesystem::path& run_dir, sim::RunResult& result,
                                   const field::Field& field, int every_ticks);

class Worker {
 public:
  // `max_fields`: how many fields (with their physics and render scenes) to
  // keep; the least recently used goes first. `make_recorders`: the
  // recorders a run asks for (recorder.h); none, or none asked for, runs
  // plain simulate().
  // `loaded`: what planning loaded (plan.h), used instead of loading it again.
  explicit Worker(sim::SegmenterFactory make_segmenter, std::size_t max_fields = 2, sim::RecorderFactory make_recorders = {},
                  std::shared_ptr<const sim::LoadedInputs> loaded = nullptr);

  // Builds the segmenters these runs need, ahead of any run (its time
  // counts towards the next run's set-up): throws what the factory throws
  // (InputError for weights that do not load).
  void prepare(const std::vector<const sim::RunPlan*>& runs) { cache_.prepare(runs); }

  // Runs `plan` and writes its files into `run_dir` (created if missing):
  // the recorders' files (run.bag, run.mp4) as the run ends, then
  // trajectory.csv, trajectory.tum, events.jsonl, trajectory.png and, last,
  // result.json, whose presence marks the run finished. Returns the result
  // and the texts written. Exceptions propagate; nothing is cached from a
  // part that threw.
  struct Finished {
    sim::RunResult result;
    sim::RunFileTexts files;
  };
  Finished run(const sim::RunPlan& plan, const std::filesystem::path& run_dir, const sim::ProgressFn& progress = {});

  std::size_t fields_cached() const { return cache_.fields_cached(); }

  // Ends the external processes it keeps (keep: worker), before it stops.
  void close() { externals_.close_all(); }

 private:
  sim::RunCache cache_;
  sim::ExternalControllers externals_;  // controller.mode: external
  sim::RecorderFactory make_recorders_;
};

}  // namespace lavender::campaign
