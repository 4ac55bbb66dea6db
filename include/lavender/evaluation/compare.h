// A candidate's results against a base's, run by run: the same plan (same
// test cases, results.h), so each run of one has its twin in the other
// (docs/evaluation.md#compare). Success changes with an exact McNemar test,
// the paired RMSE difference (candidate - base) with a percentile bootstrap
// interval, plants damaged and interventions where the results count them;
// per variant for a sweep and over all its runs pooled. Thresholds, checked
// on the pooled group, make a CI verdict.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "lavender/evaluation/junit.h"
#include "lavender/evaluation/paired_stats.h"
#include "lavender/evaluation/results.h"

namespace lavender::evaluation {

struct CompareOptions {
  std::optional<double> max_success_drop;   // fraction of runs the success rate may drop by (0: may not drop)
  std::optional<double> max_rmse_rise_m;    // the CI's upper bound of the mean RMSE difference may not exceed it
  double confidence = 0.95;                 // of the bootstrap interval, in (0, 1)
  int resamples = kBootstrapResamples;
};

// A run and its twin.
struct RunPair {
  std::string variant;                      // "" for a plain batch
  RunRow base, candidate;
};

// A paired mean difference (candidate - base) over the pairs where both sides
// have the value.
struct PairedMean {
  int pairs = 0;
  double base_mean = 0, candidate_mean = 0;  // over those pairs
  double difference_mean = 0;
};

// The figures of one group of pairs: a variant, or all of them.
struct PairedGroup {
  std::string name;                         // "all runs", "all variants", or a variant's label
  int runs = 0;
  int both_succeeded = 0, lost = 0, gained = 0, both_failed = 0;  // lost: base succeeded, candidate fails
  double mcnemar_p = 1;                     // exact, two-sided, on lost and gained
  int rmse_pairs = 0;                       // runs with an RMSE on both sides
  double base_rmse_mean_m = 0, candidate_rmse_mean_m = 0;  // over those runs
  std::optional<Interval> rmse_difference;  // candidate - base: mean and bootstrap CI; none without pairs
  std::uint64_t bootstrap_seed = 0;         // Rng(kBootstrapSeed).stream(name).next_u64()
  std::optional<PairedMean> plants_damaged; // where both sides count them
  std::optional<PairedMean> interventions;  // where both sides had a supervisor
};

struct Threshold {
  std::string name;                         // "success drop", "RMSE rise"
  std::string rule;                         // "success may drop by at most 0.0 % of the runs"
  std::optional<double> value;              // what was measured; none: could not be measured
  double limit = 0;
  bool passed = false;
  std::string message;                      // "drop 0.0 % <= 0.0 %"
};

struct CompareReport {
  std::filesystem::path base, candidate;
  std::string plan;                         // the scenario's name
  bool sweep = false;
  std::vector<Difference> setting_differences;  // what differs between the two (the change under test)
  std::vector<RunPair> pairs;
  std::vector<PairedGroup> groups;          // a sweep: each variant, then "all variants"; else "all runs"
  std::vector<Threshold> thresholds;
  CompareOptions options;
  bool failed = false;                      // a threshold failed
  std::string text;
  nlohmann::json json;
};

// Throws InputError naming the file and the rule when the two are not
// results of the same plan (other test cases, other variants, a sweep
// against a batch, a side without summary.json), or an option is out of range.
CompareReport compare(const std::filesystem::path& base, const std::filesystem::path& candidate,
                      const CompareOptions& options);

// Candidate RMSE against base RMSE per run (both sides' RMSE), with the
// diagonal; runs whose success changed are marked (lost: red, gained:
// green; both failed: grey). BGR, for io::write_bgr.
cv::Mat compare_picture(const CompareReport& report);

// A <testcase> per threshold, a failure where it failed.
std::vector<JunitSuite> compare_junit(const CompareReport& report);

}  // namespace lavender::evaluation
