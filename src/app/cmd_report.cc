// lavender report FOLDER: makes a results folder's report.html again from
// its files (html/results_report.h, docs/report.md).
#include <iostream>

#include "args.h"
#include "commands.h"
#include "lavender/common/error.h"
#include "lavender/html/results_report.h"

namespace lavender::app {

int cmd_report(const Argv& argv) {
  const auto args =
      ArgParser("report",
                "Makes report.html in a results folder again from its files: one page that opens from disk\n"
                "with its pictures inlined: what was run, the tables, the sweep pictures, and each run's\n"
                "outcome, RMSE, plants damaged, interventions, pictures and video (docs/report.md).\n"
                "lavender run and lavender merge write it themselves. FOLDER is what they wrote (a\n"
                "scenario's results, a sweep with its variants' folders, a merged shard folder) or one\n"
                "run's folder. Refuses a folder that holds no summary.json, sweep.csv or result.json (exit 2).")
          .positional("FOLDER", "a results folder, a sweep folder, or one run's folder")
          .exit_statuses("report.html is written (in a sweep, every variant's too); the files are printed")
          .parse(argv);
  if (!args) return kExitOk;
  for (const auto& file : html::write_results_reports(args->positional()[0])) std::cout << file.string() << "\n";
  return kExitOk;
}

}  // namespace lavender::app
