// A run stepped one camera frame at a time, with each frame's command given
// from outside the loop: what a Python environment (Gymnasium's step), a
// controller in another process or a test drives.
//
//   FrameStepper s(cache.open(plan, FrameStepper::make_driver(plan.params)));
//   while (!s.ended()) s.step(my_command(s.state().frame(), s.state().mask()));
//   const RunResult r = std::move(s).finish();
//
// Between two steps the run stands after the perceive stage of a camera
// tick: state() holds that frame and its mask, and the next decide stage is
// the frame's decision. step(command) runs that decision (the command
// queued with the loop's latency, as the built-in driver's is) and the
// ticks after it until the next frame has been perceived or the run ends.
//
// The scenario's own driver (the row follower of controller.mode) sees every
// frame whatever drives: builtin_decision() is its decision for the current
// frame, made once; a step with a command takes the built-in decision's view
// of the row (gap or corridor estimate, end of row) with that command in
// place of its own, so that the monitors judge the run as they judge the
// program's (row lost, end of row). A step without a command is the
// built-in decision as it is: a run stepped with nullopt, or with the
// built-in command, gives the bytes `lavender run` writes.
//
// In a coverage run the commands drive in the rows; on the headland the
// headland driver decides and a step's command is ignored.
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "lavender/control/controller.h"
#include "lavender/sim/driver.h"
#include "lavender/sim/open_run.h"
#include "lavender/sim/result.h"
#include "lavender/sim/run.h"

namespace lavender::sim {

// The row driver a FrameStepper steers: the scenario's row follower, with
// the command of the frame set from outside.
class SteeredDriver final : public Driver {
 public:
  explicit SteeredDriver(const ScenarioParams& params) : builtin_(params) {}

  control::Decision decide(const DriverInput& in) override;
  void reset() override;

  // The built-in driver's decision for this frame, made once per frame.
  const control::Decision& builtin(const DriverInput& in);
  // The command of the next decision; nullopt: the built-in one.
  void set_command(std::optional<control::Velocity> command) { command_ = command; }

 private:
  RowFollowerDriver builtin_;
  std::optional<control::Decision> builtin_decision_;  // of the frame not yet decided
  std::optional<control::Velocity> command_;
};

class FrameStepper {
 public:
  // The driver to open the run with (RunCache::open's `driver`).
  static std::unique_ptr<SteeredDriver> make_driver(const ScenarioParams& params);

  // `run` opened with a driver from make_driver(), which `driver` points at;
  // runs it to its first frame's perceive stage.
  FrameStepper(OpenRun run, SteeredDriver& driver);

  const RunState& state() const { return run_.state(); }
  bool ended() const { return run_.state().ended(); }
  // Whether the current frame's command is the caller's (false on a coverage
  // run's headland, where the headland driver decides).
  bool steerable() const;

  // The built-in driver's decision for the current frame (not yet applied).
  // Throws std::logic_error once the run has ended.
  const control::Decision& builtin_decision();

  // Decides the current frame with `command` (nullopt: the built-in
  // decision) and runs on to the next frame. Returns the events the step
  // added. Throws std::logic_error once the run has ended.
  std::vector<Event> step(std::optional<control::Velocity> command);

  // The ended run's result (OpenRun::finish). Throws std::logic_error when
  // it has not ended.
  RunResult finish() &&;

 private:
  void run_to_next_frame();  // from a decide stage due on to the next frame's decide
  OpenRun run_;
  SteeredDriver* driver_;
};

}  // namespace lavender::sim
