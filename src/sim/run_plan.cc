#include "lavender/sim/run_plan.h"

namespace lavender::sim {

RunResult named_result(const RunPlan& plan) {
  RunResult r;
  r.index = plan.index;
  r.id = plan.id;
  r.type = plan.type;
  r.seed = plan.seed;
  r.corridor = plan.corridor;
  r.config_used = plan.config_used;
  r.inputs = plan.inputs;
  r.command = plan.command;
  r.metrics.rmse_spacing_m = plan.params.loop.rmse_spacing_m;  // a run that fails before driving has it too
  return r;
}

}  // namespace lavender::sim
