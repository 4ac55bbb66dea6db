#include "lavender/sim/frame_stepper.h"

#include <stdexcept>

namespace lavender::sim {

control::Decision SteeredDriver::decide(const DriverInput& in) {
  control::Decision d = builtin_decision_ ? std::move(*builtin_decision_) : builtin_.decide(in);
  builtin_decision_.reset();
  if (command_) d.command = *command_;
  return d;
}

void SteeredDriver::reset() {
  builtin_.reset();
  builtin_decision_.reset();
}

const control::Decision& SteeredDriver::builtin(const DriverInput& in) {
  if (!builtin_decision_) builtin_decision_ = builtin_.decide(in);
  return *builtin_decision_;
}

std::unique_ptr<SteeredDriver> FrameStepper::make_driver(const ScenarioParams& params) {
  return std::make_unique<SteeredDriver>(params);
}

FrameStepper::FrameStepper(OpenRun run, SteeredDriver& driver) : run_(std::move(run)), driver_(&driver) {
  run_to_next_frame();
}

bool FrameStepper::steerable() const { return &run_.state().course().driver() == driver_; }

// Runs stages until a camera tick's decide is due (its frame sensed and
// perceived) or the run has ended.
void FrameStepper::run_to_next_frame() {
  RunState& s = run_.state();
  for (;;) {
    if (s.next() == Stage::kSense) {
      sense(s, run_.view());
      perceive(s, run_.segmenter());
      if (s.camera_tick()) return;  // decide is due on this frame
    }
    decide(s);
    actuate(s);
    record(s);
    monitor(s);
    if (s.ended()) return;
  }
}

const control::Decision& FrameStepper::builtin_decision() {
  if (ended()) throw std::logic_error("the run has ended: no frame to decide");
  if (!steerable()) throw std::logic_error("a coverage run's headland: the headland driver decides this frame");
  const control::Decision* d = nullptr;
  with_driver_input(run_.state(), [&](const DriverInput& in) { d = &driver_->builtin(in); });
  return *d;
}

std::vector<Event> FrameStepper::step(std::optional<control::Velocity> command) {
  if (ended()) throw std::logic_error("the run has ended: reset it before stepping again");
  const std::size_t events_before = run_.state().result().events.size();
  driver_->set_command(command);
  RunState& s = run_.state();
  decide(s);
  driver_->set_command(std::nullopt);
  actuate(s);
  record(s);
  monitor(s);
  if (!s.ended()) run_to_next_frame();
  const std::vector<Event>& all = s.result().events;
  return {all.begin() + static_cast<std::ptrdiff_t>(events_before), all.end()};
}

RunResult FrameStepper::finish() && { return std::move(run_).finish(); }

}  // namespace lavender::sim
