// One closed-loop run: integer ticks, physics every tick, the camera every
// physics.rate_hz / loop.camera_rate_hz ticks. A tick is six stages, each a
// plain call on the run's state (docs/architecture.md):
//
//   sense     render RGB-D + labels from the robot's camera      (camera ticks)
//   perceive  segment the frame into a crop mask                 (camera ticks
//             in the rows)
//   decide    the controller's decision; its command is queued   (camera ticks)
//             for the latency (latency_queue.h)
//   actuate   the command due now in force, one physics step
//   record    the tick's sample and brush events
//   monitor   the monitors (monitors.h): they may end the run
//
// On the other ticks the three camera stages do nothing.
//
// start_run() makes the state, step() runs one tick's stages and finish()
// makes the result with its metrics; simulate() is those three. A caller
// that needs to look between stages (a bag recorder, a video writer, a
// mission that drives several rows) calls the stages itself, all six, in
// that order, every tick, and reads RunState in between: the frame after
// sense, the mask after perceive, the decision after decide, the sample
// after record, the verdict after monitor. A stage out of order throws
// std::logic_error.
//
// A run is a function of (world, run plan): no clock, no global state. The
// wall-clock timings it reports are measurements only and feed nothing back.
// The world must outlive the state (the physics holds its robot model).
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "lavender/common/rng.h"
#include "lavender/control/row_follower.h"
#include "lavender/geometry/polyline.h"
#include "lavender/perception/segmenter.h"
#include "lavender/physics/world.h"
#include "lavender/render/view.h"
#include "lavender/sim/latency_queue.h"
#include "lavender/sim/monitors.h"
#include "lavender/sim/odometry.h"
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
  nlohmann::json inputs;            // the files it reads, hashed (provenance.h)
  nlohmann::json command;           // the command line that planned it, or null
};

// A result that names its run (index, id, type, seed, corridor, configuration)
// before anything has run: outcome kError until the run says otherwise.
RunResult named_result(const RunPlan& plan);

enum class Stage { kSense, kPerceive, kDecide, kActuate, kRecord, kMonitor, kEnded };
const char* stage_name(Stage stage);  // "sense", "perceive", ...

struct Mission;  // coverage.h

// Everything one run owns and changes. Made by start_run(), changed only by
// the stages; callers read it between them. A coverage run's mission
// (coverage.h) renews row_length_m, the controller, the monitors and the
// centerline at each hand-over to the next corridor.
struct RunState {
  // Fixed when the run starts.
  ScenarioParams params;                 // the plan's
  int corridor = 0;                      // index into the field's corridors (a coverage run's first)
  double row_length_m = 0;               // of that corridor's centerline (a coverage run's: of the current leg's)
  std::int64_t ticks_per_frame = 1;      // physics ticks per camera frame
  render::RenderOutputs outputs = render::RenderOutputs::kAll;  // what the segmenter and controller read

  // The run's own objects.
  std::unique_ptr<physics::PhysicsWorld> physics;  // on the world's static scene
  control::RowFollower controller;       // by controller.mode
  Rng camera_rng;                        // a draw a frame: the frame's sensor-noise seed
  Monitors monitors;
  LatencyQueue commands;                 // decided, not yet in force
  WheelOdometry odometry;                // from the measured wheel speeds, updated by actuate
  std::shared_ptr<Mission> mission;      // a coverage run's route and phase (coverage.h); null for one row

  // Where the run is.
  geometry::Polyline2 centerline;        // what s and lateral are measured along: the corridor's (a coverage run's current leg's)
  std::int64_t tick = 0;                 // physics steps run since the start: actuate adds one
  Stage next = Stage::kSense;            // the stage due
  bool camera_tick = false;              // this tick takes a frame (set by sense)
  render::RgbdFrame frame{};             // the latest frame (sense)
  cv::Mat mask{};                        // its crop mask at perception size (perceive); empty where a mission drives
  control::Decision decision{};          // the latest decision, held between frames (decide)
  physics::DriveCommand in_force{};      // the command the wheels follow (actuate)
  std::optional<Verdict> verdict{};      // how the run ended, once it has (monitor)
  RunResult result;                      // named; the samples, events and timings so far
  std::chrono::steady_clock::time_point wall_start;  // for result.wall_seconds

  double t_s() const { return static_cast<double>(tick) * physics->dt_s(); }  // simulated time
  bool ended() const { return verdict.has_value(); }
};

// The camera's calibration at the controller's image size (the perception
// size), for the robust follower.
control::CameraGeometry controller_camera(const render::CameraParams& camera, int width, int height);
// The same from intrinsics at the recorded size and the camera's pose in
// the base frame (a bag's camera_info and tf: lavender replay).
control::CameraGeometry controller_camera(const render::Intrinsics& k, const Eigen::Isometry3d& base_from_camera,
                                          int width, int height);

// Builds the run's physics on the world's static scene, puts the robot at its
// start pose (plan.params.start, drawn from the run seed) and lets it settle
// on its wheels; the clock starts after that, at tick 0. Throws InputError,
// std::out_of_range for a corridor the field does not have.
RunState start_run(const World& world, const RunPlan& plan);

// The stages, in order (see the top of this file).
void sense(RunState& run, render::View& view);
void perceive(RunState& run, perception::Segmenter& segmenter);
void decide(RunState& run);
void actuate(RunState& run);
void record(RunState& run);
void monitor(RunState& run);

// One tick: the six stages. Returns false once the run has ended.
bool step(RunState& run, render::View& view, perception::Segmenter& segmenter);

// The result of an ended run: outcome, metrics, the termination event.
// Throws std::logic_error when the run has not ended.
RunResult finish(RunState&& run);

// Called about once per simulated second with the simulated time so far.
using ProgressFn = std::function<void(double sim_seconds)>;

// A whole run: start_run, step until it ends, finish.
RunResult simulate(const World& world, const RunPlan& plan, render::View& view,
                   perception::Segmenter& segmenter, const ProgressFn& progress = {});

}  // namespace lavender::sim
