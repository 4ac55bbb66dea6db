// lavender run [SCENARIO]: the closed loop over every run of a scenario,
// with tables, plots and a summary under results/<scenario>/.
#include <algorithm>
#include <chrono>
#include <iostream>
#include <optional>
#include <vector>

#include <unistd.h>

#include "args.h"
#include "commands.h"
#include "lavender/common/error.h"
#include "lavender/config/search_path.h"
#include "lavender/io/files.h"
#include "lavender/io/images.h"
#include "lavender/sim/batch.h"
#include "lavender/sim/plan.h"
#include "lavender/sim/plots.h"
#include "lavender/sim/report.h"
#include "lavender/sim/sweep_report.h"
#include "segmenters.h"

namespace lavender::app {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// A variant's runs as they finish.
struct VariantProgress {
  std::size_t remaining = 0;  // runs not finished yet
  std::optional<Clock::time_point> started;  // its first run was handed out
  std::vector<sim::RunResult> results;
};

// Tables, summary and plots of one set of runs (a scenario, or one variant);
// returns the Markdown table.
std::string write_reports(const fs::path& dir, const std::string& title, const sim::Plan& plan,
                          std::vector<sim::RunResult>& results, double wall_s) {
  io::write_file_atomic(dir / "summary.json",
                        sim::summary_json(results, plan.config_given, plan.config_used, wall_s).dump(2) + "\n");
  const std::string table = sim::table_markdown(results, title);
  io::write_file_atomic(dir / "table.md", table);
  io::write_file_atomic(dir / "table.csv", sim::table_csv(results));
  // Resumed runs' trajectories come back from their files (the workers
  // send the others'); the picture needs nothing else.
  for (auto& r : results) {
    if (r.trajectory.empty() && fs::exists(dir / r.id / "trajectory.csv")) {
      r.trajectory = sim::read_trajectory_csv(dir / r.id / "trajectory.csv");
    }
  }
  io::write_bgr(dir / "trajectories.png", sim::plot_scenario(results));
  return table;
}

// A scenario file as given, or a bare name (`smoke`) as scenarios/smoke.yaml
// on the search path.
fs::path find_scenario(const std::string& arg) {
  const bool bare_name = arg.find('/') == std::string::npos && fs::path(arg).extension().empty();
  if (bare_name && !fs::exists(arg)) return config::find_cli_path("scenarios/" + arg + ".yaml", "SCENARIO", "scenario");
  return config::find_cli_path(arg, "SCENARIO", "scenario file");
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
          .flag("--resume", "skip runs already finished with the same configuration")
          .parse(argv);
  if (!args) return kExitOk;

  const fs::path scenario = find_scenario(args->positional().empty() ? "paper_sim" : args->positional()[0]);
  const int jobs = args->int_value_or("-j", 1);
  if (jobs < 1) throw InputError("-j: must be >= 1, got " + std::to_string(jobs));
  // Everything is read and checked here, before any run starts.
  const sim::Plan plan = sim::make_plan(scenario, args->values("--set"));
  const fs::path out = args->value("--out") ? fs::path(*args->value("--out"))
                                            : fs::path("results") / plan.name;

  // One flat list of every run of every variant, in plan order.
  std::vector<sim::BatchItem> items;
  std::vector<std::size_t> variant_of;
  for (std::size_t v = 0; v < plan.variants.size(); ++v) {
    const sim::Variant& variant = plan.variants[v];
    const auto more = sim::batch_items(variant.runs, variant.id.empty() ? out : out / variant.id,
                                       variant.id.empty() ? "" : variant.id + "/");
    items.insert(items.end(), more.begin(), more.end());
    variant_of.insert(variant_of.end(), more.size(), v);
  }

  sim::BatchOptions options;
  options.jobs = jobs;
  options.resume = args->flag("--resume");
  options.progress_bar = ::isatty(STDERR_FILENO) != 0;
  std::vector<VariantProgress> variants(plan.variants.size());
  for (std::size_t i = 0; i < items.size(); ++i) ++variants[variant_of[i]].remaining;
  options.on_start = [&](std::size_t item) {
    VariantProgress& v = variants[variant_of[item]];
    if (!v.started) v.started = Clock::now();
  };
  // The workers start and build the segmenters (loading weights) here: bad
  // weights stop the command before any run, with nothing written.
  sim::Batch batch(items, options, make_segmenter);
  io::create_output_folder(out, (args->value("--out") ? "--out " : "results folder ") + out.string());
  std::cerr << "lavender run: " << plan.name << ": " << plan.run_count() << " run(s)"
            << (plan.variants.size() > 1 ? " in " + std::to_string(plan.variants.size()) + " variants" : "")
            << ", " << jobs << " at a time, results in " << out.string() << "\n";

  const auto t0 = Clock::now();
  std::string printed;  // the table, or the sweep's CSV
  bool any_error = false;
  batch.run([&](std::size_t item, sim::RunResult&& result, bool) {
    const std::size_t index = variant_of[item];
    VariantProgress& v = variants[index];
    any_error |= result.outcome == sim::Outcome::kError;
    v.results.push_back(std::move(result));
    if (--v.remaining > 0) return;
    // The variant's last run: its reports now, then its trajectories go.
    std::sort(v.results.begin(), v.results.end(), [](const auto& a, const auto& b) { return a.index < b.index; });
    const sim::Variant& variant = plan.variants[index];
    const auto t_first = plan.sweep_keys.empty() || !v.started ? t0 : *v.started;
    const double wall = std::chrono::duration<double>(Clock::now() - t_first).count();
    std::string title = plan.name;
    for (const auto& [key, value] : variant.values) title += " " + key + "=" + value;
    printed = write_reports(variant.id.empty() ? out : out / variant.id, title, plan, v.results, wall);
    for (auto& r : v.results) r.trajectory = {};
  });
  if (!plan.sweep_keys.empty()) {
    std::vector<sim::VariantResult> swept;
    for (std::size_t v = 0; v < plan.variants.size(); ++v) {
      swept.push_back({plan.variants[v].values, std::move(variants[v].results)});
    }
    printed = sim::sweep_csv(swept);
    io::write_file_atomic(out / "sweep.csv", printed);
    for (const auto& [name, picture] : sim::sweep_plots(swept)) io::write_bgr(out / name, picture);
  }
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  std::cout << printed;
  std::cerr << "lavender run: done in " << wall << " s\n";
  return any_error ? kExitFailure : kExitOk;
}

}  // namespace lavender::app
