// The C++ side of lavender.Env (python/lavender/__init__.py): one closed-loop
// run of a scenario, stepped one camera frame at a time (sim/frame_stepper.h),
// with its observation, its state and its result as plain C++ values that
// module.cc turns into numpy arrays and dicts. Nothing here knows Python.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <thread>
#include <optional>
#include <string>
#include <vector>

#include "lavender/campaign/plan.h"
#include "lavender/control/controller.h"
#include "lavender/sim/frame_stepper.h"
#include "lavender/sim/open_run.h"

namespace lavender::python {

class Env {
 public:
  // Plans `scenario` (a path, or a shipped scenario's name) with `sets`
  // ("key=value", as --set) and takes its run number `run`. Throws
  // InputError for bad input, std::out_of_range for a run the plan lacks.
  Env(const std::string& scenario, const std::vector<std::string>& sets, int run);

  // Opens the run (again) from its start: with `seed`, the same run with
  // that run seed (its start pose and sensor noise drawn from it).
  void reset(std::optional<std::uint64_t> seed);
  // One frame (FrameStepper::step): `command` nullopt lets the scenario's
  // driver decide. Returns the events the step added.
  std::vector<sim::Event> step(std::optional<control::Velocity> command);
  // The scenario's driver's command for the current frame, not applied;
  // nullopt where the caller does not steer (a coverage run's headland).
  std::optional<control::Velocity> builtin_command();

  bool started() const { return stepper_.has_value(); }
  // Whether the current frame's command is the caller's (FrameStepper::steerable).
  bool steerable() const { return stepper_ && stepper_->steerable(); }
  const sim::RunState& state() const;
  const sim::RunPlan& plan() const { return run_; }
  // The ended run's result; its files as `lavender run` writes them into
  // `folder` (made if missing). Throw std::logic_error before the end.
  const sim::RunResult& result();
  void write(const std::filesystem::path& folder);

  // The thread that made the Env: its renderer's GL context is current
  // there, and EGL binds a context to one thread, so module.cc refuses calls
  // from any other.
  std::thread::id owner() const { return owner_; }

 private:
  void check_running() const;    // throws std::logic_error when no run is in progress
  sim::FrameStepper& stepper();  // the run in progress

  campaign::Plan plan_;
  sim::RunPlan original_;  // the plan's run
  sim::RunPlan run_;       // the run in progress: the plan's, or reseeded by reset(seed)
  sim::RunCache cache_;
  std::shared_ptr<const sim::World> world_;  // the run's, kept past its end for write()
  std::optional<sim::FrameStepper> stepper_;
  std::optional<sim::RunResult> result_;  // once ended
  std::thread::id owner_ = std::this_thread::get_id();
};

}  // namespace lavender::python
