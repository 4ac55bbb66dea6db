#include "env.h"

#include <stdexcept>

#include "lavender/campaign/campaign.h"
#include "lavender/campaign/worker.h"
#include "lavender/common/error.h"
#include "lavender/nn/segmenters.h"

namespace lavender::python {
namespace {

// The plan's runs, every variant's in plan order: `run` is an index into them.
sim::RunPlan run_of(const campaign::Plan& plan, int run) {
  const int count = static_cast<int>(plan.run_count());
  if (run < 0 || run >= count) {
    throw InputError("run: must be 0 to " + std::to_string(count - 1) + " (the plan's runs), got " +
                     std::to_string(run));
  }
  for (const campaign::Variant& v : plan.variants) {
    if (run < static_cast<int>(v.runs.size())) return v.runs[static_cast<std::size_t>(run)];
    run -= static_cast<int>(v.runs.size());
  }
  throw std::logic_error("run_of: counted runs not found");
}

}  // namespace

Env::Env(const std::string& scenario, const std::vector<std::string>& sets, int run)
    : plan_(campaign::make_plan(campaign::find_scenario(scenario, "scenario"), sets)),
      original_(run_of(plan_, run)),
      run_(original_),
      cache_(nn::make_segmenter, 2, plan_.loaded) {
  if (original_.params.controller.mode == "external") {
    throw InputError(scenario + ": controller.mode: external is for lavender run and lavender.run; in an Env your code is " +
                     "the controller (step's action)");
  }
  campaign::require_external_allowed(plan_, false);
  cache_.prepare({&original_});  // bad weights fail here, not at the first reset
}

void Env::reset(std::optional<std::uint64_t> seed) {
  stepper_.reset();
  result_.reset();
  run_ = seed ? sim::reseeded(original_, *seed) : original_;
  std::unique_ptr<sim::SteeredDriver> driver = sim::FrameStepper::make_driver(run_.params);
  sim::SteeredDriver& steered = *driver;
  sim::OpenRun open = cache_.open(run_, std::move(driver));
  // The observation has colour whatever the segmenter reads; depth and
  // labels are the same bytes either way, so the run is unchanged.
  open.state().render_all_outputs();
  world_ = open.state().shared_world();
  stepper_.emplace(std::move(open), steered);
}

void Env::check_running() const {
  if (result_) throw std::logic_error("the run has ended and its result is made: reset() to run it again");
  if (!stepper_) throw std::logic_error("no run yet: call reset() first");
}

sim::FrameStepper& Env::stepper() {
  check_running();
  return *stepper_;
}

const sim::RunState& Env::state() const {
  check_running();
  return stepper_->state();
}

std::vector<sim::Event> Env::step(std::optional<control::Velocity> command) { return stepper().step(command); }

std::optional<control::Velocity> Env::builtin_command() {
  sim::FrameStepper& s = stepper();
  if (s.ended()) throw std::logic_error("the run has ended: reset it before asking for a command");
  if (!s.steerable()) return std::nullopt;
  return s.builtin_decision().command;
}

const sim::RunResult& Env::result() {
  if (result_) return *result_;
  if (!stepper_) throw std::logic_error("no run yet: call reset() first");
  if (!stepper_->ended()) throw std::logic_error("the run has not ended: step it to its end first");
  result_ = std::move(*stepper_).finish();
  stepper_.reset();
  return *result_;
}

void Env::write(const std::filesystem::path& folder) {
  sim::RunResult r = result();
  campaign::write_run_folder(folder, r, world_->field, run_.params.loop.trajectory_every_ticks);
}

}  // namespace lavender::python
