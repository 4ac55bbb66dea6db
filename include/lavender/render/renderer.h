// The renderer: draws a Field from a camera pose into one framebuffer object
// and reads back colour, depth and labels.
//
// Built once per world: it uploads the terrain (as chunks with distance-based
// levels of detail) and every model's three meshes, then keeps only GL
// objects; the Field and the meshes stay the caller's, immutable and shared.
// Per frame it culls instances against the view frustum on the CPU, picks
// each instance's level of detail by distance, and draws each (model, level)
// with one instanced call. Lavender meshes that are closed and wound
// outwards (checked at upload) skip their back faces; weeds (single-sided
// blades and leaves) and the terrain do not. Terrain chunks draw their
// crack-hiding skirts only towards a neighbour at another stride.
//
// Threading: a Renderer owns its GL context (egl_context.h) and must be used
// from one thread at a time; give each parallel run its own Renderer.
// Rendering is deterministic: the same inputs give the same bytes.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Geometry>

#include "lavender/config/visit.h"
#include "lavender/field/field.h"
#include "lavender/mesh/mesh.h"
#include "lavender/render/camera.h"
#include "lavender/render/egl_context.h"
#include "lavender/render/frame.h"
#include "lavender/render/lighting.h"

namespace lavender::render {

// The meshes of Field::models, indexed like it: meshes[m][l] is model m at
// level l (0 = fine, 1 = medium, 2 = coarse). A null coarser level reuses
// the next finer one. The renderer adds a fourth, far level of its own.
using ModelMeshes = std::vector<std::array<std::shared_ptr<const mesh::Mesh>, 3>>;

// Loads every model's levels with mesh::load_mesh, from the paths in
// Field::models (the generator resolves them under its assets folder).
ModelMeshes load_model_meshes(const field::Field& field);

// Quality settings: the trade between cost and fidelity. Keys under `render.`.
struct RenderParams {
  // Distances are for the default 224-pixel D435 view and grow with the
  // pixels per radian of larger images. On llvmpipe every triangle drawn
  // costs about 0.13 us (set-up, binning, rasterising), nearly whatever its
  // size, so the levels change early: at 1 m a mature plant spans about
  // 100 px at 224, where the fine mesh (about 1,900 triangles) starts to
  // show; at 3 m about 35 px, which the coarse one (about 100) fills; past
  // 7 m under 15 px, for the renderer's own 15-triangle far level, and past
  // 14 m under 7 px, for a 9-triangle one (a row start sees a thousand
  // plants there: -0.9 ms of 4.2 for that frame). Side by
  // side at 224 x 224 these images and ones with 1 / 4 / 9 m look alike
  // (mid-row plants a little more faceted); the frame costs about 15 % less.
  // Terrain at 0.75 m (instead of 1.5) halves its triangles and saves 0.4 ms
  // of 3.9 at 224 x 224; the ruts in the corridor stay, a little more
  // faceted past a metre, under a pixel at 224.
  double lod_medium_m = 1.0;    // plants farther than this use the medium mesh
  double lod_coarse_m = 3.0;    // farther than this the coarse one
  double lod_far_m = 7.0;       // farther than this the far level
  double lod_distant_m = 14.0;  // and farther than this the distant one
  double terrain_lod_m = 0.75;  // terrain chunks halve their resolution at 1, 2, 4, 8 times this distance
  int shadow_map_px = 512;      // side of the square shadow map: 2 cm texels over 10 m
  double shadow_extent_m = 10.0;// side of the ground square ahead of the camera that receives shadows
  double far_m = 300.0;         // far clipping plane (sky beyond)

  template <class V>
  void visit(V& v) {
    v("lod_medium_m", lod_medium_m, config::positive());
    v("lod_coarse_m", lod_coarse_m, config::positive());
    v("lod_far_m", lod_far_m, config::positive());
    v("lod_distant_m", lod_distant_m, config::positive());
    v("terrain_lod_m", terrain_lod_m, config::positive());
    v("shadow_map_px", shadow_map_px, config::int_in_range(64, 8192));
    v("shadow_extent_m", shadow_extent_m, config::positive());
    v("far_m", far_m, config::positive());
  }
};

// What a render call produces. kAll: colour, depth and labels. kDepthLabels:
// depth and labels only, for callers that never look at colour (the oracle
// segmenter): no shadow map, no lighting, no sky shading, no colour
// readback; RgbdFrame::rgb comes back empty. Depth and labels are the same
// bytes as kAll's for the same pose (same culling, levels of detail and
// invariant vertex positions).
enum class RenderOutputs { kAll, kDepthLabels };

class Renderer {
 public:
  // Creates its EGL context (DeviceChoice from LAVENDER_EGL_DEVICE by
  // default) and uploads the scene. Throws InputError when `meshes` does not
  // match field.models, std::runtime_error on GL failures.
  Renderer(const field::Field& field, const ModelMeshes& meshes, const RenderParams& params = {},
           DeviceChoice device = device_choice_from_env());
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Renders the view from `world_from_camera` (camera.h's frame). The frame
  // seed drives the sensor noise only; with no noise configured it changes
  // nothing. `outputs` picks the buffers (RenderOutputs above).
  RgbdFrame render(const Eigen::Isometry3d& world_from_camera, const CameraParams& camera,
                   const Lighting& lighting, std::uint64_t frame_seed,
                   RenderOutputs outputs = RenderOutputs::kAll);

  // Convenience: the camera pose from the robot base's pose and the mount.
  RgbdFrame render_from_base(const Eigen::Isometry3d& world_from_base, const CameraParams& camera,
                             const Lighting& lighting, std::uint64_t frame_seed,
                             RenderOutputs outputs = RenderOutputs::kAll) {
    return render(world_from_camera(world_from_base, camera.mount), camera, lighting, frame_seed, outputs);
  }

  const RenderStats& last_stats() const { return stats_; }
  const ContextInfo& context_info() const;

 private:
  struct Gl;
  std::unique_ptr<EglContext> context_;
  std::unique_ptr<Gl> gl_;
  RenderStats stats_;
};

}  // namespace lavender::render
