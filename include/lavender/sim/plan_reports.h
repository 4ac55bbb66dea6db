// The files a plan's results make besides the runs' own (report.h): per
// variant summary.json, table.md, table.csv, trajectories.png and
// report.html, and for a sweep sweep.csv, its plots and its report.html
// (html/results_report.h: made from the files written before it). Written
// the same way by `lavender run` and by `lavender merge`, so that merged
// shards equal one unsharded run.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "lavender/sim/outline.h"
#include "lavender/sim/result.h"
#include "lavender/sim/sweep_report.h"

namespace lavender::sim {

// Variant `variant`'s files in its folder under `out`. `results` are its
// runs in any order (they are put in index order); a run without a
// trajectory has it read from its trajectory.csv for the picture. Returns
// the Markdown table.
std::string write_variant_reports(const PlanOutline& outline, const std::filesystem::path& out,
                                  std::size_t variant, std::vector<RunResult>& results, double wall_seconds);

// sweep.csv, sweep_<key>.png and report.html under `out`; returns sweep.csv's text.
std::string write_sweep_reports(const std::filesystem::path& out, const std::vector<VariantResult>& variants);

}  // namespace lavender::sim
