// One run of a scenario, fully specified: plain data, made by planning
// (plan.h) and read by the loop (run.h). It pulls in no renderer and no
// physics engine, so the campaign's headers stay light.
#pragma once

#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "lavender/sim/result.h"
#include "lavender/sim/scenario.h"

namespace lavender::sim {

struct RunPlan {
  int index = 0;
  std::string id;                   // run folder name
  std::string type;                 // the table's test type
  std::uint64_t seed = 0;
  int corridor = 0;                 // a coverage run's first
  ScenarioParams params;            // this run's settings, its `set` applied
  nlohmann::json config_used;       // params as JSON, defaults filled in
  nlohmann::json inputs;            // the files it reads, hashed (provenance.h)
  nlohmann::json command;           // the command line that planned it, or null
};

// A result that names its run (index, id, type, seed, corridor, configuration)
// before anything has run: outcome kError until the run says otherwise.
RunResult named_result(const RunPlan& plan);

}  // namespace lavender::sim
