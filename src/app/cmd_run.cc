// lavender run [SCENARIO]: the closed loop over every run of a scenario,
// with tables, plots and a summary under results/<scenario>/.
#include <chrono>
#include <iostream>
#include <set>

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

// Tables, summary and plots of one set of runs (a scenario, or one variant);
// returns the Markdown table.
std::string write_reports(const fs::path& dir, const std::string& title, const sim::Plan& plan,
                          std::vector<sim::RunResult>& results, double wall_s) {
  io::write_file_atomic(dir / "summary.json",
                        sim::summary_json(results, plan.config_given, plan.config_used, wall_s).dump(2) + "\n");
  const std::string table = sim::table_markdown(results, title);
  io::write_file_atomic(dir / "table.md", table);
  io::write_file_atomic(dir / "table.csv", sim::table_csv(results));
  // Trajectories of runs finished in child processes come back from their
  // files (the parent never holds them); the picture needs nothing else.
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
          .option("-j", "N", "runs at once, each in its own process (default 1)")
          .repeated("--set", "KEY=VALUE", "override a scenario key, e.g. controller.v_max=0.4")
          .flag("--resume", "skip runs already finished with the same configuration")
          .parse(argv);
  if (!args) return kExitOk;

  const fs::path scenario = find_scenario(args->positional().empty() ? "paper_sim" : args->positional()[0]);
  const int jobs = args->int_value_or("-j", 1);
  if (jobs < 1) throw InputError("-j: must be >= 1, got " + std::to_string(jobs));
  // Everything is read and checked here, before any run starts.
  const sim::Plan plan = sim::make_plan(scenario, args->values("--set"));
  // Each distinct segmenter is built once here: weights load, or a clear error.
  std::set<std::string> checked;
  for (const auto& v : plan.variants) {
    for (const auto& r : v.runs) {
      if (checked.insert(r.params.perception.segmenter + "|" + r.params.perception.model).second) {
        make_segmenter(r.params.perception);
      }
    }
  }
  const fs::path out = args->value("--out") ? fs::path(*args->value("--out"))
                                            : fs::path("results") / plan.name;
  // Only now: bad input leaves nothing behind.
  io::create_output_folder(out, (args->value("--out") ? "--out " : "results folder ") + out.string());
  std::cerr << "lavender run: " << plan.name << ": " << plan.run_count() << " run(s)"
            << (plan.variants.size() > 1 ? " in " + std::to_string(plan.variants.size()) + " variants" : "")
            << ", " << jobs << " at a time, results in " << out.string() << "\n";

  sim::BatchOptions options;
  options.jobs = jobs;
  options.resume = args->flag("--resume");
  options.progress_bar = ::isatty(STDERR_FILENO) != 0;

  const auto t0 = std::chrono::steady_clock::now();
  std::vector<sim::VariantResult> variants;
  bool any_error = false;
  std::string printed;  // the table, or the sweep's CSV
  for (const auto& v : plan.variants) {
    const fs::path dir = v.id.empty() ? out : out / v.id;
    const auto v0 = std::chrono::steady_clock::now();
    auto results = sim::run_batch(v.runs, dir, options, make_segmenter);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - v0).count();
    std::string title = plan.name;
    for (const auto& [key, value] : v.values) title += " " + key + "=" + value;
    printed = write_reports(dir, title, plan, results, wall);
    for (const auto& r : results) any_error |= r.outcome == sim::Outcome::kError;
    variants.push_back({v.values, std::move(results)});
  }
  if (!plan.sweep_keys.empty()) {
    printed = sim::sweep_csv(variants);
    io::write_file_atomic(out / "sweep.csv", printed);
    for (const auto& [name, picture] : sim::sweep_plots(variants)) io::write_bgr(out / name, picture);
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cout << printed;
  std::cerr << "lavender run: done in " << wall << " s\n";
  return any_error ? kExitFailure : kExitOk;
}

}  // namespace lavender::app
