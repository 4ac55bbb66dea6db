// A small shared object linked against the loop, as a Python extension or a
// plugin would be: one C entry point that plans a scenario's first run,
// opens it (open_run.h) and drives it to its end, writing the
// trajectory.csv text it would have. Loaded with dlopen by
// shared_object_test.cc.
#include <exception>
#include <fstream>

#include "lavender/campaign/plan.h"
#include "lavender/perception/label_segmenters.h"
#include "lavender/sim/open_run.h"
#include "lavender/sim/report.h"

// 0: the run succeeded, 1: it ended otherwise, 2: an exception (its message
// in `csv_out`).
extern "C" __attribute__((visibility("default"))) int lavender_drive_first_run(const char* scenario_file,
                                                                                const char* csv_out) {
  using namespace lavender;
  std::ofstream out(csv_out);
  try {
    const campaign::Plan plan = campaign::make_plan(scenario_file, {});
    const sim::RunPlan& r = plan.variants.at(0).runs.at(0);
    sim::RunCache cache(perception::make_basic_segmenter);
    sim::OpenRun run = cache.open(r);
    while (run.step()) {
    }
    const sim::RunResult result = std::move(run).finish();
    out << sim::run_file_texts(result, r.params.loop.trajectory_every_ticks).trajectory_csv;
    return result.success ? 0 : 1;
  } catch (const std::exception& e) {
    out << e.what();
    return 2;
  }
}
