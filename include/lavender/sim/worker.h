// What a long-lived worker keeps from run to run, and a run on it.
//
// Most of a run's set-up is building its world, not driving it. A worker
// builds each part once and keeps it, immutable, for the runs after:
//
//   the render Context     EGL and the compiled programs, one per worker
//   segmenters             by their perception settings (weights load once)
//   robot models           by URDF file
//   plant meshes           by the field's model files (every seed of a world has the same)
//   fields                 the last few, by (world, effective seed, render settings):
//                          the Field, its static physics scene and its render Scene
//
// Each run still makes its own View, physics world, controller and random
// streams, so a run gives the same bytes whether its worker is fresh or has
// run many others (tests/sim/worker_test.cc). What a run took to set up, and
// which parts came from the cache, is in its timing.setup (result.h).
//
// Threading: one thread at a time (the render Context's rule).
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <list>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "lavender/perception/params.h"
#include "lavender/perception/segmenter.h"
#include "lavender/physics/urdf_model.h"
#include "lavender/render/context.h"
#include "lavender/render/scene.h"
#include "lavender/sim/recorder.h"
#include "lavender/sim/report.h"
#include "lavender/sim/run.h"
#include "lavender/sim/world.h"

namespace lavender::sim {

using SegmenterFactory = std::function<std::unique_ptr<perception::Segmenter>(const perception::PerceptionParams&)>;

class Worker {
 public:
  // `max_fields`: how many fields (with their physics and render scenes) to
  // keep; the least recently used goes first. `make_recorders`: the
  // recorders a run asks for (recorder.h); none, or none asked for, runs
  // plain simulate().
  explicit Worker(SegmenterFactory make_segmenter, std::size_t max_fields = 2, RecorderFactory make_recorders = {});
  ~Worker();
  Worker(const Worker&) = delete;
  Worker& operator=(const Worker&) = delete;

  // Builds the segmenters these runs need, ahead of any run (its time
  // counts towards the next run's set-up): throws what the factory throws
  // (InputError for weights that do not load).
  void prepare(const std::vector<const RunPlan*>& runs);

  // Runs `plan` and writes its files into `run_dir` (created if missing):
  // the recorders' files (run.bag, run.mp4) as the run ends, then
  // trajectory.csv, trajectory.tum, events.jsonl, trajectory.png and, last,
  // result.json, whose presence marks the run finished. Returns the result
  // and the texts written. Exceptions propagate; nothing is cached from a
  // part that threw.
  struct Finished {
    RunResult result;
    RunFileTexts files;
  };
  Finished run(const RunPlan& plan, const std::filesystem::path& run_dir, const ProgressFn& progress = {});

  std::size_t fields_cached() const { return fields_.size(); }

 private:
  struct CachedField;
  render::Context& context(SetupTiming& setup);
  perception::Segmenter& segmenter(const perception::PerceptionParams& params, SetupTiming& setup);
  const physics::RobotModel& robot(const std::filesystem::path& urdf, SetupTiming& setup);
  std::shared_ptr<const mesh::ModelMeshes> meshes(const field::Field& field, SetupTiming& setup);
  CachedField& field(const RunPlan& plan, SetupTiming& setup);

  SegmenterFactory make_segmenter_;
  RecorderFactory make_recorders_;
  std::size_t max_fields_;
  SetupTiming prepared_;  // what prepare() took, not yet counted
  // Declared first, destroyed last: every Scene below uploads into it.
  std::unique_ptr<render::Context> context_;
  std::map<std::string, std::unique_ptr<perception::Segmenter>> segmenters_;
  std::map<std::filesystem::path, physics::RobotModel> robots_;
  std::map<std::string, std::shared_ptr<const mesh::ModelMeshes>> meshes_;
  std::list<std::unique_ptr<CachedField>> fields_;  // most recently used first
};

}  // namespace lavender::sim
