#include "lavender/campaign/worker.h"

#include <chrono>
#include <utility>

#include "lavender/common/stopwatch.h"
#include "lavender/io/files.h"
#include "lavender/io/images.h"
#include "lavender/sim/plots.h"
#include "lavender/sim/report.h"

namespace lavender::campaign {

using sim::LoadedInputs;
using sim::OpenRun;
using sim::ProgressFn;
using sim::RecorderFactory;
using sim::Recorders;
using sim::RunPlan;
using sim::RunResult;
using sim::SegmenterFactory;
using sim::World;
using sim::plot_coverage;
using sim::plot_run;
using sim::result_json;
using sim::run_file_texts;
using sim::write_samples_and_events;
namespace fs = std::filesystem;

using Clock = std::chrono::steady_clock;

sim::RunFileTexts write_run_folder(const fs::path& run_dir, sim::RunResult& r, const field::Field& field,
                                   int every_ticks) {
  const auto t1 = Clock::now();
  sim::RunFileTexts files = run_file_texts(r, every_ticks);
  write_samples_and_events(run_dir, files);
  io::write_bgr(run_dir / "trajectory.png", r.coverage ? plot_coverage(field, r) : plot_run(field, r));
  r.timing.output_s = seconds_since(t1);
  // result.json last, now with the output time: its presence marks the run finished.
  files.result_json = result_json(r).dump(2) + "\n";
  io::write_file_atomic(run_dir / "result.json", files.result_json);
  return files;
}

Worker::Worker(SegmenterFactory make_segmenter, std::size_t max_fields, RecorderFactory make_recorders,
               std::shared_ptr<const LoadedInputs> loaded)
    : cache_(std::move(make_segmenter), max_fields, std::move(loaded)), make_recorders_(std::move(make_recorders)) {}

Worker::Finished Worker::run(const RunPlan& plan, const fs::path& run_dir, const ProgressFn& progress) {
  try {
    OpenRun open = cache_.open(plan, externals_.driver_for(plan));
    Recorders recorders = make_recorders_ ? make_recorders_(plan, run_dir) : Recorders{};
    // Recorders open their files in begin(), into the run's folder.
    if (!recorders.empty()) fs::create_directories(run_dir);
    const std::shared_ptr<const World> world = open.state().shared_world();  // for the picture, after the run
    Finished done{std::move(open).run_to_end(recorders, progress), {}};
    externals_.finish(done.result);
    done.files = write_run_folder(run_dir, done.result, world->field, plan.params.loop.trajectory_every_ticks);
    return done;
  } catch (...) {
    externals_.abandon();  // a process mid-run is killed now, not at the next run
    throw;
  }
}

}  // namespace lavender::campaign
