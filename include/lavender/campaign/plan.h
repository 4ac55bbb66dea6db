// Expanding a scenario file into the runs it asks for: every variant of its
// sweep times every run of its run list, each with its own configuration as
// used. Everything is read and validated here, before any run starts.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "lavender/config/document.h"
#include "lavender/sim/outline.h"
#include "lavender/sim/run_plan.h"

namespace lavender::campaign {

using KeyValues = std::vector<std::pair<std::string, std::string>>;  // (key, value as written)

struct Variant {
  std::string id;          // "" without a sweep, else "variant_000"...
  KeyValues values;        // the swept keys' values for this variant
  std::vector<sim::RunPlan> runs;
};

struct Plan {
  std::string name;                  // results/<name>/
  std::filesystem::path file;        // the scenario file; empty when planned from text
  nlohmann::json config_given;       // the file as written, with the command line's --set applied
  nlohmann::json config_used;        // the scenario's settings with defaults filled in (before per-run changes)
  std::vector<std::string> sweep_keys;
  std::vector<Variant> variants;     // one, without a sweep
  std::shared_ptr<const sim::LoadedInputs> loaded;  // what planning loaded, for the runs (run_plan.h)
  std::size_t run_count() const;
};

// Reads the scenario and expands it. Throws InputError naming the file and
// key for any bad value, unknown key, impossible combination, missing world,
// corridor that does not exist, a segmenter `run` cannot feed (mask), or a
// URDF that physics::load_urdf refuses (each distinct URDF is loaded once:
// its values, meshes and wheels). The nn weights and TorchScript models are
// found here but are the caller's to load: its segmenter factory builds
// (and so checks) them before any run (campaign.h's run_scenario).
Plan make_plan(const std::filesystem::path& scenario_file, const std::vector<std::string>& cli_sets);
// The same from scenario text: `name` stands for the file in messages and
// in the inputs (hashed from the text), its stem is the plan's name when
// the scenario has none; relative paths in it (world.file, robot.urdf,
// perception.model) start from `folder` and then the search path.
Plan make_plan_from_text(const std::string& text, const std::string& name, const std::filesystem::path& folder,
                         const std::vector<std::string>& cli_sets = {});
// The same from a parsed document (config/document.h), named by its source.
Plan make_plan_from_document(const config::Document& document, const std::filesystem::path& folder,
                             const std::vector<std::string>& cli_sets = {});

// A plan that starts programs (controller.mode or perception.segmenter
// external) runs only when
// `allowed` (lavender run --allow-external) or LAVENDER_ALLOW_EXTERNAL=1:
// a scenario file is data. Throws InputError naming the key and command.
void require_external_allowed(const Plan& plan, bool allowed);

// What the reports need of the plan (outline.h).
sim::PlanOutline outline_of(const Plan& plan);

// A fingerprint of everything the runs will do: every run's configuration
// as used, in plan order (shard.h). Equal plans, equal hashes.
std::string plan_hash(const Plan& plan);

}  // namespace lavender::campaign
