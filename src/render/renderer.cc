// View::render: the frame's passes (shadow map, plants, terrain, sky) and
// the readback of colour, labels and depth. What each pass draws is chosen
// on the CPU (culling.h); lighting terms and the shadow map's placement come
// from light_terms.h, the matrices from projection.h.
// Threading: as view.h says (one thread at a time per Context).
#include "gl_objects.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

#include "lavender/perception/labels.h"
#include "lavender/render/depth_model.h"
#include "lavender/render/noise.h"
#include "lavender/render/view.h"
#include "light_terms.h"
#include "projection.h"
#include "readback.h"

namespace lavender::render {

namespace {

using perception::Label;

// Index counts go to GL as they are.
static_assert(std::is_same_v<GLsizei, int>);

constexpr double kDegToRad = M_PI / 180.0;

// Binds the pass's program, label, texture (where the program samples it)
// and cutoff for each part as it comes, changing only what changed.
class PartBinder {
 public:
  PartBinder(const SceneGpu& s, const PassPrograms& programs) : s_(s), programs_(programs) {}
  void bind(const Look& look, std::uint32_t label) {
    const SceneProgram& p = programs_[std::size_t(look.style)];
    if (&p != bound_) {
      glUseProgram(p.id);
      bound_ = &p;
    }
    if (p.label >= 0) glUniform1ui(p.label, label);
    if (p.base >= 0 && look.texture != texture_) {
      glActiveTexture(GL_TEXTURE1);
      glBindTexture(GL_TEXTURE_2D, s_.textures[std::size_t(look.texture)]);
      texture_ = look.texture;
    }
    if (p.cutoff >= 0) glUniform1f(p.cutoff, look.cutoff);
  }

 private:
  const SceneGpu& s_;
  const PassPrograms& programs_;
  const SceneProgram* bound_ = nullptr;
  int texture_ = -1;  // on unit 1; none bound yet by this pass
};

std::int64_t draw_ranges(GLuint vao, const std::vector<int>& counts, const std::vector<const void*>& offsets) {
  glBindVertexArray(vao);
  glMultiDrawElements(GL_TRIANGLES, counts.data(), GL_UNSIGNED_INT, offsets.data(),
                      static_cast<GLsizei>(counts.size()));
  std::int64_t indices = 0;
  for (int c : counts) indices += c;
  return indices / 3;
}

// Draws each part with the pass's program for its style; with `cull` it
// culls the back faces of the meshes that allow it, and with `pipelined` it
// flushes between the instances and the batches (see View::render). Returns
// the triangles drawn.
std::int64_t draw_list(const SceneGpu& s, GLuint instance_vbo, const DrawList& list, const PassPrograms& programs,
                       bool cull, bool pipelined, int& draw_calls) {
  std::int64_t triangles = 0;
  PartBinder binder(s, programs);
  auto set_cull = [&](bool closed) {
    if (cull && closed) glEnable(GL_CULL_FACE); else glDisable(GL_CULL_FACE);
  };
  for (const InstancedDraw& d : list.instanced) {
    set_cull(d.cull);
    const MeshTable& mesh = s.tables.meshes[std::size_t(d.mesh)];
    glBindVertexArray(s.meshes[std::size_t(d.mesh)].vao);
    point_instances(instance_vbo, d.first);
    for (const PartTable& part : mesh.parts) {
      binder.bind(part.look, d.label);
      glDrawElementsInstanced(GL_TRIANGLES, part.count, GL_UNSIGNED_INT, reinterpret_cast<const void*>(part.offset),
                              d.count);
      ++draw_calls;
    }
    triangles += mesh.triangles * d.count;
  }
  if (pipelined) glFlush();
  identity_placement();
  for (const BatchDraw& d : list.baked) {
    if (d.counts.empty()) continue;
    const Batch& b = s.tables.baked.batches[std::size_t(d.batch)];
    set_cull(b.cull);
    binder.bind(b.look, b.label);
    triangles += draw_ranges(s.baked.vao, d.counts, d.offsets);
    ++draw_calls;
  }
  return triangles;
}

// Every program of a pass takes the view-projection matrix.
void set_view_proj(const PassPrograms& programs, const Eigen::Matrix4f& view_proj) {
  for (const SceneProgram& p : programs) {
    glUseProgram(p.id);
    glUniformMatrix4fv(p.view_proj, 1, GL_FALSE, view_proj.data());
  }
}

// The sun's depth into the shadow map, every caster at the coarse level.
std::int64_t draw_shadow_pass(const Programs& p, const SceneGpu& s, const ViewGpu& g, int px,
                              const Eigen::Matrix4f& light_view_proj, const DrawList& casters, int& draw_calls) {
  glBindFramebuffer(GL_FRAMEBUFFER, g.shadow_fbo);
  glViewport(0, 0, px, px);
  glClear(GL_DEPTH_BUFFER_BIT);
  glDepthFunc(GL_LESS);
  glEnable(GL_POLYGON_OFFSET_FILL);
  glPolygonOffset(1.5f, 2.0f);
  set_view_proj(p.shadow, light_view_proj);
  const std::int64_t triangles =
      draw_list(s, g.instance_vbo, casters, p.shadow, /*cull=*/false, /*pipelined=*/false, draw_calls);
  glDisable(GL_POLYGON_OFFSET_FILL);
  return triangles;
}

// The terrain's visible ranges, labelled soil, in vertex colours.
void draw_terrain(const SceneGpu& s, const TerrainDraw& terrain, const PassPrograms& programs) {
  const SceneProgram& p = programs[std::size_t(PartStyle::kColours)];
  glUseProgram(p.id);
  glUniform1ui(p.label, static_cast<GLuint>(Label::kSoil));
  identity_placement();
  draw_ranges(s.terrain.vao, terrain.counts, terrain.offsets);
}

// The lit programs' uniforms for a frame, and the shadow map on unit 0.
void set_lit_uniforms(const PassPrograms& programs, const Eigen::Matrix4f& view_proj,
                      const Eigen::Matrix4f& light_view_proj, const LightTerms& light, const Eigen::Vector3d& eye,
                      const CameraParams& camera, bool shadows, double shadow_bias, GLuint shadow_tex) {
  for (const SceneProgram& p : programs) {
    glUseProgram(p.id);
    glUniformMatrix4fv(p.view_proj, 1, GL_FALSE, view_proj.data());
    glUniformMatrix4fv(p.light_view_proj, 1, GL_FALSE, light_view_proj.data());
    glUniform3f(p.sun_dir, float(light.sun.x()), float(light.sun.y()), float(light.sun.z()));
    glUniform3fv(p.sun_colour, 1, light.sun_colour.data());
    glUniform3fv(p.fill_colour, 1, light.fill.data());
    glUniform3fv(p.bounce_colour, 1, light.bounce.data());
    glUniform3fv(p.haze_colour, 1, light.horizon.data());
    glUniform3f(p.camera, float(eye.x()), float(eye.y()), float(eye.z()));
    glUniform1f(p.exposure, float(camera.exposure));
    glUniform1i(p.use_shadow, shadows ? 1 : 0);
    glUniform1f(p.shadow_bias, float(shadow_bias));
    glUniform1i(p.shadow, 0);
  }
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, shadow_tex);
}

// Sky where nothing was drawn: on the far plane, depth test only, its
// colour and label on every such pixel (a frame with colour clears only
// depth). Its label is the depth-and-labels pass's clear value, so that
// pass skips it.
void draw_sky(const Programs& p, const Eigen::Matrix3d& axes, const CameraParams& camera, const LightTerms& light) {
  glDepthFunc(GL_LEQUAL);
  glDepthMask(GL_FALSE);
  glUseProgram(p.sky);
  const double tx = std::tan(camera.hfov_deg * kDegToRad / 2), ty = std::tan(camera.vfov_deg * kDegToRad / 2);
  const Eigen::Vector3f fwd = axes.col(0).cast<float>(), right = (-axes.col(1) * tx).cast<float>(),
                        up = (axes.col(2) * ty).cast<float>();
  glUniform3fv(p.k_forward, 1, fwd.data());
  glUniform3fv(p.k_right, 1, right.data());
  glUniform3fv(p.k_up, 1, up.data());
  glUniform3fv(p.k_zenith, 1, light.zenith.data());
  glUniform3fv(p.k_horizon, 1, light.horizon.data());
  glUniform3f(p.k_sun_dir, float(light.sun.x()), float(light.sun.y()), float(light.sun.z()));
  glUniform3fv(p.k_sun_glow, 1, light.glow.data());
  glUniform1f(p.k_exposure, float(camera.exposure));
  glBindVertexArray(p.empty_vao);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glDepthMask(GL_TRUE);
}

// The ideal model cuts depth to the camera's range as it decodes it. The
// D435 model takes every drawn surface (one nearer than the range still
// casts its occlusion band) and cuts after its error.
DepthDecode depth_decode(const CameraParams& camera, double near, double far) {
  if (uses_d435(camera)) return {near, far, 0.0, std::numeric_limits<double>::infinity()};
  return {near, far, camera.depth_min_m, camera.depth_max_m};
}

// The framebuffer's buffers as a frame: rows top-down, RGB, depth in metres
// (within the camera's range, for the ideal model).
RgbdFrame read_back(ViewGpu& g, const CameraParams& camera, double near, double far, bool colour) {
  const int w = camera.width, h = camera.height;
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  if (colour) {
    glReadBuffer(GL_COLOR_ATTACHMENT0);
    glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, g.rgba.data());
  }
  glReadBuffer(GL_COLOR_ATTACHMENT1);
  glReadPixels(0, 0, w, h, GL_RED_INTEGER, GL_UNSIGNED_BYTE, g.labels.data());
  glReadPixels(0, 0, w, h, GL_DEPTH_COMPONENT, GL_FLOAT, g.depth.data());
  check_gl("render");

  RgbdFrame frame;
  if (colour) frame.rgb.create(h, w, CV_8UC3);
  frame.depth_m.create(h, w, CV_32F);
  frame.label.create(h, w, CV_8U);
  const DepthDecode decode = depth_decode(camera, near, far);
  for (int r = 0; r < h; ++r) {
    // GL's rows run bottom-up.
    const std::size_t src = std::size_t(h - 1 - r) * w;
    std::copy_n(g.labels.data() + src, w, frame.label.ptr<std::uint8_t>(r));
    if (colour) rgba_row_to_rgb(g.rgba.data() + 4 * src, w, frame.rgb.ptr<std::uint8_t>(r));
    decode_depth_row(g.depth.data() + src, w, decode, frame.depth_m.ptr<float>(r));
  }
  return frame;
}

}  // namespace

RgbdFrame View::render(const Eigen::Isometry3d& world_from_camera, const CameraParams& camera,
                       const Lighting& lighting, std::uint64_t frame_seed, RenderOutputs outputs) {
  const bool colour = outputs == RenderOutputs::kAll;
  Context& context = scene_.context();
  context.make_current();
  const Programs& p = *context.programs_;
  const SceneGpu& s = *scene_.gpu_;
  const RenderParams& params = scene_.params();
  ViewGpu& g = *gpu_;
  stats_ = RenderStats{};
  const int w = camera.width, h = camera.height;
  g.ensure_framebuffer(w, h);

  // Camera matrices in double, sent as float.
  const double near = near_plane_m(camera), far = params.far_m;
  const Eigen::Matrix4d view = gl_from_camera() * world_from_camera.inverse().matrix();
  const Eigen::Matrix4d view_proj = perspective(camera, near, far) * view;
  const Frustum planes = frustum_planes(view_proj);
  const Eigen::Vector3d eye = world_from_camera.translation();
  const Eigen::Matrix3d axes = world_from_camera.linear();  // columns: forward, left, up
  const double scale = lod_scale(camera);
  const LevelStarts starts = level_starts(params, scale);
  const LightTerms light = light_terms(lighting);

  g.frame_instances.clear();
  const DrawList camera_draws =
      collect(s.tables, planes, eye, starts, -1, g.buckets, g.frame_instances, &stats_.instances_per_level);
  for (int n : stats_.instances_per_level) stats_.instances_drawn += n;
  stats_.instances_culled = static_cast<int>(s.tables.instances.size()) - stats_.instances_drawn;

  // The shadow map is kept while its cell and the sun stay (light_terms.h).
  const bool shadows = colour && light.shadows;
  ShadowPlacement shadow;
  DrawList shadow_draws;
  bool draw_shadow_map = false;
  if (shadows) {
    g.ensure_shadow_map(params.shadow_map_px);
    shadow = place_shadow_map(eye, axes.col(0), light.sun, params.shadow_extent_m);
    draw_shadow_map = !(g.shadow_valid && g.shadow_cell == shadow.cell && g.shadow_sun == light.sun);
    if (draw_shadow_map) {
      // Every caster in the box at the coarse level, whatever the camera
      // sees: the map must not depend on where in the cell the camera is.
      shadow_draws = collect(s.tables, frustum_planes(shadow.light_view_proj), eye, starts, kCoarseLevel, g.buckets,
                             g.frame_instances, nullptr);
      g.shadow_valid = true;
      g.shadow_cell = shadow.cell;
      g.shadow_sun = light.sun;
    }
  }
  glBindBuffer(GL_ARRAY_BUFFER, g.instance_vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(g.frame_instances.size() * sizeof(InstanceData)),
               g.frame_instances.data(), GL_STREAM_DRAW);

  const Eigen::Matrix4f vp = view_proj.cast<float>(), lvp = shadow.light_view_proj.cast<float>();
  glDisable(GL_CULL_FACE);
  glEnable(GL_DEPTH_TEST);
  if (draw_shadow_map) {
    stats_.shadow_triangles += draw_shadow_pass(p, s, g, params.shadow_map_px, lvp, shadow_draws, stats_.draw_calls);
  }

  glBindFramebuffer(GL_FRAMEBUFFER, g.fbo);
  glViewport(0, 0, w, h);
  // Depth and labels only: the colour attachment is left out of the draws.
  const GLenum all_buffers[] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
  const GLenum label_buffers[] = {GL_NONE, GL_COLOR_ATTACHMENT1};
  glDrawBuffers(2, colour ? all_buffers : label_buffers);
  // With colour, the sky's full-screen triangle writes colour and label to
  // every pixel that nothing nearer covers, the rest are drawn over: only
  // depth needs clearing. Without, the cleared label is the sky's.
  const GLuint sky_label[] = {static_cast<GLuint>(Label::kSky), 0, 0, 0};
  const GLfloat far_depth = 1.0f;
  if (!colour) glClearBufferuiv(GL_COLOR, 1, sky_label);
  glClearBufferfv(GL_DEPTH, 0, &far_depth);
  glDepthFunc(GL_LESS);
  const PassPrograms& programs = colour ? p.lit : p.labels;
  if (colour) {
    set_lit_uniforms(programs, vp, lvp, light, eye, camera, shadows, shadow.bias, g.shadow_tex);
  } else {
    set_view_proj(programs, vp);
  }

  // Plants first: they hide much of the ground behind them. Solid ones
  // (lavender) skip their back faces, which front faces hide: about 40 % of
  // their triangles, dropped at set-up before any binning or rasterising.
  //
  // The flushes after the near plants and after the far ones pipeline the
  // frame: llvmpipe bins on this thread and rasterises a flushed part on its
  // own threads, which then work while this one sets up the rest (-0.5 ms
  // of 3.9 at 224 x 224 on 2 cores). On a GPU they cost next to nothing.
  glCullFace(GL_BACK);
  glFrontFace(GL_CCW);
  stats_.triangles +=
      draw_list(s, g.instance_vbo, camera_draws, programs, /*cull=*/true, /*pipelined=*/true, stats_.draw_calls);
  glFlush();
  // The terrain's skirts face one way only: no culling for it.
  glDisable(GL_CULL_FACE);

  // Terrain: visible chunks, each at the stride its distance allows.
  collect_terrain(s.tables.terrain, planes, eye, params.terrain_lod_m * scale, g.chunk_levels, g.terrain);
  stats_.terrain_chunks_drawn = g.terrain.chunks;
  stats_.terrain_triangles = g.terrain.triangles;
  stats_.triangles += stats_.terrain_triangles;
  if (!g.terrain.counts.empty()) {
    draw_terrain(s, g.terrain, programs);
    ++stats_.draw_calls;
  }

  if (colour) {
    draw_sky(p, axes, camera, light);
    ++stats_.draw_calls;
  }
  glBindVertexArray(0);

  RgbdFrame frame = read_back(g, camera, near, far, colour);
  // From depth and lighting alone: the same depth bytes with or without colour.
  if (uses_d435(camera)) {
    apply_d435(frame.depth_m, camera, depth_light(lighting, axes), frame_seed);
  } else {
    add_depth_noise(frame.depth_m, camera, frame_seed);
  }
  if (colour) add_rgb_noise(frame.rgb, camera, frame_seed);
  return frame;
}

}  // namespace lavender::render
