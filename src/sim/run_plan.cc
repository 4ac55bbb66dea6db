#include "lavender/sim/run_plan.h"

#include <cstdio>

namespace lavender::sim {

std::string run_id(int index, std::uint64_t seed) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "run_%02d_seed_%llu", index, static_cast<unsigned long long>(seed));
  return buf;
}

RunPlan reseeded(const RunPlan& plan, std::uint64_t seed) {
  RunPlan r = plan;
  r.seed = seed;
  r.id = run_id(r.index, seed);
  if (r.config_used.contains("run")) {
    r.config_used["run"]["seed"] = seed;
    r.config_used["run"]["id"] = r.id;
  }
  return r;
}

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
