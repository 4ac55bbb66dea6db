// One camera's view of a Scene, made per run: its framebuffer (colour,
// labels, 32-bit depth; sized from the camera at the first frame, and again
// whenever the camera's size changes), its instance buffer, the sun's
// shadow map with what it was last drawn for, and the scratch of the
// per-frame culling. A fresh View starts with nothing of another run's; a
// frame is a function of (scene, pose, camera, lighting, frame seed,
// outputs) and the same bytes whether the View is fresh or has drawn other
// frames, and whatever else the Context drew before.
//
// Per frame it culls instances and terrain chunks against the view frustum
// on the CPU, picks each one's level of detail by distance, and draws each
// (model, level) near the camera with one instanced call per part (one for a
// mesh without textures) and the baked coarse, far and distant levels as
// merged index ranges. A part's colour is its vertex colours, lit per
// vertex, times its base-colour texture where it has one; an alpha-tested
// part (mesh::Material::alpha_test) is not drawn where its texels are
// transparent, in colour, labels, depth and the shadow map alike. Labels
// are the model's kind, never the texture's. The far and distant levels are
// lathes in the vertex colours times the texture's mean colour. Lavender
// meshes that are closed and wound outwards, with no alpha-tested part,
// skip their back faces; weeds (single-sided blades and leaves) and the
// terrain do not. Terrain chunks
// draw their crack-hiding skirts only towards a neighbour at another stride.
//
// Threading: as its Scene's Context (context.h): one thread at a time. The
// Scene must outlive the View.
#pragma once

#include <cstdint>
#include <memory>

#include <Eigen/Geometry>

#include "lavender/render/camera.h"
#include "lavender/render/frame.h"
#include "lavender/render/lighting.h"
#include "lavender/render/scene.h"

namespace lavender::render {

// What a render call produces. kAll: colour, depth and labels. kDepthLabels:
// depth and labels only, for callers that never look at colour (the oracle
// segmenter): no shadow map, no lighting, no sky shading, no colour
// readback; RgbdFrame::rgb comes back empty. Depth and labels are the same
// bytes as kAll's for the same pose (same culling, levels of detail and
// invariant vertex positions).
enum class RenderOutputs { kAll, kDepthLabels };

struct ViewGpu;  // the framebuffer, shadow map and scratch (src/render/gl_objects.h)

class View {
 public:
  explicit View(const Scene& scene);
  ~View();
  View(const View&) = delete;
  View& operator=(const View&) = delete;

  // Renders the scene from `world_from_camera` (camera.h's frame). The frame
  // seed drives the sensor noise only; with no noise configured it changes
  // nothing. `outputs` picks the buffers (RenderOutputs above). Throws
  // std::runtime_error on GL failures.
  RgbdFrame render(const Eigen::Isometry3d& world_from_camera, const CameraParams& camera, const Lighting& lighting,
                   std::uint64_t frame_seed, RenderOutputs outputs = RenderOutputs::kAll);

  // The camera pose from the robot base's pose and the camera's mount.
  RgbdFrame render_from_base(const Eigen::Isometry3d& world_from_base, const CameraParams& camera,
                             const Lighting& lighting, std::uint64_t frame_seed,
                             RenderOutputs outputs = RenderOutputs::kAll) {
    return render(world_from_camera(world_from_base, camera.mount), camera, lighting, frame_seed, outputs);
  }

  // What the last render call drew.
  const RenderStats& last_stats() const { return stats_; }
  const Scene& scene() const { return scene_; }

 private:
  const Scene& scene_;
  std::unique_ptr<ViewGpu> gpu_;
  RenderStats stats_;
};

}  // namespace lavender::render
