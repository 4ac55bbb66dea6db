// Milliseconds per frame of the camera (render + readback of colour, depth
// and labels) in the middle of the largest shipped world, driving down the
// middle corridor. Counters are the last frame's, shadow_tris the mean.
// Target on a 2-core CPU with llvmpipe: <= 3 ms at 224 x 224; depth_labels:1
// is the depth-and-labels frame (RenderOutputs::kDepthLabels) that the oracle
// segmenter's closed loop uses. BM_RenderFrameDepthModel is the 224 x 224
// frame with camera.depth_model ideal (d435:0) and d435 (d435:1) over the
// same frames, with or without colour (target: d435 at most 0.5 ms more),
// BM_DepthModelExtraCost the difference frame by frame (interleaved).
// BM_ReadbackDecode times the readback's CPU conversions alone (no GL),
// BM_D435Model the D435 depth model alone on a frame's depth: steadier than
// a frame on a shared machine.
// BM_RenderFrameDepthModel, BM_DepthModelExtraCost and BM_D435Model take
// --benchmark_repetitions (9 for the figures in docs/sensors.md).
// BM_RenderFrameMaterial is the 224 x 224 frame with shadows over the same
// triangles: the shipped meshes (material:0), the same with planar uvs and a
// 256 x 256 texture (material:1), and with that texture's holes cut out
// (material:2; target: textured at most 1.3 x untextured), run with
// --benchmark_filter=Material --benchmark_repetitions=9
// --benchmark_report_aggregates_only=true.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

#include "../src/render/projection.h"
#include "../src/render/readback.h"
#include "lavender/field/generator.h"
#include "lavender/render/depth_model.h"
#include "lavender/render/field_view.h"
#include "lavender/render/renderer.h"

namespace {

using namespace lavender;

struct World {
  field::Field field;
  mesh::ModelMeshes meshes;
  std::unique_ptr<render::Context> context;
  std::unique_ptr<render::FieldView> field_view;
  render::View* view = nullptr;
  const field::Corridor* corridor = nullptr;
};

World& world() {
  static World w = [] {
    World w;
    const std::filesystem::path root = LAVENDER_SOURCE_DIR;
    const field::WorldSpec spec = field::load_world(root / "worlds/tuscania_a.yaml");
    w.field = field::generate_field(spec, 1, root / "assets");
    w.meshes = lavender::field::load_model_meshes(w.field.models);
    w.context = std::make_unique<render::Context>();
    w.field_view = std::make_unique<render::FieldView>(*w.context, w.field, w.meshes);
    w.view = &w.field_view->view();
    w.corridor = &w.field.corridors[w.field.corridors.size() / 2];
    return w;
  }();
  return w;
}

// The robot half way along the middle corridor, facing along it, driving at
// 0.5 m/s with a 15 Hz camera: frames 3.3 cm apart (the shadow map is redrawn
// about once a metre, as in a run), over 4 m and back to the start.
Eigen::Isometry3d pose_at(const World& w, long frame) {
  const double s = w.corridor->centerline.length() / 2 - 2.0 + (frame % 120) * (0.5 / 15);
  const Eigen::Vector2d p = w.corridor->centerline.point_at(s), t = w.corridor->centerline.tangent_at(s);
  return render::base_pose_on_terrain(w.field.terrain, {p.x(), p.y(), std::atan2(t.y(), t.x())});
}

// Frames of `view` along pose_at's poses, one a loop iteration, with the counters.
void render_frames(benchmark::State& state, render::View& view, const render::CameraParams& camera,
                   const render::Lighting& lighting, render::RenderOutputs outputs) {
  World& w = world();
  // The poses first, so the loop times the camera alone.
  std::vector<Eigen::Isometry3d> poses;
  for (long i = 0; i < 120; ++i) poses.push_back(pose_at(w, i));
  std::uint64_t frame = 0;
  std::int64_t shadow_triangles = 0;
  for (auto _ : state) {
    render::RgbdFrame f = view.render_from_base(poses[frame % poses.size()], camera, lighting, frame, outputs);
    benchmark::DoNotOptimize(f.depth_m.data);
    shadow_triangles += view.last_stats().shadow_triangles;
    ++frame;
  }
  const render::RenderStats& s = view.last_stats();
  state.counters["triangles"] = static_cast<double>(s.triangles);
  state.counters["shadow_tris"] = static_cast<double>(shadow_triangles) / static_cast<double>(frame);  // per frame
  state.counters["terrain_tris"] = static_cast<double>(s.terrain_triangles);
  state.counters["instances"] = s.instances_drawn;
}

void BM_RenderFrame(benchmark::State& state) {
  render::CameraParams camera;
  camera.width = static_cast<int>(state.range(0));
  camera.height = static_cast<int>(state.range(1));
  render::LightingParams lighting_params;
  lighting_params.shadows = state.range(2) != 0;
  // depth_labels: 1 asks for depth and labels only (the oracle segmenter's frame).
  const render::RenderOutputs outputs =
      state.range(3) != 0 ? render::RenderOutputs::kDepthLabels : render::RenderOutputs::kAll;
  render_frames(state, *world().view, camera, lighting_params.at(0), outputs);
}

BENCHMARK(BM_RenderFrame)
    ->ArgNames({"w", "h", "shadows", "depth_labels"})
    ->Args({224, 224, 1, 0})
    ->Args({224, 224, 0, 0})
    ->Args({224, 224, 1, 1})
    ->Args({640, 480, 1, 0})
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()  // llvmpipe draws on its own threads too
    ->UseRealTime()
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

// The default 224 x 224 frame with shadows, with depth_model ideal or d435,
// with colour or (depth_labels:1) without: twice the 120 poses each, so that
// ideal and d435 differ by the model alone.
void BM_RenderFrameDepthModel(benchmark::State& state) {
  render::CameraParams camera;
  if (state.range(0) != 0) camera.depth_model = "d435";
  const render::RenderOutputs outputs =
      state.range(1) != 0 ? render::RenderOutputs::kDepthLabels : render::RenderOutputs::kAll;
  render_frames(state, *world().view, camera, render::LightingParams{}.at(0), outputs);
}

BENCHMARK(BM_RenderFrameDepthModel)
    ->ArgNames({"d435", "depth_labels"})
    ->Args({0, 0})
    ->Args({1, 0})
    ->Args({0, 1})
    ->Args({1, 1})
    ->Iterations(240)
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime()
    ->ReportAggregatesOnly(true);

// The world's meshes with planar uvs (1 m of the model's x and z across the
// texture) and a generated 256 x 256 leafy texture, pale so that the vertex
// colours still show; with `cut_out` a quarter of its texels are
// transparent (round holes) and alpha-tested.
mesh::ModelMeshes textured_meshes(const mesh::ModelMeshes& meshes, bool cut_out) {
  auto texture = std::make_shared<mesh::Texture>();
  texture->width = texture->height = 256;
  texture->source = "generated";
  for (int y = 0; y < 256; ++y) {
    for (int x = 0; x < 256; ++x) {
      const double wave = 0.5 + 0.25 * std::sin(x * 0.21) + 0.25 * std::sin(y * 0.17 + x * 0.05);
      const auto g = static_cast<std::uint8_t>(200 + 55 * wave);
      const double hx = (x % 32) - 15.5, hy = (y % 32) - 15.5;
      const bool hole = cut_out && hx * hx + hy * hy < 0.25 * 32 * 32 / M_PI;
      const std::uint8_t alpha = hole ? 0 : 255;
      texture->rgba.insert(texture->rgba.end(), {std::uint8_t(g - 30), g, std::uint8_t(g - 40), alpha});
    }
  }
  texture->has_transparency = cut_out;
  mesh::Material material;
  material.name = "leaf";
  material.base_colour = texture;
  material.alpha_test = cut_out;
  mesh::ModelMeshes out = meshes;
  for (mesh::ModelLevels& levels : out) {
    for (auto& level : levels) {
      if (!level) continue;
      auto m = std::make_shared<mesh::Mesh>(*level);
      for (const Eigen::Vector3f& p : m->positions) m->uvs.emplace_back(p.x() + p.y(), 1.0f - p.z());
      m->materials = {material};
      m->parts = {{0, static_cast<std::uint32_t>(m->indices.size()), 0}};
      level = m;
    }
  }
  return out;
}

// The world's field drawn with material 0 (its meshes), 1 (textured) or 2 (cut out).
render::View& material_view(int material) {
  World& w = world();
  if (material == 0) return *w.view;
  static std::array<std::unique_ptr<render::FieldView>, 2> views;
  static std::array<mesh::ModelMeshes, 2> meshes;
  const auto i = std::size_t(material - 1);
  if (!views[i]) {
    meshes[i] = textured_meshes(w.meshes, material == 2);
    views[i] = std::make_unique<render::FieldView>(*w.context, w.field, meshes[i]);
  }
  return views[i]->view();
}

void BM_RenderFrameMaterial(benchmark::State& state) {
  render_frames(state, material_view(static_cast<int>(state.range(0))), render::CameraParams{},
                render::LightingParams{}.at(0), render::RenderOutputs::kAll);
}

BENCHMARK(BM_RenderFrameMaterial)
    ->ArgNames({"material"})
    ->Arg(0)
    ->Arg(1)
    ->Arg(2)
    ->Iterations(240)
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime()
    ->ReportAggregatesOnly(true);

// What d435 adds to a frame, steadier on a shared machine than two runs:
// each iteration draws one pose with both models, each first in turn (the
// shadow map is then the same for both), and times each frame on this
// thread. Counters: the medians of the frames' times and of the per-pose
// differences, ms.
void BM_DepthModelExtraCost(benchmark::State& state) {
  World& w = world();
  render::CameraParams ideal, d435;
  d435.depth_model = "d435";
  const render::Lighting lighting = render::LightingParams{}.at(0);
  const render::RenderOutputs outputs =
      state.range(0) != 0 ? render::RenderOutputs::kDepthLabels : render::RenderOutputs::kAll;
  std::vector<Eigen::Isometry3d> poses;
  for (long i = 0; i < 120; ++i) poses.push_back(pose_at(w, i));
  std::vector<double> ideal_ms, d435_ms, extra_ms;
  const auto time_ms = [&](const render::CameraParams& camera, std::uint64_t frame) {
    const auto start = std::chrono::steady_clock::now();
    render::RgbdFrame f = w.view->render_from_base(poses[frame % poses.size()], camera, lighting, frame, outputs);
    benchmark::DoNotOptimize(f.depth_m.data);
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  };
  std::uint64_t frame = 0;
  for (auto _ : state) {
    double a = 0, b = 0;
    if (frame % 2 == 0) {
      a = time_ms(ideal, frame);
      b = time_ms(d435, frame);
    } else {
      b = time_ms(d435, frame);
      a = time_ms(ideal, frame);
    }
    ideal_ms.push_back(a);
    d435_ms.push_back(b);
    extra_ms.push_back(b - a);
    ++frame;
  }
  const auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  state.counters["ideal_ms"] = median(ideal_ms);
  state.counters["d435_ms"] = median(d435_ms);
  state.counters["extra_ms"] = median(extra_ms);
}

BENCHMARK(BM_DepthModelExtraCost)
    ->ArgNames({"depth_labels"})
    ->Arg(0)
    ->Arg(1)
    ->Iterations(240)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->ReportAggregatesOnly(true);

// The readback's conversions of a w x h frame, rows flipped as the readback
// flips them: depth decoded, and with rgb:1 the colour's alpha dropped.
void BM_ReadbackDecode(benchmark::State& state) {
  const int w = static_cast<int>(state.range(0)), h = static_cast<int>(state.range(1));
  const bool rgb = state.range(2) != 0;
  const render::CameraParams camera;
  const render::DepthDecode decode{render::near_plane_m(camera), render::RenderParams{}.far_m, camera.depth_min_m,
                                   camera.depth_max_m};
  // Window depths over the whole range, the far plane (sky) among them.
  std::vector<float> window(std::size_t(w) * h);
  for (std::size_t i = 0; i < window.size(); ++i) window[i] = i % 7 == 0 ? 1.0f : 0.99f + 0.01f * float(i % 997) / 997;
  std::vector<std::uint8_t> rgba(window.size() * 4, 128);
  std::vector<float> metres(window.size());
  std::vector<std::uint8_t> colour(window.size() * 3);
  for (auto _ : state) {
    for (int r = 0; r < h; ++r) {
      const std::size_t src = std::size_t(h - 1 - r) * w, dst = std::size_t(r) * w;
      render::decode_depth_row(window.data() + src, w, decode, metres.data() + dst);
      if (rgb) render::rgba_row_to_rgb(rgba.data() + 4 * src, w, colour.data() + 3 * dst);
    }
    benchmark::DoNotOptimize(metres.data());
    benchmark::DoNotOptimize(colour.data());
  }
}

BENCHMARK(BM_ReadbackDecode)
    ->ArgNames({"w", "h", "rgb"})
    ->Args({224, 224, 1})
    ->Args({224, 224, 0})
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

// The D435 model on the depth of a frame of the world (the first pose's,
// w x h), copied afresh each time (the copy is timed too: about 10 us at
// 224 x 224), under the default sun: every step runs, glare included.
void BM_D435Model(benchmark::State& state) {
  World& w = world();
  render::CameraParams camera;
  camera.width = static_cast<int>(state.range(0));
  camera.height = static_cast<int>(state.range(1));
  const render::Lighting lighting = render::LightingParams{}.at(0);
  const Eigen::Isometry3d camera_pose = render::world_from_camera(pose_at(w, 0), camera.mount);
  const cv::Mat rendered = w.view->render(camera_pose, camera, lighting, 0).depth_m;
  camera.depth_model = "d435";
  const render::DepthLight light = render::depth_light(lighting, camera_pose.linear());
  cv::Mat depth;
  std::uint64_t frame = 0;
  for (auto _ : state) {
    rendered.copyTo(depth);
    render::apply_d435(depth, camera, light, frame++);
    benchmark::DoNotOptimize(depth.data);
  }
}

BENCHMARK(BM_D435Model)
    ->ArgNames({"w", "h"})
    ->Args({224, 224})
    ->Args({640, 480})
    ->Unit(benchmark::kMicrosecond)
    ->ReportAggregatesOnly(true);

}  // namespace
