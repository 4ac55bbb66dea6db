#include "lavender/sim/world.h"

#include "lavender/field/generator.h"
#include "lavender/field/spec.h"
#include "lavender/render/renderer.h"

namespace lavender::sim {

field::Field make_field(const WorldRef& world, std::uint64_t run_seed) {
  return make_field(field::load_world(world.file, world.set), world, run_seed);
}

field::Field make_field(const field::WorldSpec& spec, const WorldRef& world, std::uint64_t run_seed) {
  return field::generate_field(spec, world.seed_per_run ? run_seed : world.seed, world.file);
}

std::string world_spec_key(const WorldRef& world) {
  std::string key = world.file + "|";
  for (const auto& o : world.set) key += o + ";";
  return key;
}

std::shared_ptr<const World> load_world(const WorldRef& world, const physics::RobotParams& robot,
                                        std::uint64_t run_seed, bool with_meshes) {
  auto w = std::make_shared<World>();
  w->field = make_field(world, run_seed);
  w->robot = physics::load_urdf(robot.urdf);
  w->physics_scene = physics::StaticScene::build(w->field);
  if (with_meshes) w->meshes = std::make_shared<const mesh::ModelMeshes>(field::load_model_meshes(w->field.models));
  return w;
}

}  // namespace lavender::sim
