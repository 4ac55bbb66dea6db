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

#include "lavender/field/field.h"
#include "lavender/mesh/model_meshes.h"
#include "lavender/render/camera.h"
#include "lavender/render/egl_context.h"
#include "lavender/render/frame.h"
#include "lavender/render/lighting.h"
#include "lavender/render/params.h"

namespace lavender::render {

// Loads the meshes of every model of the field (mesh::load_model_levels on
// Field::models' paths, which the generator resolves under its assets folder).
mesh::ModelMeshes load_model_meshes(const field::Field& field);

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
  // match field.models or `params` breaks its rules (params.h),
  // std::runtime_error on GL failures.
  Renderer(const field::Field& field, const mesh::ModelMeshes& meshes, const RenderParams& params = {},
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
