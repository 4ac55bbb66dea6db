// Results of a parameter sweep: one row per variant in sweep.csv, and for
// each swept key a picture of RMSE mean +/- std and success rate against the
// key's value.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "lavender/sim/result.h"

namespace lavender::sim {

// One point of the sweep: the values its keys took and the runs it made.
struct VariantResult {
  std::vector<std::pair<std::string, std::string>> values;  // key, value as given to --set
  std::vector<RunResult> runs;
};

// Columns: variant (its position, from 0), each swept key (in the order they
// first appear; empty where a variant lacks the key), runs, successes,
// success_rate, rmse_mean_m, rmse_std_m (see report.h for how RMSE is
// averaged; empty when no run has an RMSE).
std::string sweep_csv(const std::vector<VariantResult>& variants);

// For each swept key whose values are all numbers, a PNG-ready picture named
// "sweep_<key>.png" (characters outside [A-Za-z0-9._-] become '_'): RMSE
// mean +/- std above, success rate below, against the key's value. Variants
// that share a value of the key (a grid over several keys) are pooled: the
// runs of all of them make that point. Keys with non-numeric values (e.g.
// controller.mode) get no picture of their own: they group the variants, and
// every picture draws one series per group, side by side, with a legend.
std::vector<std::pair<std::string, cv::Mat>> sweep_plots(const std::vector<VariantResult>& variants);

// "sweep_<key>.png" with characters outside [A-Za-z0-9._-] as '_'.
std::string sweep_picture_name(const std::string& key);

}  // namespace lavender::sim
