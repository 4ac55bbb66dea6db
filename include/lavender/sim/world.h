// Everything a run reads and never changes: the generated field, the plant
// meshes, the robot model and the field's static physics scene. Kept apart
// from per-run state so that it can be built once and shared read-only by
// every run that drives it (docs/architecture.md#what-is-per-world-what-is-per-run).
#pragma once

#include <filesystem>
#include <memory>

#include "lavender/field/field.h"
#include "lavender/field/spec.h"
#include "lavender/mesh/model_meshes.h"
#include "lavender/physics/static_scene.h"
#include "lavender/physics/urdf_model.h"
#include "lavender/sim/scenario.h"

namespace lavender::sim {

struct World {
  field::Field field;
  // Shared: every field of one world file has the same models, and a worker
  // keeps them loaded across its runs (worker.h). Empty for validation only.
  std::shared_ptr<const mesh::ModelMeshes> meshes;
  physics::RobotModel robot;
  // Built by load_world. A World made by hand may leave it empty: each run
  // then builds its own from the field.
  std::shared_ptr<const physics::StaticScene> physics_scene;
};

// The field a run drives: the world file with its overrides, generated with
// the world seed (or the run seed when seed_per_run), with the assets beside
// the world file or on the search path. `world.file` and `robot.urdf` are
// paths as found by planning (plan.h). Throws InputError.
field::Field make_field(const WorldRef& world, std::uint64_t run_seed);
// The same from the world's spec, loaded already (planning's: plan.h).
field::Field make_field(const field::WorldSpec& spec, const WorldRef& world, std::uint64_t run_seed);

// What a world spec is loaded from: its file and overrides, as one key.
std::string world_spec_key(const WorldRef& world);

// Loads a whole world. `with_meshes` false skips the meshes (validation only).
// Throws InputError.
std::shared_ptr<const World> load_world(const WorldRef& world, const physics::RobotParams& robot,
                                        std::uint64_t run_seed, bool with_meshes = true);

}  // namespace lavender::sim
