// lavender run [SCENARIO]: the closed loop over every run of a scenario,
// with tables, plots and a summary under results/<scenario>/; with
// --shard K/N, one part of them and shard.json, for `lavender merge`.
#include <algorithm>
#include <chrono>
#include <iostream>
#include <optional>
#include <vector>

#include <unistd.h>

#include "args.h"
#include "commands.h"
#include "lavender/common/error.h"
#include "lavender/common/text.h"
#include "lavender/config/search_path.h"
#include "lavender/io/files.h"
#include "lavender/sim/batch.h"
#include "lavender/sim/plan.h"
#include "lavender/sim/plan_reports.h"
#include "lavender/sim/provenance.h"
#include "lavender/sim/report.h"
#include "lavender/sim/shard.h"
#include "lavender/sim/sweep_report.h"
#include "output.h"
#include "recorders.h"
#include "lavender/nn/segmenters.h"

namespace lavender::app {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// A variant's runs as they finish.
struct VariantProgress {
  std::size_t remaining = 0;                 // runs not finished yet
  std::optional<Clock::time_point> started;  // its first run was handed out
  std::vector<sim::RunResult> results;
};

// A scenario file as given, or a bare name (`smoke`) as scenarios/smoke.yaml
// on the search path.
fs::path find_scenario(const std::string& arg) {
  const bool bare_name = arg.find('/') == std::string::npos && fs::path(arg).extension().empty();
  if (bare_name && !fs::exists(arg)) return config::find_cli_path("scenarios/" + arg + ".yaml", "SCENARIO", "scenario");
  return config::find_cli_path(arg, "SCENARIO", "scenario file");
}

// The longest paths a run of the plan writes under its folder (a temporary
// file beside each result, named with a process number of up to 7 digits),
// checked against the system's limits before any run starts.
std::vector<fs::path> longest_paths(const sim::PlanOutline& outline) {
  const std::string tmp = ".tmp.4194304";
  std::vector<fs::path> paths{"trajectories.png" + tmp, "summary.json" + tmp};
  for (const std::string& key : outline.sweep_keys) paths.push_back(sim::sweep_picture_name(key) + tmp);
  for (std::size_t v = 0; v < outline.variants.size(); ++v) {
    for (std::size_t r = 0; r < outline.variants[v].runs.size(); ++r) {
      paths.push_back(outline.run_dir("", v, r) / ("trajectory.tum" + tmp));
    }
  }
  return paths;
}

}  // namespace

int cmd_run(const Argv& argv) {
  const auto args =
      ArgParser("run",
                "Runs every run of a scenario in closed loop (render, segment, control, physics) and writes\n"
                "per-run trajectories and events, summary.json, the paper's Table 1 (table.md, table.csv)\n"
                "and trajectory plots under results/<scenario>/.")
          .positional("SCENARIO", "scenario file, or a shipped scenario's name such as smoke (default: paper_sim)", false)
          .option("--out", "DIR", "where results go (default: results/<scenario name> in the working folder)")
          .option("-j", "N", "runs at once: worker processes, each running run after run (default 1)")
          .repeated("--set", "KEY=VALUE", "override a scenario key, e.g. controller.v_max=0.4")
          .flag("--resume",
                "go on in a folder of an earlier run: keep each run that finished with the same settings, inputs\n"
                "      and program, redo the others (saying why), and drop what the plan no longer has")
          .flag(io::kReplaceFlag, kReplaceHelp)
          .flag("--bag", "record each run as a ROS bag, run.bag in its folder (loop.record_bag=true)")
          .flag("--video", "record each run as a video, run.mp4 in its folder (loop.record_video=true)")
          .option("--shard", "K/N",
                  "run only the K-th of N parts of the run list, and write shard.json; join the parts with lavender merge")
          .parse(argv);
  if (!args) return kExitOk;

  const std::string scenario_arg = args->positional().empty() ? "paper_sim" : args->positional()[0];
  const fs::path scenario = find_scenario(scenario_arg);
  const int jobs = args->int_value_or("-j", 1);
  if (jobs < 1) throw InputError("-j: must be >= 1, got " + std::to_string(jobs));
  const std::optional<sim::ShardSpec> shard =
      args->value("--shard") ? std::optional(sim::parse_shard(*args->value("--shard"))) : std::nullopt;
  // Everything is read and checked here, before any run starts.
  std::vector<std::string> sets = args->values("--set");
  if (args->flag("--bag")) sets.emplace_back("loop.record_bag=true");
  if (args->flag("--video")) sets.emplace_back("loop.record_video=true");
  sim::Plan plan = sim::make_plan(scenario, sets);
  const nlohmann::json command = command_line("run", argv);
  for (sim::Variant& v : plan.variants) {
    for (sim::RunPlan& r : v.runs) r.command = command;
  }
  const sim::PlanOutline outline = sim::outline_of(plan);
  const fs::path out = args->value("--out") ? fs::path(*args->value("--out")) : fs::path("results") / plan.name;
  io::OutputRule rule =
      output_rule(*args, (args->value("--out") ? "--out " : "results folder ") + out.string(), /*can_resume=*/true);
  rule.longest_paths = longest_paths(outline);
  io::check_output_folder(out, rule);
  if (rule.existing == io::Existing::kResume) sim::check_resumable(out, rule.label);

  // One flat list of every run of every variant, in plan order; a shard
  // keeps its part of it.
  std::vector<sim::BatchItem> items;
  std::vector<std::size_t> variant_of;
  std::vector<VariantProgress> variants(plan.variants.size());
  std::size_t flat = 0;
  for (std::size_t v = 0; v < plan.variants.size(); ++v) {
    const sim::Variant& variant = plan.variants[v];
    for (const sim::BatchItem& item : sim::batch_items(variant.runs, outline.variant_dir(out, v),
                                                       variant.id.empty() ? "" : variant.id + "/")) {
      if (shard && !shard->owns(flat++)) continue;
      items.push_back(item);
      variant_of.push_back(v);
      ++variants[v].remaining;
    }
  }

  sim::BatchOptions options;
  options.jobs = jobs;
  options.resume = args->flag("--resume");
  options.progress_bar = ::isatty(STDERR_FILENO) != 0;
  options.make_recorders = make_recorders;
  options.loaded = plan.loaded;
  options.on_start = [&](std::size_t item) {
    VariantProgress& v = variants[variant_of[item]];
    if (!v.started) v.started = Clock::now();
  };
  // The workers start and build the segmenters (loading weights) here: bad
  // weights stop the command before any run, with nothing written.
  sim::Batch batch(items, options, nn::make_segmenter);
  const io::OutputFolder folder(out, rule);
  // What an earlier plan left and this one does not write goes: the folder
  // ends as a fresh run of this plan would leave it.
  if (options.resume) sim::remove_entries_outside(out, outline);
  if (shard) {
    // First, so that a shard killed part way still tells the merge what it owed.
    // The scenario by its absolute path: the command that completes the
    // shard may run from another folder.
    // The whole plan's inputs, the same in every shard whatever runs it owns.
    std::vector<nlohmann::json> inputs;
    for (const sim::Variant& v : plan.variants) {
      for (const sim::RunPlan& r : v.runs) inputs.push_back(r.inputs);
    }
    const sim::ShardManifest manifest{outline, sim::plan_hash(plan), sim::software_json(), *shard,
                                      fs::absolute(scenario).lexically_normal().string(), sets,
                                      sim::merged_inputs(inputs)};
    io::write_file_atomic(out / "shard.json", sim::shard_json(manifest).dump(2) + "\n");
  }
  std::cerr << "lavender run: " << plan.name << ": "
            << (shard ? "shard " + std::to_string(shard->k) + "/" + std::to_string(shard->n) + ", " +
                            std::to_string(items.size()) + " of "
                      : "")
            << count_of(static_cast<long long>(plan.run_count()), "run")
            << (plan.variants.size() > 1 ? " in " + count_of(static_cast<long long>(plan.variants.size()), "variant") : "")
            << ", " << std::min<std::size_t>(jobs, std::max<std::size_t>(batch.to_run(), 1)) << " at a time, results in " << out.string() << "\n";

  const auto t0 = Clock::now();
  std::string printed;  // the table, or the sweep's CSV
  bool any_error = false;
  std::vector<sim::RunResult> shard_results;
  batch.run([&](std::size_t item, sim::RunResult&& result, bool) {
    any_error |= result.outcome == sim::Outcome::kError;
    if (shard) {
      // A shard's tables would be partial: `lavender merge` writes them.
      result.trajectory = {};
      shard_results.push_back(std::move(result));
      return;
    }
    const std::size_t v = variant_of[item];
    VariantProgress& progress = variants[v];
    progress.results.push_back(std::move(result));
    if (--progress.remaining > 0) return;
    // The variant's last run: its reports now, then its trajectories go.
    const auto since = outline.swept() && progress.started ? *progress.started : t0;
    printed = sim::write_variant_reports(outline, out, v, progress.results,
                                         std::chrono::duration<double>(Clock::now() - since).count());
    for (auto& r : progress.results) r.trajectory = {};
  });
  if (shard) {
    printed = sim::table_markdown(shard_results, plan.name + " shard " + std::to_string(shard->k) + "/" +
                                                     std::to_string(shard->n));
  } else if (outline.swept()) {
    std::vector<sim::VariantResult> swept;
    for (std::size_t v = 0; v < plan.variants.size(); ++v) {
      swept.push_back({plan.variants[v].values, std::move(variants[v].results)});
    }
    printed = sim::write_sweep_reports(out, swept);
  }
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  std::cout << printed;
  char done[64];
  std::snprintf(done, sizeof done, "lavender run: done in %.1f s\n", wall);
  std::cerr << done;
  return any_error ? kExitFailure : kExitOk;
}

}  // namespace lavender::app
