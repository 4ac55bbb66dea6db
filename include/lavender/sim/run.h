// One closed-loop run: integer ticks, physics every tick, the camera every
// physics.rate_hz / loop.camera_rate_hz ticks, and between them, as plain
// calls in a fixed order rather than callbacks, so that the order of a tick
// reads in one place (docs/architecture.md#one-run-tick-by-tick):
//
//   render RGB-D + labels -> segment -> control -> (latency) -> command
//   -> physics step -> record -> monitors
//
// A run is a function of (world, run plan): no clock, no global state. The
// wall-clock timings it reports are measurements only and feed nothing back.
#pragma once

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "lavender/perception/segmenter.h"
#include "lavender/render/view.h"
#include "lavender/sim/result.h"
#include "lavender/sim/scenario.h"
#include "lavender/sim/world.h"

namespace lavender::sim {

// One run of a scenario, fully specified.
struct RunPlan {
  int index = 0;
  std::string id;                   // run folder name
  std::string type;                 // the table's test type
  std::uint64_t seed = 0;
  int corridor = 0;
  ScenarioParams params;            // this run's settings, its `set` applied
  nlohmann::json config_used;       // params as JSON, defaults filled in
};

// A result that names its run (index, id, type, seed, corridor, configuration)
// before anything has run: outcome kError until the run says otherwise.
RunResult named_result(const RunPlan& plan);

// Called about once per simulated second with the simulated time so far.
using ProgressFn = std::function<void(double sim_seconds)>;

RunResult simulate(const World& world, const RunPlan& plan, render::View& view,
                   perception::Segmenter& segmenter, const ProgressFn& progress = {});

}  // namespace lavender::sim
