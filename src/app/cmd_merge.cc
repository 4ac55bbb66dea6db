// lavender merge SHARD... --out DIR: joins the folders of `lavender run
// --shard K/N` into the files one unsharded run writes.
#include <iostream>

#include "args.h"
#include "check_outputs.h"
#include "commands.h"
#include "output.h"
#include "lavender/common/error.h"
#include "lavender/common/text.h"
#include "lavender/io/files.h"
#include "lavender/sim/plan_reports.h"
#include "lavender/sim/report.h"
#include "lavender/campaign/shard.h"

namespace lavender::app {
namespace {

namespace fs = std::filesystem;

// A run folder into the merged results, unless it is there already.
void copy_run(const fs::path& from, const fs::path& to) {
  std::error_code ec;
  if (fs::exists(to, ec) && fs::equivalent(from, to, ec)) return;
  fs::create_directories(to);
  for (const auto& entry : fs::directory_iterator(from)) {
    if (!entry.is_regular_file()) continue;
    const std::string name = entry.path().filename().string();
    if (name == "result.json") continue;  // last, below: it marks the run finished
    fs::copy_file(entry.path(), to / name, fs::copy_options::overwrite_existing);
  }
  fs::copy_file(from / "result.json", to / "result.json", fs::copy_options::overwrite_existing);
}

}  // namespace

int cmd_merge(const Argv& argv) {
  const auto args =
      ArgParser("merge",
                "Joins the folders that lavender run --shard K/N wrote into the files one unsharded run\n"
                "writes: the run folders, and per variant summary.json, table.md, table.csv and\n"
                "trajectories.png, and sweep.csv with its plots. Refuses shards of different plans or\n"
                "program versions (exit 2); names runs that are missing or in two folders, with the\n"
                "command that completes them, and writes nothing (exit 1).")
          .positionals("SHARD", "a folder written by lavender run --shard K/N")
          .option("--out", "DIR", "where the merged results go (required)")
          .flag(io::kReplaceFlag, kReplaceHelp)
          .option("--junit", "FILE", "also write JUnit XML to FILE: a test case per merged run (docs/evaluation.md#junit-xml)")
          .exit_statuses("the shards are merged",
                          "runs are missing or in two folders (nothing written), a run ended in error, or an internal error")
          .parse(argv);
  if (!args) return kExitOk;
  if (!args->value("--out")) throw InputError("lavender merge: --out DIR is required");
  std::vector<fs::path> dirs(args->positional().begin(), args->positional().end());
  const std::vector<campaign::Shard> shards = campaign::read_shards(dirs);
  const campaign::Merge merge = campaign::find_runs(shards);
  const sim::PlanOutline& outline = shards.front().manifest.outline;
  if (!merge.complete()) {
    std::cerr << "lavender merge: " << outline.name << ": " << merge.missing.size() << " of " << count_of(static_cast<long long>(merge.runs.size()), "run")
              << " missing, " << merge.duplicated.size() << " duplicated; nothing written\n"
              << campaign::merge_report(shards, merge);
    return kExitFailure;
  }
  std::vector<sim::VariantResult> variants = campaign::merged_results(shards, merge);

  const fs::path out = *args->value("--out");
  io::OutputRule rule = output_rule(*args, "--out " + out.string());
  rule.inputs_inside = dirs;  // DIR/shards/K merged into DIR: the shards stay
  const io::OutputFolder folder(out, rule);
  for (const campaign::MergedRun& run : merge.runs) copy_run(run.found_in.front(), outline.run_dir(out, run.variant, run.run));
  std::string printed;
  bool any_error = false;
  for (std::size_t v = 0; v < variants.size(); ++v) {
    // The runs ran in parallel on other machines: a variant's wall time is its runs' own.
    double wall = 0;
    for (const sim::RunResult& r : variants[v].runs) {
      wall += r.timing.setup_s + r.wall_seconds + r.timing.output_s;
      any_error |= r.outcome == sim::Outcome::kError;
    }
    printed = sim::write_variant_reports(outline, out, v, variants[v].runs, wall);
    for (sim::RunResult& r : variants[v].runs) r.trajectory = {};
  }
  if (outline.swept()) printed = sim::write_sweep_reports(out, variants);
  write_junit_option(*args, evaluation::junit_runs_in(out, "merge"), "lavender merge");
  std::cout << printed;
  std::cerr << "lavender merge: " << outline.name << ": " << count_of(static_cast<long long>(merge.runs.size()), "run") << " from "
            << count_of(static_cast<long long>(shards.size()), "shard folder") << " into " << out.string() << "\n";
  return any_error ? kExitFailure : kExitOk;
}

}  // namespace lavender::app
