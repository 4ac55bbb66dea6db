// One way to open a run: a RunCache keeps what runs share (the render
// Context, segmenters, robot models, plant meshes, the last few fields with
// their physics and render scenes) and open() assembles a run from it: the
// world, its scene, a View, the segmenter, the driver and the started state.
//
//   sim::RunCache cache(nn::make_segmenter);
//   const campaign::Plan plan = campaign::make_plan("scenarios/smoke.yaml", {});  // campaign/plan.h
//   sim::OpenRun run = cache.open(plan.variants[0].runs[0], std::make_unique<MyDriver>());
//   while (run.step()) { /* read run.state() */ }
//   const sim::RunResult result = std::move(run).finish();
//
// The program's batch workers and the tests open their runs here; callers
// that render a field without a run (lavender render and dataset, the
// render benchmark) use render/field_view.h.
//
// Each run still makes its own View, physics world, drivers and random
// streams, so a run gives the same bytes whether its cache is fresh or has
// opened many others (tests/campaign/worker_test.cc). What a run took to set up,
// and which parts came from the cache, is in its timing.setup (result.h).
//
// Threading: one thread at a time (the render Context's rule). A RunCache
// outlives the runs it opened: their scenes and segmenters are its.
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
#include "lavender/render/view.h"
#include "lavender/sim/driver.h"
#include "lavender/sim/recorder.h"
#include "lavender/sim/run.h"
#include "lavender/sim/run_plan.h"
#include "lavender/sim/world.h"

namespace lavender::sim {

// Makes a segmenter from its settings (nn/segmenters.h's make_segmenter
// knows every one; a caller may pass its own).
using SegmenterFactory = std::function<std::unique_ptr<perception::Segmenter>(const perception::PerceptionParams&)>;

class OpenRun;

class RunCache {
 public:
  // `max_fields`: how many fields (with their physics and render scenes) to
  // keep; the least recently used goes first. `loaded`: what planning
  // loaded (plan.h's Plan::loaded): its robot models and world specs are
  // used instead of loading them again.
  explicit RunCache(SegmenterFactory make_segmenter, std::size_t max_fields = 2,
                    std::shared_ptr<const LoadedInputs> loaded = nullptr);
  ~RunCache();
  RunCache(const RunCache&) = delete;
  RunCache& operator=(const RunCache&) = delete;

  // Builds the segmenters these runs need, ahead of any run (its time
  // counts towards the next run's set-up): throws what the factory throws
  // (InputError for weights that do not load).
  void prepare(const std::vector<const RunPlan*>& runs);

  // The run `plan` asks for, started (run.h's start_run) and ready to step.
  // `driver` decides in the rows (null: the row follower of
  // controller.mode). Throws what loading the world and the segmenter
  // throws (InputError), and start_run's errors; nothing is cached from a
  // part that threw.
  OpenRun open(const RunPlan& plan, std::unique_ptr<Driver> driver = nullptr);

  // The render Context, made on first use: for callers that render views of
  // fields of their own (render::Scene, render::View).
  render::Context& context();

  std::size_t fields_cached() const { return fields_.size(); }

 private:
  struct CachedField;
  render::Context& context(SetupTiming& setup);
  perception::Segmenter& segmenter(const perception::PerceptionParams& params, SetupTiming& setup);
  const physics::RobotModel& robot(const std::filesystem::path& urdf, SetupTiming& setup);
  std::shared_ptr<const mesh::ModelMeshes> meshes(const field::Field& field, SetupTiming& setup);
  CachedField& field(const RunPlan& plan, SetupTiming& setup);
  const field::WorldSpec* planned_spec(const WorldRef& world) const;  // planning's, or null

  SegmenterFactory make_segmenter_;
  std::size_t max_fields_;
  std::shared_ptr<const LoadedInputs> loaded_;
  SetupTiming prepared_;  // what prepare() took, not yet counted
  // Declared first, destroyed last: every Scene below uploads into it.
  std::unique_ptr<render::Context> context_;
  std::map<std::string, std::unique_ptr<perception::Segmenter>> segmenters_;
  std::map<std::filesystem::path, physics::RobotModel> robots_;
  std::map<std::string, std::shared_ptr<const mesh::ModelMeshes>> meshes_;
  std::list<std::unique_ptr<CachedField>> fields_;  // most recently used first
};

// An assembled run: its own View and state on the cache's scene and
// segmenter. Step it, or call the stages on state() yourself (run.h), then
// finish().
class OpenRun {
 public:
  OpenRun(OpenRun&&) = default;

  const World& world() const { return state_.world(); }
  const RunState& state() const { return state_; }
  RunState& state() { return state_; }
  render::View& view() { return *view_; }
  perception::Segmenter& segmenter() { return *segmenter_; }

  // One tick's six stages; false once the run has ended.
  bool step() { return sim::step(state_, *view_, *segmenter_); }

  // The ended run's result, with what its set-up took. Throws
  // std::logic_error when it has not ended.
  RunResult finish() &&;

  // Drives the run to its end with `recorders` watching every stage
  // (recorder.h) and returns finish()'s result; the recorders' end() has
  // seen it.
  RunResult run_to_end(Recorders& recorders, const ProgressFn& progress = {}) &&;

 private:
  friend class RunCache;
  OpenRun(RunState state, std::unique_ptr<render::View> view, perception::Segmenter& segmenter, SetupTiming setup);

  RunState state_;
  std::unique_ptr<render::View> view_;
  perception::Segmenter* segmenter_;
  SetupTiming setup_;  // the cache's part; start_s is the state's
};

}  // namespace lavender::sim
