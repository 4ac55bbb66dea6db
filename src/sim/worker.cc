#include "lavender/sim/worker.h"

#include <chrono>
#include <utility>

#include "lavender/common/stopwatch.h"
#include "lavender/config/visit.h"
#include "lavender/io/files.h"
#include "lavender/io/images.h"
#include "lavender/physics/static_scene.h"
#include "lavender/sim/plots.h"
#include "lavender/sim/report.h"

namespace lavender::sim {
namespace fs = std::filesystem;
namespace {

using Clock = std::chrono::steady_clock;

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

struct Worker::CachedField {
  std::string key;
  std::shared_ptr<const World> world;
  std::unique_ptr<const render::Scene> scene;
};

Worker::Worker(SegmenterFactory make_segmenter, std::size_t max_fields, RecorderFactory make_recorders)
    : make_segmenter_(std::move(make_segmenter)),
      make_recorders_(std::move(make_recorders)),
      max_fields_(std::max<std::size_t>(1, max_fields)) {}

// The Scenes go before the Context they upload into.
Worker::~Worker() { fields_.clear(); }

void Worker::prepare(const std::vector<const RunPlan*>& runs) {
  for (const RunPlan* r : runs) segmenter(r->params.perception, prepared_);
}

render::Context& Worker::context(SetupTiming& setup) {
  if (!context_) {
    Stopwatch t(setup.context_s);
    context_ = std::make_unique<render::Context>();
  }
  return *context_;
}

perception::Segmenter& Worker::segmenter(const perception::PerceptionParams& params, SetupTiming& setup) {
  const std::string key = config::to_json(params).dump();
  auto it = segmenters_.find(key);
  if (it == segmenters_.end()) {
    Stopwatch t(setup.segmenter_s);
    it = segmenters_.emplace(key, make_segmenter_(params)).first;
  }
  return *it->second;
}

const physics::RobotModel& Worker::robot(const fs::path& urdf, SetupTiming& setup) {
  auto it = robots_.find(urdf);
  if (it == robots_.end()) {
    Stopwatch t(setup.robot_s);
    it = robots_.emplace(urdf, physics::load_urdf(urdf)).first;
  }
  return it->second;
}

std::shared_ptr<const mesh::ModelMeshes> Worker::meshes(const field::Field& field, SetupTiming& setup) {
  std::string key;
  for (const field::Model& model : field.models) {
    for (const auto& lod : model.lods) key += lod.string() + '\n';
    key += '\n';
  }
  auto& cached = meshes_[key];
  if (!cached) {
    Stopwatch t(setup.meshes_s);
    cached = std::make_shared<const mesh::ModelMeshes>(render::load_model_meshes(field));
  }
  return cached;
}

Worker::CachedField& Worker::field(const RunPlan& plan, SetupTiming& setup) {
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
    world->field = make_field(plan.params.world, plan.seed);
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

Worker::Finished Worker::run(const RunPlan& plan, const fs::path& run_dir, const ProgressFn& progress) {
  // What prepare() built counts towards the first run.
  SetupTiming setup = std::exchange(prepared_, SetupTiming{});
  const CachedField& cached = field(plan, setup);
  perception::Segmenter& seg = segmenter(plan.params.perception, setup);
  std::unique_ptr<render::View> view;
  {
    Stopwatch t(setup.view_s);
    view = std::make_unique<render::View>(*cached.scene);
  }
  Recorders recorders = make_recorders_ ? make_recorders_(plan, run_dir) : Recorders{};
  // Recorders open their files in begin(), into the run's folder.
  if (!recorders.empty()) fs::create_directories(run_dir);
  Finished done{recorders.empty() ? simulate(cached.world, plan, *view, seg, progress)
                                  : simulate_recorded(cached.world, plan, *view, seg, recorders, progress),
                {}};
  RunResult& r = done.result;
  setup.start_s = r.timing.setup.start_s;
  r.timing.setup = setup;
  r.timing.setup_s = setup.total();

  const auto t1 = Clock::now();
  done.files = run_file_texts(r, plan.params.loop.trajectory_every_ticks);
  write_samples_and_events(run_dir, done.files);
  io::write_bgr(run_dir / "trajectory.png",
                r.coverage ? plot_coverage(cached.world->field, r) : plot_run(cached.world->field, r));
  r.timing.output_s = seconds_since(t1);
  // result.json last, now with the output time: its presence marks the run finished.
  done.files.result_json = result_json(r).dump(2) + "\n";
  io::write_file_atomic(run_dir / "result.json", done.files.result_json);
  return done;
}

}  // namespace lavender::sim
