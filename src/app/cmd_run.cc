// lavender run [SCENARIO]: the closed loop over every run of a scenario,
// with tables, plots and a summary under results/<scenario>/; with
// --shard K/N, one part of them and shard.json, for `lavender merge`.
#include <cstdio>
#include <iostream>

#include <unistd.h>

#include "args.h"
#include "check_outputs.h"
#include "commands.h"
#include "lavender/common/error.h"
#include "lavender/campaign/campaign.h"
#include "output.h"
#include "recorders.h"
#include "lavender/nn/segmenters.h"

namespace lavender::app {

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
          .flag("--allow-external",
                "let the scenario start the programs it names (controller.mode: external); also\n"
                "      LAVENDER_ALLOW_EXTERNAL=1")
          .flag("--bag", "record each run as a ROS bag, run.bag in its folder (loop.record_bag=true)")
          .flag("--video", "record each run as a video, run.mp4 in its folder (loop.record_video=true)")
          .option("--shard", "K/N",
                  "run only the K-th of N parts of the run list, and write shard.json; join the parts with lavender merge")
          .option("--junit", "FILE", "also write JUnit XML to FILE: a test case per run, a failure for a failed run, an error\n"
                  "      for one that could not be carried out (docs/evaluation.md#junit-xml)")
          .exit_statuses("every run was carried out (runs that failed, a collision say, are results: see --junit)",
                          "a run could not be carried out (outcome error), or an internal error")
          .parse(argv);
  if (!args) return kExitOk;

  campaign::ScenarioRequest request;
  request.scenario = args->positional().empty() ? "paper_sim" : args->positional()[0];
  request.sets = args->values("--set");
  if (args->flag("--bag")) request.sets.emplace_back("loop.record_bag=true");
  if (args->flag("--video")) request.sets.emplace_back("loop.record_video=true");
  if (args->value("--out")) request.out = *args->value("--out");
  request.existing = output_rule(*args, "", /*can_resume=*/true).existing;
  request.command = command_line("run", argv);
  request.allow_external = args->flag("--allow-external");
  campaign::CampaignOptions& options = request.options;
  options.jobs = args->int_value_or("-j", 1);
  if (options.jobs < 1) throw InputError("-j: must be >= 1, got " + std::to_string(options.jobs));
  if (args->value("--shard")) options.shard = campaign::parse_shard(*args->value("--shard"));
  options.progress_bar = ::isatty(STDERR_FILENO) != 0;
  options.make_recorders = make_recorders;

  const campaign::ScenarioOutcome done = campaign::run_scenario(
      request, nn::make_segmenter, [](const std::string& line) { std::cerr << "lavender run: " << line << "\n"; });
  write_junit_option(*args, evaluation::junit_runs_in(done.out, "run"), "lavender run");
  std::cout << done.campaign.printed;
  char line[64];
  std::snprintf(line, sizeof line, "lavender run: done in %.1f s\n", done.campaign.wall_s);
  std::cerr << line;
  return done.campaign.any_error ? kExitFailure : kExitOk;
}

}  // namespace lavender::app
