// Regression of result tables: does a current batch do worse than its
// baseline? Each side is a summary.json, a table.csv (see report.h), or a
// folder holding summary.json (or, failing that, table.csv).
//
// Runs are matched by id when both sides carry ids, else by test number. A
// row regressed when:
//   - a run's RMSE rose by more than tol_rmse_m, or it has no RMSE now;
//   - a run that succeeded in the baseline fails now;
//   - a baseline run is missing from the current results;
//   - the overall RMSE mean rose by more than tol_rmse_m;
//   - the success rate dropped by more than tol_success (a fraction, 0..1).
// Runs only in the current results are listed as new, not regressions.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace lavender::sim {

struct RegressOptions {
  double tol_rmse_m = 0.01;   // allowed RMSE rise, m
  double tol_success = 0.0;   // allowed success-rate drop, as a fraction
};

struct RegressRow {
  std::string name;                 // "test 2 (run_01_seed_2)", "overall RMSE", "success rate"
  std::optional<double> baseline;   // RMSE [m] or success rate; nullopt: no value on that side
  std::optional<double> current;
  std::string verdict;              // "ok", "new", or "REGRESSED: <why>"
  bool regressed = false;
};

struct RegressReport {
  std::vector<RegressRow> rows;
  bool regressed = false;           // any row regressed
  std::string text;                 // a readable table of the rows, with the tolerances and the verdict
};

// Throws InputError naming the file when a side is missing or malformed.
RegressReport regress(const std::filesystem::path& baseline, const std::filesystem::path& current,
                      const RegressOptions& options);

}  // namespace lavender::sim
