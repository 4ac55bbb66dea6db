// What each of the renderer's three lifetimes holds on the GPU: the
// Context's programs and uniform locations, the Scene's tables and uploaded
// buffers, the View's framebuffer, shadow map and per-frame scratch. Each
// is made and deleted with its Context current (the owning class sees to it).
// Private to src/render/.
// Threading: as the Context's.
#pragma once

#include "gl.h"

#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "culling.h"
#include "scene_tables.h"

namespace lavender::render {

// The three scene programs place vertices alike (shaders::kScenePlace); sky
// draws the background. Made and deleted by Context (context.cc).
struct Programs {
  GLuint scene = 0, labels_only = 0, shadow = 0, sky = 0;
  GLuint empty_vao = 0;  // the sky's full-screen triangle needs no vertices
  // scene
  GLint u_view_proj = -1, u_light_view_proj = -1, u_label = -1, u_sun_dir = -1, u_sun_colour = -1,
        u_fill_colour = -1, u_bounce_colour = -1, u_haze_colour = -1, u_camera = -1, u_exposure = -1,
        u_use_shadow = -1, u_shadow_bias = -1, u_shadow = -1;
  // shadow, labels_only
  GLint s_view_proj = -1, l_view_proj = -1, l_label = -1;
  // sky
  GLint k_forward = -1, k_right = -1, k_up = -1, k_zenith = -1, k_horizon = -1, k_sun_dir = -1, k_sun_glow = -1,
        k_exposure = -1;

  Programs();
  ~Programs();
  Programs(const Programs&) = delete;
  Programs& operator=(const Programs&) = delete;
};

// A Scene's tables (geometry emptied once uploaded) and buffers (scene.cc).
struct SceneGpu {
  SceneTables tables;
  std::vector<IndexedBuffers> meshes;  // like tables.meshes, instanced
  IndexedBuffers baked;                // tables.baked; none without instances
  IndexedBuffers terrain;

  explicit SceneGpu(SceneTables uploaded);
  ~SceneGpu();
  SceneGpu(const SceneGpu&) = delete;
  SceneGpu& operator=(const SceneGpu&) = delete;
};

// A View's framebuffer, shadow map and scratch (view.cc).
struct ViewGpu {
  GLuint instance_vbo = 0;  // the frame's instance attributes
  // The camera's framebuffer: colour, labels and float depth.
  GLuint fbo = 0, colour_rb = 0, label_rb = 0, depth_rb = 0;
  int width = 0, height = 0;
  // The sun's shadow map, and what it was last drawn for: it is a pure
  // function of its cell and the sun, so it is redrawn only when either
  // changes, about once a metre of travel.
  GLuint shadow_fbo = 0, shadow_tex = 0;
  bool shadow_valid = false;
  Eigen::Vector2d shadow_cell{0, 0};
  Eigen::Vector3d shadow_sun{0, 0, 0};
  // Scratch, kept to avoid allocations per frame.
  std::vector<InstanceData> frame_instances;
  Buckets buckets;
  std::vector<int> chunk_levels;
  TerrainDraw terrain;
  std::vector<std::uint8_t> rgba, labels;
  std::vector<float> depth;

  ViewGpu();
  ~ViewGpu();
  ViewGpu(const ViewGpu&) = delete;
  ViewGpu& operator=(const ViewGpu&) = delete;

  // (Re)allocates the framebuffer and the readback buffers for w x h.
  void ensure_framebuffer(int w, int h);
  // Allocates the px x px shadow map once.
  void ensure_shadow_map(int px);
};

}  // namespace lavender::render
