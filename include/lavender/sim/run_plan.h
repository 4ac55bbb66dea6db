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

// "run_03_seed_7": a run's folder name from its index and seed.
std::string run_id(int index, std::uint64_t seed);

// The same run with another run seed: its seed, id and config_used's "run"
// entry changed, nothing else (its start pose and sensor noise are drawn
// from the seed when the run starts).
RunPlan reseeded(const RunPlan& plan, std::uint64_t seed);

// A result that names its run (index, id, type, seed, corridor, configuration)
// before anything has run: outcome kError until the run says otherwise.
RunResult named_result(const RunPlan& plan);

}  // namespace lavender::sim
