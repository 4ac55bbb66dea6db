// lavender compare BASE CANDIDATE: two results of the same plan, run by
// run: success changes (exact McNemar), the paired RMSE difference with a
// bootstrap interval, plants damaged and interventions; thresholds for CI.
#include <cmath>

#include "args.h"
#include "check_outputs.h"
#include "commands.h"
#include "lavender/common/error.h"
#include "lavender/evaluation/compare.h"
#include "lavender/evaluation/pages.h"
#include "lavender/io/images.h"

namespace lavender::app {

int cmd_compare(const Argv& argv) {
  const auto args =
      ArgParser("compare",
                "Compares a candidate's results with a base's of the same plan (the same scenario name,\n"
                "world, corridors, runs, start, variants, run ids and seeds; refused otherwise, exit 2),\n"
                "run by run: success changes both ways with an exact McNemar test, the paired RMSE\n"
                "difference (candidate - base) with a percentile bootstrap confidence interval, plants\n"
                "damaged and interventions where the results count them; a sweep per variant and over\n"
                "all its runs. Thresholds (checked over all runs) decide the exit status.\n"
                "docs/evaluation.md#compare.")
          .positional("BASE", "results folder (a batch's or a sweep's) or summary.json of the base")
          .positional("CANDIDATE", "results folder or summary.json of the candidate, the same plan")
          .option("--max-success-drop", "S",
                  "fail when the success rate drops by more than S, a fraction 0..1 of the runs (0: may not drop)")
          .option("--max-rmse-rise", "M",
                  "fail when the upper bound of the confidence interval of the mean RMSE difference\n"
                  "      (candidate - base) exceeds M metres")
          .option("--confidence", "C", "of the RMSE interval, in (0, 1) (default 0.95)")
          .option("--resamples", "N", "bootstrap resamples (default 10000; seeded, the same every time)")
          .option("--out", "DIR", "write compare.png there: candidate vs base RMSE per run, success changes marked")
          .option("--json", "FILE", "also write the report as JSON to FILE")
          .option("--junit", "FILE", kJunitHelp)
          .option("--html", "FILE", kHtmlHelp)
          .exit_statuses("every threshold given passed (or none was given)", "a threshold failed, or an internal error")
          .parse(argv);
  if (!args) return kExitOk;
  evaluation::CompareOptions options;
  if (args->value("--max-success-drop")) options.max_success_drop = tolerance(*args, "--max-success-drop", 0, 1);
  if (args->value("--max-rmse-rise")) {
    const double v = args->double_value_or("--max-rmse-rise", 0);
    if (!std::isfinite(v)) throw InputError("--max-rmse-rise: must be a finite number, got " + *args->value("--max-rmse-rise"));
    options.max_rmse_rise_m = v;
  }
  options.confidence = args->double_value_or("--confidence", options.confidence);
  options.resamples = args->int_value_or("--resamples", options.resamples);
  const auto report = evaluation::compare(args->positional()[0], args->positional()[1], options);
  if (const auto out = args->value("--out")) {
    std::filesystem::create_directories(*out);
    io::write_bgr(std::filesystem::path(*out) / "compare.png", evaluation::compare_picture(report));
  }
  if (const auto page = html_option(*args)) evaluation::write_compare_page(report, *page);
  return finish_check(*args, report.text, report.json, evaluation::compare_junit(report), "lavender compare", report.failed);
}

}  // namespace lavender::app
