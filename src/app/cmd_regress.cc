// lavender regress BASELINE CURRENT: compares results with a baseline and
// prints a per-row report; exit status 1 when a row regressed.
#include <cmath>

#include "args.h"
#include "check_outputs.h"
#include "commands.h"
#include "lavender/common/error.h"
#include "lavender/evaluation/pages.h"
#include "lavender/evaluation/regress.h"

namespace lavender::app {

int cmd_regress(const Argv& argv) {
  const auto args =
      ArgParser("regress",
                "Compares current results with a baseline of the same test cases (scenario name, world,\n"
                "corridors, runs, start, run ids and seeds; refused otherwise, exit 2): per-run RMSE and\n"
                "success (runs matched by id, else test number), plants damaged, a coverage run's\n"
                "corridors (RMSE, entry errors, completed), the overall RMSE mean and the success rate;\n"
                "a sweep variant by variant. Settings that differ beyond the test cases (the controller\n"
                "under test) are listed. Each side is a results folder (a batch's or a sweep's), a\n"
                "summary.json or a table.csv. docs/evaluation.md#regress.")
          .positional("BASELINE", "results folder, summary.json or table.csv to compare against")
          .positional("CURRENT", "results folder, summary.json or table.csv to check")
          .option("--tol-rmse", "M", "allowed RMSE rise in metres, per run, per corridor and of the mean (default 0.01)")
          .option("--tol-success", "S",
                  "allowed success-rate drop, a fraction 0..1 (default 0); within it, runs that succeeded in\n"
                  "      the baseline and fail now are listed, not regressions")
          .option("--tol-damage", "N", "allowed rise of a run's plants damaged (default 0)")
          .option("--tol-entry-lateral", "M", "allowed rise of a corridor's |entry lateral error| in metres (default 0.02)")
          .option("--tol-entry-heading", "DEG", "allowed rise of a corridor's |entry heading error| in degrees (default 2)")
          .flag("--allow-different-cases", "compare results of different test cases anyway (the differences head the report)")
          .option("--json", "FILE", "also write the report as JSON to FILE")
          .option("--junit", "FILE", kJunitHelp)
          .option("--html", "FILE", kHtmlHelp)
          .exit_statuses("nothing regressed", "something regressed (the rows marked REGRESSED), or an internal error")
          .parse(argv);
  if (!args) return kExitOk;
  evaluation::RegressOptions options;
  options.tol_rmse_m = tolerance(*args, "--tol-rmse", options.tol_rmse_m);
  options.tol_success = tolerance(*args, "--tol-success", options.tol_success, 1);
  options.tol_damage = args->int_value_or("--tol-damage", options.tol_damage);
  if (options.tol_damage < 0) throw InputError("--tol-damage: must be >= 0, got " + *args->value("--tol-damage"));
  options.tol_entry_lateral_m = tolerance(*args, "--tol-entry-lateral", options.tol_entry_lateral_m);
  options.tol_entry_heading_deg = tolerance(*args, "--tol-entry-heading", options.tol_entry_heading_deg);
  options.allow_different_cases = args->flag("--allow-different-cases");
  const auto report = evaluation::regress(args->positional()[0], args->positional()[1], options);
  if (const auto page = html_option(*args)) {
    evaluation::write_regress_page(report, args->positional()[0], args->positional()[1], *page);
  }
  return finish_check(*args, report.text, report.json, evaluation::regress_junit(report), "lavender regress", report.regressed);
}

}  // namespace lavender::app
