// Regression of results: does a current batch (or sweep) do worse than its
// baseline? Each side is a results folder (a batch's, with summary.json, or
// a sweep's, with sweep.csv), a summary.json or a table.csv
// (results.h). docs/evaluation.md#regress has the rules and the report.
//
// Both sides must hold the same test cases (results.h's
// test_case_differences: scenario, world, corridors, runs, start, each run's
// id and seed): otherwise InputError (exit 2), unless
// allow_different_cases, when the differences head the report. The other
// settings that differ (the controller under test) are listed, not refused.
//
// Sweeps are compared variant by variant (matched by folder). Runs are
// matched by id when both sides carry ids, else by test number. A row
// regressed when:
//   - a run's RMSE rose by more than tol_rmse_m, or it has no RMSE now;
//   - a run that succeeded in the baseline fails now, and the success rate
//     dropped by more than tol_success (within it, the run is listed as
//     failing: the tolerance is what such runs may cost together);
//   - a run's plants_damaged rose by more than tol_damage (where both sides
//     count them);
//   - a baseline run (or variant) is missing from the current results;
//   - a coverage run's corridor (matched by leg): its RMSE rose by more
//     than tol_rmse_m, it is no longer completed, or the size of its entry
//     lateral or heading error rose by more than tol_entry_lateral_m or
//     tol_entry_heading_deg;
//   - a batch's overall RMSE mean rose by more than tol_rmse_m;
//   - a batch's success rate dropped by more than tol_success (a fraction).
// Runs and variants only in the current results are listed as new.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "lavender/evaluation/junit.h"
#include "lavender/evaluation/results.h"

namespace lavender::evaluation {

struct RegressOptions {
  double tol_rmse_m = 0.01;             // allowed RMSE rise, m (per run, per corridor, of the mean)
  double tol_success = 0.0;             // allowed success-rate drop, as a fraction
  int tol_damage = 0;                   // allowed rise of a run's plants damaged
  double tol_entry_lateral_m = 0.02;    // allowed rise of a corridor's |entry lateral error|, m
  double tol_entry_heading_deg = 2.0;   // allowed rise of a corridor's |entry heading error|, deg
  bool allow_different_cases = false;   // compare results of different test cases anyway
};

struct RegressRow {
  std::string variant;              // "" for a plain batch, else the variant's label
  std::string name;                 // "test 2 (run_01_seed_2)", "test 1 (...) corridor 2", "overall RMSE", "success rate"
  std::optional<double> baseline;   // RMSE [m] or success rate; nullopt: no value on that side
  std::optional<double> current;
  std::string verdict;              // "ok", "new", or "REGRESSED: <why>"
  bool regressed = false;
};

struct RegressReport {
  std::vector<RegressRow> rows;
  std::vector<Difference> test_case_differences;  // only when allowed, else refused
  std::vector<Difference> setting_differences;    // what differs beyond the test cases (the first variant's)
  bool regressed = false;                         // any row regressed
  std::string text;                               // the table, with the tolerances, the differences and the verdict
  nlohmann::json json;                            // the same as data (docs/evaluation.md#regress)
};

// Throws InputError naming the file when a side is missing or malformed,
// when one side is a sweep and the other not, or (unless allowed) when they
// hold different test cases.
RegressReport regress(const std::filesystem::path& baseline, const std::filesystem::path& current,
                      const RegressOptions& options);

// A <testcase> per row (a check), in a suite per variant.
std::vector<JunitSuite> regress_junit(const RegressReport& report);

}  // namespace lavender::evaluation
