// One run of a scenario, fully specified: plain data, made by planning
// (plan.h) and read by the loop (run.h). It pulls in no renderer and no
// physics engine, so the campaign's headers stay light.
#pragma once

#include <cstdint>
#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "lavender/field/spec.h"
#include "lavender/physics/urdf_model.h"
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

// What planning loaded to check a plan's files, kept for its runs so that
// they are not loaded twice (open_run.h's RunCache takes it): the robot
// models by robot.urdf as found, and the world specs by world_spec_key
// (world.h).
struct LoadedInputs {
  std::map<std::string, physics::RobotModel> robots;
  std::map<std::string, field::WorldSpec> world_specs;
};

// A result that names its run (index, id, type, seed, corridor, configuration)
// before anything has run: outcome kError until the run says otherwise.
RunResult named_result(const RunPlan& plan);

}  // namespace lavender::sim
