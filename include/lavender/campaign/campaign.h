// A scenario's runs driven to their reports: the plan's runs (or a shard's
// part of them) listed under an output folder, run by a Batch of worker
// processes, each variant's table, plots and summary written as its last
// run ends and, for a sweep, sweep.csv and its pictures at the end. What
// `lavender run` does once it has checked its options and locked its
// folder; a caller other than the program runs a sweep the same way.
//
//   campaign::Campaign c(plan, "results/smoke", options, nn::make_segmenter);
//   const campaign::CampaignOutcome done = c.run();
//
// run_scenario() below is the whole of `lavender run` after its options:
// the scenario found and planned, the output folder checked and locked,
// the campaign run; lavender.run() in Python calls it too.
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "lavender/campaign/batch.h"
#include "lavender/campaign/plan.h"
#include "lavender/campaign/shard.h"
#include "lavender/io/output_folder.h"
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

// A scenario file as given, or a bare name (`smoke`) as
// scenarios/smoke.yaml on the search path. Throws InputError naming
// `context` ("SCENARIO") when neither exists.
std::filesystem::path find_scenario(const std::string& arg, const std::string& context = "SCENARIO");

struct ScenarioRequest {
  std::string scenario;                      // a file, or a shipped scenario's name
  std::string scenario_option = "SCENARIO";  // how messages name `scenario`
  std::vector<std::string> sets;             // KEY=VALUE, as --set
  std::optional<std::filesystem::path> out;  // default: results/<plan name> in the working folder
  std::string out_option = "--out";          // how messages name `out` when it is given
  io::Existing existing = io::Existing::kRefuse;  // what to do with a folder that holds something
  nlohmann::json command;                    // what each result.json records as its command
  bool allow_external = false;               // may start the programs it names (plan.h's require_external_allowed)
  CampaignOptions options;                   // resume follows `existing`
};

struct ScenarioOutcome {
  CampaignOutcome campaign;
  std::filesystem::path out;  // the results folder
};

// Plans the scenario (InputError before any run), checks the output folder
// against the rule (io/output_folder.h; and, to resume, that it holds a
// resumable run), starts the campaign, locks the folder (replacing or
// pruning what the rule says), writes a shard's manifest, runs, and writes
// the reports. `announce` hears the line that says what runs where, once
// the workers are ready and before the first run.
ScenarioOutcome run_scenario(const ScenarioRequest& request, sim::SegmenterFactory make_segmenter,
                             const std::function<void(const std::string&)>& announce = {});

}  // namespace lavender::campaign
