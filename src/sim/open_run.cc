#include "lavender/sim/open_run.h"

#include <utility>

#include "lavender/common/stopwatch.h"
#include "lavender/config/visit.h"
#include "lavender/field/catalogue.h"
#include "lavender/physics/static_scene.h"

namespace lavender::sim {
namespace fs = std::filesystem;
namespace {

// What the field depends on: the world file, its overrides and the seed it
// is generated from; and what its render Scene depends on besides.
std::string field_key(const RunPlan& plan) {
  const WorldRef& w = plan.params.world;
  const std::uint64_t seed = w.seed_per_run ? plan.seed : w.seed;
  return nlohmann::json{{"file", w.file},
                        {"set", w.set},
                        {"seed", seed},
                        {"urdf", plan.params.robot.urdf},
                        {"render", config::to_json(plan.params.render)}}
      .dump();
}

}  // namespace

struct RunCache::CachedField {
  std::string key;
  std::shared_ptr<const World> world;
  std::unique_ptr<const render::Scene> scene;
};

RunCache::RunCache(SegmenterFactory make_segmenter, std::size_t max_fields, std::shared_ptr<const LoadedInputs> loaded)
    : make_segmenter_(std::move(make_segmenter)),
      max_fields_(std::max<std::size_t>(1, max_fields)),
      loaded_(std::move(loaded)) {}

// The Scenes go before the Context they upload into.
RunCache::~RunCache() { fields_.clear(); }

void RunCache::prepare(const std::vector<const RunPlan*>& runs) {
  for (const RunPlan* r : runs) segmenter(r->params.perception, prepared_);
}

render::Context& RunCache::context() {
  SetupTiming ignored;
  return context(ignored);
}

render::Context& RunCache::context(SetupTiming& setup) {
  if (!context_) {
    Stopwatch t(setup.context_s);
    context_ = std::make_unique<render::Context>();
  }
  return *context_;
}

perception::Segmenter& RunCache::segmenter(const perception::PerceptionParams& params, SetupTiming& setup) {
  const std::string key = config::to_json(params).dump();
  auto it = segmenters_.find(key);
  if (it == segmenters_.end()) {
    Stopwatch t(setup.segmenter_s);
    it = segmenters_.emplace(key, make_segmenter_(params)).first;
  }
  return *it->second;
}

const physics::RobotModel& RunCache::robot(const fs::path& urdf, SetupTiming& setup) {
  if (loaded_) {
    if (const auto planned = loaded_->robots.find(urdf.string()); planned != loaded_->robots.end()) return planned->second;
  }
  auto it = robots_.find(urdf);
  if (it == robots_.end()) {
    Stopwatch t(setup.robot_s);
    it = robots_.emplace(urdf, physics::load_urdf(urdf)).first;
  }
  return it->second;
}

std::shared_ptr<const mesh::ModelMeshes> RunCache::meshes(const field::Field& field, SetupTiming& setup) {
  std::string key;
  for (const field::Model& model : field.models) {
    for (const auto& lod : model.lods) key += lod.string() + '\n';
    key += '\n';
  }
  auto& cached = meshes_[key];
  if (!cached) {
    Stopwatch t(setup.meshes_s);
    cached = std::make_shared<const mesh::ModelMeshes>(field::load_model_meshes(field.models));
  }
  return cached;
}

const field::WorldSpec* RunCache::planned_spec(const WorldRef& world) const {
  if (!loaded_) return nullptr;
  const auto it = loaded_->world_specs.find(world_spec_key(world));
  return it == loaded_->world_specs.end() ? nullptr : &it->second;
}

RunCache::CachedField& RunCache::field(const RunPlan& plan, SetupTiming& setup) {
  const std::string key = field_key(plan);
  for (auto it = fields_.begin(); it != fields_.end(); ++it) {
    if ((*it)->key == key) {
      fields_.splice(fields_.begin(), fields_, it);
      return *fields_.front();
    }
  }
  auto world = std::make_shared<World>();
  {
    Stopwatch t(setup.field_s);
    const WorldRef& ref = plan.params.world;
    const field::WorldSpec* spec = planned_spec(ref);
    world->field = spec ? make_field(*spec, ref, plan.seed) : make_field(ref, plan.seed);
  }
  world->robot = robot(plan.params.robot.urdf, setup);
  world->meshes = meshes(world->field, setup);
  {
    Stopwatch t(setup.physics_s);
    world->physics_scene = physics::StaticScene::build(world->field);
  }
  render::Context& gl = context(setup);
  auto entry = std::make_unique<CachedField>();
  entry->key = key;
  {
    Stopwatch t(setup.upload_s);
    entry->scene = std::make_unique<const render::Scene>(gl, world->field, *world->meshes, plan.params.render);
  }
  entry->world = std::move(world);
  // Make room first: the least recently used field and its GPU copies go.
  while (fields_.size() >= max_fields_) fields_.pop_back();
  fields_.push_front(std::move(entry));
  return *fields_.front();
}

OpenRun RunCache::open(const RunPlan& plan, std::unique_ptr<Driver> driver) {
  // What prepare() built counts towards the first run.
  SetupTiming setup = std::exchange(prepared_, SetupTiming{});
  const CachedField& cached = field(plan, setup);
  perception::Segmenter& seg = segmenter(plan.params.perception, setup);
  std::unique_ptr<render::View> view;
  {
    Stopwatch t(setup.view_s);
    view = std::make_unique<render::View>(*cached.scene);
  }
  return OpenRun(start_run(cached.world, plan, std::move(driver)), std::move(view), seg, setup);
}

OpenRun::OpenRun(RunState state, std::unique_ptr<render::View> view, perception::Segmenter& segmenter,
                 SetupTiming setup)
    : state_(std::move(state)), view_(std::move(view)), segmenter_(&segmenter), setup_(setup) {}

namespace {

// The cache's set-up timings with the start's, which the state measured.
RunResult with_setup(RunResult r, SetupTiming setup) {
  setup.start_s = r.timing.setup.start_s;
  r.timing.setup = setup;
  r.timing.setup_s = setup.total();
  return r;
}

}  // namespace

RunResult OpenRun::finish() && { return with_setup(sim::finish(std::move(state_)), setup_); }

RunResult OpenRun::run_to_end(Recorders& recorders, const ProgressFn& progress) && {
  return with_setup(drive_to_end(std::move(state_), *view_, *segmenter_, recorders, progress), setup_);
}

}  // namespace lavender::sim
