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
#include "lavender/campaign/campaign.h"
#include "lavender/campaign/plan.h"
#include "lavender/sim/plan_reports.h"
#include "lavender/sim/provenance.h"
#include "lavender/sim/report.h"
#include "lavender/campaign/shard.h"
#include "lavender/sim/sweep_report.h"
#include "output.h"
#include "recorders.h"
#include "lavender/nn/segmenters.h"

namespace lavender::app {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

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
  const std::optional<campaign::ShardSpec> shard =
      args->value("--shard") ? std::optional(campaign::parse_shard(*args->value("--shard"))) : std::nullopt;
  // Everything is read and checked here, before any run starts.
  std::vector<std::string> sets = args->values("--set");
  if (args->flag("--bag")) sets.emplace_back("loop.record_bag=true");
  if (args->flag("--video")) sets.emplace_back("loop.record_video=true");
  campaign::Plan plan = campaign::make_plan(scenario, sets);
  const nlohmann::json command = command_line("run", argv);
  for (campaign::Variant& v : plan.variants) {
    for (sim::RunPlan& r : v.runs) r.command = command;
  }
  const sim::PlanOutline outline = campaign::outline_of(plan);
  const fs::path out = args->value("--out") ? fs::path(*args->value("--out")) : fs::path("results") / plan.name;
  io::OutputRule rule =
      output_rule(*args, (args->value("--out") ? "--out " : "results folder ") + out.string(), /*can_resume=*/true);
  rule.longest_paths = longest_paths(outline);
  io::check_output_folder(out, rule);
  if (rule.existing == io::Existing::kResume) sim::check_resumable(out, rule.label);

  campaign::CampaignOptions options;
  options.jobs = jobs;
  options.resume = args->flag("--resume");
  options.progress_bar = ::isatty(STDERR_FILENO) != 0;
  options.shard = shard;
  options.make_recorders = make_recorders;
  // The workers start and build the segmenters (loading weights) here: bad
  // weights stop the command before any run, with nothing written.
  campaign::Campaign runs(plan, out, options, nn::make_segmenter);
  const io::OutputFolder folder(out, rule);
  // What an earlier plan left and this one does not write goes: the folder
  // ends as a fresh run of this plan would leave it.
  if (options.resume) sim::remove_entries_outside(out, outline);
  // First, so that a shard killed part way still tells the merge what it
  // owed; the scenario by its absolute path: the command that completes the
  // shard may run from another folder.
  if (shard) runs.write_shard_manifest(fs::absolute(scenario).lexically_normal().string(), sets);
  std::cerr << "lavender run: " << plan.name << ": "
            << (shard ? "shard " + std::to_string(shard->k) + "/" + std::to_string(shard->n) + ", " +
                            std::to_string(runs.listed()) + " of "
                      : "")
            << count_of(static_cast<long long>(plan.run_count()), "run")
            << (plan.variants.size() > 1 ? " in " + count_of(static_cast<long long>(plan.variants.size()), "variant") : "")
            << ", " << std::min<std::size_t>(jobs, std::max<std::size_t>(runs.to_run(), 1)) << " at a time, results in " << out.string() << "\n";

  const campaign::CampaignOutcome done = runs.run();
  std::cout << done.printed;
  char line[64];
  std::snprintf(line, sizeof line, "lavender run: done in %.1f s\n", done.wall_s);
  std::cerr << line;
  return done.any_error ? kExitFailure : kExitOk;
}

}  // namespace lavender::app
