// report.html: a results folder as one self-contained page (page.h),
// made from the folder's files alone (docs/report.md), so that `lavender
// report FOLDER` makes again what `lavender run` and `lavender merge` wrote.
//
// A batch's page (a folder with summary.json: the results of one scenario,
// or one variant of a sweep): what was run (scenario, command, software),
// the batch's figures, table.md (the run table and a coverage run's
// corridor tables), trajectories.png, a table of the runs (outcome, RMSE,
// plants damaged and, with a supervisor, interventions, autonomous distance,
// metres per intervention and time lost: each column where a run has the
// field) and a section per run with its figures, interventions, pictures
// (the run folder's PNG files), video (run.mp4, linked, not inlined) and
// error.txt. A sweep's page (sweep.csv): the sweep table with a link to each
// variant's page, the sweep pictures and each variant's figures and
// trajectories.png. A run's page (a run folder, result.json): that run's
// section alone.
#pragma once

#include <filesystem>
#include <vector>

#include "lavender/html/page.h"

namespace lavender::html {

inline constexpr const char* kReportFile = "report.html";

enum class ResultsKind {
  kBatch,  // summary.json
  kSweep,  // sweep.csv (and a folder per variant)
  kRun,    // result.json: one run's folder
};

// What `folder` holds. InputError "<folder>: not a results folder: it holds
// no summary.json, sweep.csv or result.json" (for a shard, how to merge it
// first), or as io::check_input_folder for a missing or unreadable folder.
ResultsKind results_kind(const std::filesystem::path& folder);

// The page of `folder`; InputError as results_kind, or naming a file that
// does not read (summary.json that is not JSON, sweep.csv without a header).
// Fields a file lacks are left out: results of older and newer programs
// make a page too.
Page results_page(const std::filesystem::path& folder);

// results_page(folder) into folder/report.html, atomically; returns its path.
std::filesystem::path write_results_report(const std::filesystem::path& folder);

// The same and, for a sweep, each variant's page first: every page a
// results folder has. Returns the files written, the folder's last.
std::vector<std::filesystem::path> write_results_reports(const std::filesystem::path& folder);

}  // namespace lavender::html
