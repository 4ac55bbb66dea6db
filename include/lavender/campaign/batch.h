// Runs a flat list of runs, N at a time, on N long-lived worker processes.
//
// A batch is one list of items, each a run and the folder its files go to,
// whatever variants of a sweep they belong to: the workers take items in
// list order and N runs stay in flight across variant boundaries. The
// parent forks the workers once, after planning, so each holds the whole
// list; each keeps a Worker (worker.h: its GL context, segmenters and
// fields) and runs item after item as the parent hands them out.
//
// Processes keep runs isolated: a worker that crashes (a signal, an abort
// in a library) or falls silent for BatchOptions::stall_timeout_s has its
// run recorded as kError with the reason, and a fresh worker takes its
// place; the other runs go on. A run's result does not depend on N, on its
// worker's earlier runs or on the order runs finish in.
//
// Each run writes its files atomically into its folder, result.json last:
// a run with a result.json is finished, and `resume` skips it when its
// configuration is unchanged.
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "lavender/sim/run_plan.h"
#include "lavender/campaign/worker.h"

namespace lavender::campaign {

struct BatchItem {
  const sim::RunPlan* run = nullptr;   // outlives the batch
  std::filesystem::path dir;      // the run's folder
  std::string label;              // in progress lines, e.g. "variant_003/run_00_seed_1"
};

// Items for `runs`, each in dir/<run id>/, labelled with `prefix` + id.
std::vector<BatchItem> batch_items(const std::vector<sim::RunPlan>& runs, const std::filesystem::path& dir,
                                   const std::string& prefix = "");

struct BatchOptions {
  int jobs = 1;                  // runs at once: worker processes
  bool resume = false;           // skip runs whose result.json matches their configuration
  bool progress_bar = false;     // a live bar (a terminal); else one line per finished run
  double stall_timeout_s = 600;  // a running worker silent this long is killed as hung
  std::size_t fields_per_worker = 2;  // fields each worker keeps (worker.h)
  sim::RecorderFactory make_recorders = {};  // what each run records besides its files (recorder.h)
  std::shared_ptr<const sim::LoadedInputs> loaded = {};  // what planning loaded (plan.h), or null
  // Called as an item is handed to a worker.
  std::function<void(std::size_t item)> on_start = {};
  // Called with every progress report of a run in flight: its item, the
  // worker's process id, the simulated seconds so far (for callers that
  // watch workers; the tests kill one).
  std::function<void(std::size_t item, int worker_pid, double sim_s)> on_progress = {};
};

// A finished item: its index in the list, its result (with its trajectory
// as trajectory.csv holds it; none for a resumed run) and whether it was
// resumed rather than run.
using ResultFn = std::function<void(std::size_t item, sim::RunResult&& result, bool resumed)>;

class Batch {
 public:
  // Finds what `resume` skips and starts the workers the rest need; each
  // builds the segmenters of every item before any run starts. Throws
  // InputError when one cannot be built (weights that do not load): no run
  // has started and nothing has been written.
  Batch(const std::vector<BatchItem>& items, BatchOptions options, sim::SegmenterFactory make_segmenter);
  ~Batch();  // stops the workers
  Batch(const Batch&) = delete;
  Batch& operator=(const Batch&) = delete;

  std::size_t to_run() const;  // items not resumed

  // Runs every item not resumed; `on_result` hears of each item once:
  // the resumed ones first, in list order, then the others as they finish.
  void run(const ResultFn& on_result);

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

// Everything at once: a Batch, run, with the results in item order.
std::vector<sim::RunResult> run_batch(const std::vector<BatchItem>& items, const BatchOptions& options,
                                 const sim::SegmenterFactory& make_segmenter);

}  // namespace lavender::campaign
