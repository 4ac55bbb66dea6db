// Everything a run reads and never changes: the generated field, the plant
// meshes, the robot model and the field's static physics scene. Built once,
// shared read-only by every run that drives it: the loaded world apart from
// per-run state (docs/architecture.md).
#pragma once

#include <filesystem>
#include <memory>

#include "lavender/field/field.h"
#include "lavender/physics/static_scene.h"
#include "lavender/physics/urdf_model.h"
#include "lavender/render/renderer.h"
#include "lavender/sim/scenario.h"

namespace lavender::sim {

struct World {
  field::Field field;
  render::ModelMeshes meshes;
  physics::RobotModel robot;
  // Built by load_world. A World made by hand may leave it empty: each run
  // then builds its own from the field.
  std::shared_ptr<const physics::StaticScene> physics_scene;
};

// Paths in scenarios (world files, the URDF, assets) are relative to the
// repository's root: the folder holding worlds/, assets/ and scenarios/.
// Found from LAVENDER_ROOT, else upwards from the current folder, else
// upwards from the program's own location.
std::filesystem::path repository_root();
std::filesystem::path resolve(const std::string& path);

// The field a run drives: the world file with its overrides, generated with
// the world seed (or the run seed when seed_per_run). Throws InputError.
field::Field make_field(const WorldRef& world, std::uint64_t run_seed);

// Loads a whole world. `with_meshes` false skips the meshes (validation only).
// Throws InputError.
std::shared_ptr<const World> load_world(const WorldRef& world, const physics::RobotParams& robot,
                                        std::uint64_t run_seed, bool with_meshes = true);

}  // namespace lavender::sim
