// lavender regress BASELINE CURRENT: compares two result tables or summaries
// and prints a per-row report; exit status 1 when a row regressed.
#include <cmath>
#include <iostream>

#include "args.h"
#include "commands.h"
#include "lavender/common/error.h"
#include "lavender/sim/regress.h"

namespace lavender::app {

int cmd_regress(const Argv& argv) {
  const auto args = ArgParser("regress", "Compares current results with a baseline: per-run RMSE (matched by run id,\n"
                                         "else test number), the overall RMSE mean and the success rate. Each side is\n"
                                         "a summary.json, a table.csv or a folder holding one. Exit status 0 when\n"
                                         "nothing regressed, 1 when something did, 2 on bad input.")
                        .positional("BASELINE", "summary.json, table.csv or results folder to compare against")
                        .positional("CURRENT", "summary.json, table.csv or results folder to check")
                        .option("--tol-rmse", "M", "allowed RMSE rise in metres (default 0.01)")
                        .option("--tol-success", "S", "allowed success-rate drop, a fraction 0..1 (default 0)")
                        .parse(argv);
  if (!args) return kExitOk;
  sim::RegressOptions options;
  options.tol_rmse_m = args->double_value_or("--tol-rmse", options.tol_rmse_m);
  options.tol_success = args->double_value_or("--tol-success", options.tol_success);
  if (!std::isfinite(options.tol_rmse_m) || options.tol_rmse_m < 0) {
    throw InputError("--tol-rmse: must be a finite number >= 0, got " + *args->value("--tol-rmse"));
  }
  if (!(options.tol_success >= 0 && options.tol_success <= 1)) {
    throw InputError("--tol-success: must be between 0 and 1, got " + *args->value("--tol-success"));
  }
  const auto report = sim::regress(args->positional()[0], args->positional()[1], options);
  std::cout << report.text;
  std::cout.flush();
  return report.regressed ? kExitFailure : kExitOk;
}

}  // namespace lavender::app
