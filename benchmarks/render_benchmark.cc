// Milliseconds per frame of the camera (render + readback of colour, depth
// and labels) in the middle of the largest shipped world, looking down the
// middle corridor. Target on a 2-core CPU with llvmpipe: <= 3 ms at 224 x 224.
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>

#include "lavender/field/generator.h"
#include "lavender/render/renderer.h"

namespace {

using namespace lavender;

struct World {
  field::Field field;
  render::ModelMeshes meshes;
  std::unique_ptr<render::Renderer> renderer;
  Eigen::Isometry3d base;
};

World& world() {
  static World w = [] {
    World w;
    const std::filesystem::path root = LAVENDER_SOURCE_DIR;
    const field::WorldSpec spec = field::load_world(root / "worlds/tuscania_a.yaml");
    w.field = field::generate_field(spec, 1, root / "assets");
    w.meshes = render::load_model_meshes(w.field);
    w.renderer = std::make_unique<render::Renderer>(w.field, w.meshes);
    // Half way along the middle corridor, facing along it.
    const field::Corridor& c = w.field.corridors[w.field.corridors.size() / 2];
    const double s = c.centerline.length() / 2;
    const Eigen::Vector2d p = c.centerline.point_at(s), t = c.centerline.tangent_at(s);
    w.base = render::base_pose_on_terrain(w.field.terrain, {p.x(), p.y(), std::atan2(t.y(), t.x())});
    return w;
  }();
  return w;
}

void BM_RenderFrame(benchmark::State& state) {
  World& w = world();
  render::CameraParams camera;
  camera.width = static_cast<int>(state.range(0));
  camera.height = static_cast<int>(state.range(1));
  render::LightingParams lighting_params;
  lighting_params.shadows = state.range(2) != 0;
  const render::Lighting lighting = lighting_params.at(0);
  std::uint64_t seed = 0;
  for (auto _ : state) {
    render::RgbdFrame frame = w.renderer->render_from_base(w.base, camera, lighting, seed++);
    benchmark::DoNotOptimize(frame.depth_m.data);
  }
  const render::RenderStats& s = w.renderer->last_stats();
  state.counters["triangles"] = static_cast<double>(s.triangles);
  state.counters["shadow_tris"] = static_cast<double>(s.shadow_triangles);
  state.counters["terrain_tris"] = static_cast<double>(s.terrain_triangles);
  state.counters["instances"] = s.instances_drawn;
}

BENCHMARK(BM_RenderFrame)
    ->ArgNames({"w", "h", "shadows"})
    ->Args({224, 224, 1})
    ->Args({224, 224, 0})
    ->Args({640, 480, 1})
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()  // llvmpipe draws on its own threads too
    ->UseRealTime()
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

}  // namespace
