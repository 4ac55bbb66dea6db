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

// A program that draws the scene, and its uniforms' locations (-1: it has
// no such uniform).
struct SceneProgram {
  GLuint id = 0;
  GLint view_proj = -1, label = -1, base = -1, cutoff = -1;  // base: the texture's sampler
  // the lit programs'
  GLint light_view_proj = -1, sun_dir = -1, sun_colour = -1, fill_colour = -1, bounce_colour = -1,
        haze_colour = -1, camera = -1, exposure = -1, use_shadow = -1, shadow_bias = -1, shadow = -1;
};
// A pass's programs, one per PartStyle. They place vertices alike
// (shaders::kScenePlace, invariant), so every style of every pass gives the
// same depth. Passes that do not look at a texture draw kTextured parts
// with their kColours program.
using PassPrograms = std::array<SceneProgram, kPartStyles>;

// The lit frame's, the depth-and-labels pass's and the shadow map's
// programs; sky draws the background. Made and deleted by Context
// (context.cc). Base-colour textures go on unit 1, the shadow map on 0.
struct Programs {
  PassPrograms lit, labels, shadow;
  GLuint sky = 0;
  GLuint empty_vao = 0;  // the sky's full-screen triangle needs no vertices
  GLint k_forward = -1, k_right = -1, k_up = -1, k_zenith = -1, k_horizon = -1, k_sun_dir = -1, k_sun_glow = -1,
        k_exposure = -1;

  Programs();
  ~Programs();
  Programs(const Programs&) = delete;
  Programs& operator=(const Programs&) = delete;
};

// A Scene's tables (geometry emptied once uploaded) and buffers (scene.cc).
struct SceneGpu {
  SceneTables tables;                  // textures released once uploaded
  std::vector<GLuint> textures;        // like tables.textures: sRGB, mipmapped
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
