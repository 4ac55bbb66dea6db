// A scenario's runs driven to their reports: the plan's runs (or a shard's
// part of them) listed under an output folder, run by a Batch of worker
// processes, each variant's table, plots and summary written as its last
// run ends and, for a sweep, sweep.csv and its pictures at the end. What
// `lavender run` does once it has checked its options and locked its
// folder; a caller other than the program runs a sweep the same way.
//
//   campaign::Campaign c(plan, "results/smoke", options, nn::make_segmenter);
//   const campaign::CampaignOutcome done = c.run();
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "lavender/campaign/batch.h"
#include "lavender/campaign/plan.h"
#include "lavender/campaign/shard.h"
#include "lavender/sim/open_run.h"
#include "lavender/sim/outline.h"
#include "lavender/sim/recorder.h"

namespace lavender::campaign {

struct CampaignOptions {
  int jobs = 1;                       // worker processes
  bool resume = false;                // keep runs that finished with the same settings (batch.h)
  bool progress_bar = false;          // a live bar; else a line per finished run
  std::optional<ShardSpec> shard;     // only this part of the run list, and shard.json
  sim::RecorderFactory make_recorders = {};
};

struct CampaignOutcome {
  std::string printed;     // the table (the last variant's), the sweep's CSV, or the shard's partial table
  bool any_error = false;  // a run ended as an error
  double wall_s = 0;       // from the first run handed out to the last report
};

class Campaign {
 public:
  // Lists the runs under `out` (a shard's share) and starts the workers,
  // which build the segmenters: throws InputError when one cannot be built
  // (weights that do not load), before any run and with nothing written.
  Campaign(const Plan& plan, std::filesystem::path out, CampaignOptions options, sim::SegmenterFactory make_segmenter);
  ~Campaign();
  Campaign(const Campaign&) = delete;
  Campaign& operator=(const Campaign&) = delete;

  const sim::PlanOutline& outline() const { return outline_; }
  std::size_t listed() const { return items_.size(); }  // the runs this campaign owns
  std::size_t to_run() const;                          // of those, not resumed

  // A shard's shard.json, naming the whole plan (its hash, the inputs of
  // every run) so that `lavender merge` can tell the parts belong together:
  // `scenario` and `sets` are how the command planned it.
  void write_shard_manifest(const std::string& scenario, const std::vector<std::string>& sets) const;

  // Runs every listed run not resumed and writes the reports.
  CampaignOutcome run();

 private:
  struct VariantProgress;
  const Plan& plan_;
  sim::PlanOutline outline_;
  std::filesystem::path out_;
  CampaignOptions options_;
  std::vector<BatchItem> items_;
  std::vector<std::size_t> variant_of_;  // each item's variant
  std::vector<VariantProgress> variants_;
  std::unique_ptr<Batch> batch_;
};

}  // namespace lavender::campaign
