// epoxy's headers must come before any other GL or EGL header.
#include <epoxy/gl.h>

#include "lavender/render/renderer.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>

#include "lavender/common/error.h"
#include "lavender/perception/labels.h"
#include "lavender/render/noise.h"
#include "shaders.h"

namespace lavender::render {

namespace {

using perception::Label;

constexpr int kLevels = 5;            // plant levels of detail: the model's three, and far and distant blobs made here
constexpr int kFirstBlobLevel = 3;    // the levels made here, and their lathes' segments
constexpr std::array<int, 2> kBlobSegments = {5, 3};
constexpr int kFirstBakedLevel = 2;   // the coarse, far and distant levels are drawn from baked geometry
constexpr int kBakedLevels = kLevels - kFirstBakedLevel;
constexpr int kChunkCells = 16;       // terrain chunk side, in cells
constexpr int kTerrainLevels = 5;     // strides 1, 2, 4, 8, 16
constexpr double kDegToRad = M_PI / 180.0;

struct Vertex {
  float position[3];
  float normal[3];
  float colour[3];
};

// Per-instance attributes: (x, y, z, scale), (cos yaw, sin yaw, -, -), (tint, -).
struct InstanceData {
  float position_scale[4];
  float cos_sin[4];
  float tint[4];
};

using Plane = Eigen::Vector4d;  // n . p + d >= 0 inside, |n| = 1

std::array<Plane, 6> frustum_planes(const Eigen::Matrix4d& m) {
  std::array<Plane, 6> planes;
  for (int i = 0; i < 3; ++i) {
    planes[2 * i] = (m.row(3) + m.row(i)).transpose();
    planes[2 * i + 1] = (m.row(3) - m.row(i)).transpose();
  }
  for (Plane& p : planes) p /= p.head<3>().norm();
  return planes;
}

bool sphere_visible(const std::array<Plane, 6>& planes, const Eigen::Vector3d& c, double r) {
  for (const Plane& p : planes) {
    if (p.head<3>().dot(c) + p[3] < -r) return false;
  }
  return true;
}

bool box_visible(const std::array<Plane, 6>& planes, const Eigen::AlignedBox3d& box) {
  for (const Plane& p : planes) {
    // The box corner farthest along the plane's normal.
    const Eigen::Vector3d v((p[0] >= 0 ? box.max() : box.min()).x(), (p[1] >= 0 ? box.max() : box.min()).y(),
                            (p[2] >= 0 ? box.max() : box.min()).z());
    if (p.head<3>().dot(v) + p[3] < 0) return false;
  }
  return true;
}

// Meshes and soil come with display (sRGB) colours, as people pick them; the
// shaders light in linear space.
float decode_srgb(float c) {
  return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

// Whether back faces can be skipped without changing the picture: every
// triangle wound the same way round its neighbours (no directed edge used
// twice) and outwards (positive signed volume). Open edges are allowed: the
// lavender's dome is open at the ground and its stems at their ends, where
// the camera does not look in.
bool outward_oriented(const mesh::Mesh& m) {
  std::vector<std::uint64_t> edges;
  edges.reserve(m.indices.size());
  double volume = 0;
  for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3) {
    const std::uint32_t i[3] = {m.indices[t], m.indices[t + 1], m.indices[t + 2]};
    for (int k = 0; k < 3; ++k) edges.push_back(std::uint64_t(i[k]) << 32 | i[(k + 1) % 3]);
    const Eigen::Vector3d a = m.positions[i[0]].cast<double>(), b = m.positions[i[1]].cast<double>(),
                          c = m.positions[i[2]].cast<double>();
    volume += a.dot(b.cross(c)) / 6;
  }
  std::sort(edges.begin(), edges.end());
  return volume > 0 && std::adjacent_find(edges.begin(), edges.end()) == edges.end();
}

Eigen::Matrix4f to_float(const Eigen::Matrix4d& m) { return m.cast<float>(); }

void check_gl(const char* where) {
  const GLenum e = glGetError();
  if (e != GL_NO_ERROR) throw std::runtime_error(std::string("OpenGL error ") + std::to_string(e) + " in " + where);
}

// Throws with the info log when a shader or program failed its step.
void check_status(GLuint object, GLenum status, void (*get_iv)(GLuint, GLenum, GLint*),
                  void (*get_log)(GLuint, GLsizei, GLsizei*, GLchar*), void (*destroy)(GLuint),
                  const std::string& what) {
  GLint ok = 0;
  get_iv(object, status, &ok);
  if (ok) return;
  char log[4096] = {};
  get_log(object, sizeof log, nullptr, log);
  destroy(object);
  throw std::runtime_error("renderer: " + what + ": " + log);
}

// `source` and `more` (when given) are compiled as one text.
GLuint compile(GLenum type, const char* source, const char* more, const char* name) {
  const GLuint shader = glCreateShader(type);
  const char* sources[] = {source, more};
  glShaderSource(shader, more != nullptr ? 2 : 1, sources, nullptr);
  glCompileShader(shader);
  check_status(shader, GL_COMPILE_STATUS, glGetShaderiv, glGetShaderInfoLog, glDeleteShader,
               std::string("shader ") + name + " does not compile");
  return shader;
}

// The vertex shader is kScenePlace followed by `vertex_main`, or `vertex_main` alone.
GLuint link(const char* vertex_place, const char* vertex_main, const char* fragment, const char* name) {
  const GLuint vs = vertex_place != nullptr ? compile(GL_VERTEX_SHADER, vertex_place, vertex_main, name)
                                            : compile(GL_VERTEX_SHADER, vertex_main, nullptr, name);
  const GLuint fs = compile(GL_FRAGMENT_SHADER, fragment, nullptr, name);
  const GLuint program = glCreateProgram();
  glAttachShader(program, vs);
  glAttachShader(program, fs);
  glLinkProgram(program);
  glDeleteShader(vs);
  glDeleteShader(fs);
  check_status(program, GL_LINK_STATUS, glGetProgramiv, glGetProgramInfoLog, glDeleteProgram,
               std::string("program ") + name + " does not link");
  return program;
}

// Sets the vertex attributes 0..2 of the bound VAO from the bound Vertex buffer.
void vertex_attributes() {
  glEnableVertexAttribArray(0);
  glEnableVertexAttribArray(1);
  glEnableVertexAttribArray(2);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex), reinterpret_cast<void*>(offsetof(Vertex, position)));
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex), reinterpret_cast<void*>(offsetof(Vertex, normal)));
  glVertexAttribPointer(2, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex), reinterpret_cast<void*>(offsetof(Vertex, colour)));
}

// A vertex array with its vertex and index buffers, filled once. Leaves the
// vertex array bound, for attributes to be added.
void upload_indexed(const std::vector<Vertex>& vertices, const std::vector<std::uint32_t>& indices, GLuint& vao,
                    GLuint& vbo, GLuint& ibo) {
  glGenVertexArrays(1, &vao);
  glGenBuffers(1, &vbo);
  glGenBuffers(1, &ibo);
  glBindVertexArray(vao);
  glBindBuffer(GL_ARRAY_BUFFER, vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(Vertex)), vertices.data(),
               GL_STATIC_DRAW);
  vertex_attributes();
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ibo);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(indices.size() * sizeof(std::uint32_t)),
               indices.data(), GL_STATIC_DRAW);
}

// For geometry already in the world (terrain, baked plants), drawn by the
// instanced scene programs with the instance attributes off: constants that
// make the placement the identity and the tint white.
void identity_placement() {
  glVertexAttrib4f(3, 0, 0, 0, 1);
  glVertexAttrib4f(4, 1, 0, 0, 0);
  glVertexAttrib4f(5, 1, 1, 1, 1);
}

// GL's eye frame from the camera frame: x right = -y, y up = z, looking down -z = x.
Eigen::Matrix4d gl_from_camera() {
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  m(0, 1) = -1;
  m(1, 2) = 1;
  m(2, 0) = -1;
  m(3, 3) = 1;
  return m;
}

// A symmetric perspective projection: the principal point is the image centre.
Eigen::Matrix4d perspective(const CameraParams& camera, double near, double far) {
  Eigen::Matrix4d p = Eigen::Matrix4d::Zero();
  p(0, 0) = 1.0 / std::tan(camera.hfov_deg * kDegToRad / 2);
  p(1, 1) = 1.0 / std::tan(camera.vfov_deg * kDegToRad / 2);
  p(2, 2) = -(far + near) / (far - near);
  p(2, 3) = -2 * far * near / (far - near);
  p(3, 2) = -1;
  return p;
}

Eigen::Matrix4d orthographic(double half, double near, double far) {
  Eigen::Matrix4d p = Eigen::Matrix4d::Identity();
  p(0, 0) = 1.0 / half;
  p(1, 1) = 1.0 / half;
  p(2, 2) = -2.0 / (far - near);
  p(2, 3) = -(far + near) / (far - near);
  return p;
}

// The far and distant levels: a lathe of 3 x `segments` triangles around the
// coarse mesh (a ring at its base, one at 55 % of its height, where the dome
// is widest, and an apex), each ring as wide and coloured as the mesh's
// vertices nearest that height. Beyond about 7 m a plant covers under 15 x 10
// pixels at 224 x 224, where the coarse mesh's 55 triangles cost several
// times as much for the same pixels (llvmpipe's cost is per triangle, whatever
// its size); its silhouette is the plant's, give or take a pixel: 5 segments
// there, 3 past 14 m (under 7 pixels), where a row start sees a thousand
// plants. A polygon's mean width is its perimeter over pi (Cauchy): the rings
// are widened by pi / (n sin(pi / n)) so that on average the silhouette is
// the round bush's. Outward-wound, so back faces are culled. A lavender bush
// is compact and each ring reaches as far as its farthest vertex; a weed's
// blades or leaves cover only part of their hull, and its rings reach the
// vertices' mean distance instead.
enum class Reach { kFarthest, kMean };
mesh::Mesh far_mesh(const mesh::Mesh& coarse, Reach reach, int segments) {
  const auto kSegments = static_cast<std::uint32_t>(segments);
  const float widen = float(M_PI / (segments * std::sin(M_PI / segments)));
  Eigen::AlignedBox3f box;
  for (const auto& p : coarse.positions) box.extend(p);
  const Eigen::Vector2f c = box.center().head<2>();
  const float z0 = box.min().z(), h = box.max().z() - z0;
  constexpr std::size_t kHeights = 3;
  const std::array<float, kHeights> heights = {0.0f, 0.55f, 1.0f};  // of h; the last is the apex
  std::array<float, kHeights> radius{}, radius_sum{};
  std::array<Eigen::Vector3f, kHeights> colour;
  std::array<int, kHeights> count{};
  colour.fill(Eigen::Vector3f::Zero());
  for (std::size_t i = 0; i < coarse.positions.size(); ++i) {
    const Eigen::Vector3f& p = coarse.positions[i];
    const float t = h > 0 ? (p.z() - z0) / h : 0.0f;
    // The nearest ring takes the vertex's colour and reach.
    std::size_t ring = 0;
    for (std::size_t r = 1; r < heights.size(); ++r) {
      if (std::abs(t - heights[r]) < std::abs(t - heights[ring])) ring = r;
    }
    radius[ring] = std::max(radius[ring], (p.head<2>() - c).norm());
    radius_sum[ring] += (p.head<2>() - c).norm();
    colour[ring] += i < coarse.colours.size() ? coarse.colours[i] : Eigen::Vector3f(0.6f, 0.6f, 0.6f);
    ++count[ring];
  }
  for (std::size_t r = 0; r < heights.size(); ++r) {
    colour[r] = count[r] > 0 ? Eigen::Vector3f(colour[r] / float(count[r])) : Eigen::Vector3f(0.6f, 0.6f, 0.6f);
    if (reach == Reach::kMean && count[r] > 0) radius[r] = radius_sum[r] / float(count[r]);
  }
  for (float& r : radius) r *= widen;
  // A ring no vertex came near takes its neighbours' size and colour.
  for (std::size_t r = 0; r < heights.size(); ++r) {
    if (count[r] > 0) continue;
    const std::size_t n = r > 0 ? r - 1 : r + 1;
    radius[r] = radius[n];
    colour[r] = colour[n];
  }
  mesh::Mesh m;
  m.source = coarse.source + " (" + std::to_string(segments) + "-segment far level)";
  for (std::size_t r = 0; r + 1 < heights.size(); ++r) {
    for (std::uint32_t k = 0; k < kSegments; ++k) {
      const float a = float(2 * M_PI) * float(k) / kSegments;
      m.positions.emplace_back(c.x() + radius[r] * std::cos(a), c.y() + radius[r] * std::sin(a), z0 + heights[r] * h);
      m.normals.push_back(Eigen::Vector3f(std::cos(a), std::sin(a), 0.5f * float(r)).normalized());
      m.colours.push_back(colour[r]);
    }
  }
  const auto apex = static_cast<std::uint32_t>(m.positions.size());
  m.positions.emplace_back(c.x(), c.y(), z0 + h);
  m.normals.emplace_back(0.0f, 0.0f, 1.0f);
  m.colours.push_back(colour[kHeights - 1]);
  for (std::uint32_t r = 0; r + 2 < heights.size(); ++r) {
    for (std::uint32_t k = 0; k < kSegments; ++k) {
      const std::uint32_t a = r * kSegments + k, b = r * kSegments + (k + 1) % kSegments;
      m.indices.insert(m.indices.end(), {a, b, b + kSegments, a, b + kSegments, a + kSegments});
    }
  }
  const std::uint32_t top = (kHeights - 2) * kSegments;
  for (std::uint32_t k = 0; k < kSegments; ++k) {
    m.indices.insert(m.indices.end(), {top + k, top + (k + 1) % kSegments, apex});
  }
  return m;
}

}  // namespace

struct Renderer::Gl {
  struct MeshGpu {
    GLuint vao = 0, vbo = 0, ibo = 0;
    GLsizei indices = 0;
    bool cull = false;  // back faces skipped: closed and outward, see outward_oriented
  };
  struct ModelGpu {
    std::array<int, kLevels> mesh{};  // index into meshes
    GLuint label = 0;
  };
  struct InstanceStatic {
    int model = 0;
    Eigen::Vector3d base;    // for the level-of-detail distance
    Eigen::Vector3d centre;  // bounding sphere
    double radius = 0;
    double height = 0;
    InstanceData data;
  };
  // A terrain chunk's index ranges per level: its surface, then its four
  // skirts (towards -y, +y, -x, +x). A skirt is drawn only where it can
  // show: towards a neighbour drawn at another stride (the two edges then
  // differ and leave cracks) and at the field's border; between chunks at
  // the same stride the edges share their vertices and close exactly.
  struct Chunk {
    Eigen::AlignedBox3d box;
    std::array<GLsizei, kTerrainLevels> count{};
    std::array<std::size_t, kTerrainLevels> offset{};  // bytes into the index buffer
    std::array<std::array<GLsizei, 4>, kTerrainLevels> skirt_count{};
    std::array<std::array<std::size_t, 4>, kTerrainLevels> skirt_offset{};
    std::array<int, 4> neighbour{-1, -1, -1, -1};  // chunk index across each skirt's edge, -1 at the border
  };
  struct Draw {
    int mesh = 0;
    GLuint label = 0;
    bool cull = false;
    std::size_t first = 0;  // instance index into the frame's instance buffer
    GLsizei count = 0;
  };
  // Plants at the coarse, far and distant levels are many and each covers
  // a few pixels. Their meshes are baked into world space at start-up, one
  // batch per level, label and culling (batches in level order), each
  // instance a range of its batch's indices in instance order; a frame draws
  // the visible ranges with one multi-draw per batch, neighbours in a row
  // merged into one range: 47 ranges instead of 296 instances for the far
  // plants of the benchmark's view. On llvmpipe this costs the same as
  // instancing (the cost is per triangle); it separates the near draws from
  // the far ones for render()'s flush, and GPU drivers prefer few draws.
  struct Batch {
    int level = kFirstBakedLevel;
    GLuint label = 0;
    bool cull = false;
  };
  struct BakedRange {
    int batch = -1;
    GLsizei count = 0;       // indices
    std::size_t offset = 0;  // bytes into the baked index buffer
  };
  struct BatchDraw {
    int batch = 0;
    std::vector<GLsizei> counts;
    std::vector<const void*> offsets;
  };
  // What one pass draws: instances front to back, then the baked batches.
  struct DrawList {
    std::vector<Draw> instanced;
    std::vector<BatchDraw> baked;
  };

  RenderParams params;
  std::vector<MeshGpu> meshes;
  std::vector<ModelGpu> models;
  std::vector<InstanceStatic> instances;
  // Baked coarse, far and distant levels.
  GLuint baked_vao = 0, baked_vbo = 0, baked_ibo = 0;
  std::vector<Batch> batches;
  std::vector<std::array<BakedRange, kBakedLevels>> baked;  // per instance, per baked level
  // Terrain.
  GLuint terrain_vao = 0, terrain_vbo = 0, terrain_ibo = 0;
  std::vector<Chunk> chunks;
  std::vector<int> chunk_level;  // per frame: the stride level of each chunk, -1 when culled
  // Programs and their uniforms.
  GLuint scene = 0, labels_only = 0, shadow = 0, sky = 0, empty_vao = 0;
  GLint u_view_proj = -1, u_light_view_proj = -1, u_label = -1, u_sun_dir = -1, u_sun_colour = -1,
        u_fill_colour = -1, u_bounce_colour = -1, u_haze_colour = -1, u_camera = -1, u_exposure = -1,
        u_use_shadow = -1, u_shadow_bias = -1, u_shadow = -1;
  GLint s_view_proj = -1, l_view_proj = -1, l_label = -1;
  GLint k_forward = -1, k_right = -1, k_up = -1, k_zenith = -1, k_horizon = -1, k_sun_dir = -1, k_sun_glow = -1,
        k_exposure = -1;
  // Per-frame instance attributes.
  GLuint instance_vbo = 0;
  // The camera's framebuffer.
  GLuint fbo = 0, colour_rb = 0, label_rb = 0, depth_rb = 0;
  int width = 0, height = 0;
  // The sun's shadow map, and what it was last drawn for: it is a pure
  // function of its centre (on a 1 m grid) and the sun, so it is redrawn only
  // when either changes, about once a metre of travel.
  GLuint shadow_fbo = 0, shadow_tex = 0;
  bool shadow_valid = false;
  Eigen::Vector2d shadow_centre{0, 0};
  Eigen::Vector3d shadow_sun{0, 0, 0};
  // Scratch, kept to avoid allocations per frame.
  std::vector<InstanceData> frame_instances;
  std::vector<std::vector<std::pair<double, int>>> buckets;  // per mesh: (distance, instance index)
  std::vector<GLsizei> chunk_counts;
  std::vector<const void*> chunk_offsets;
  std::vector<std::uint8_t> rgba, labels;
  std::vector<float> depth;
  std::vector<std::int64_t> mesh_triangles;
  std::vector<GLuint> mesh_label;  // the label of the model a mesh belongs to
  std::vector<std::vector<Vertex>> mesh_vertices;  // as uploaded, until baked
  std::vector<std::vector<std::uint32_t>> mesh_indices;

  ~Gl() {
    for (MeshGpu& m : meshes) {
      glDeleteVertexArrays(1, &m.vao);
      glDeleteBuffers(1, &m.vbo);
      glDeleteBuffers(1, &m.ibo);
    }
    glDeleteVertexArrays(1, &baked_vao);
    glDeleteBuffers(1, &baked_vbo);
    glDeleteBuffers(1, &baked_ibo);
    glDeleteVertexArrays(1, &terrain_vao);
    glDeleteBuffers(1, &terrain_vbo);
    glDeleteBuffers(1, &terrain_ibo);
    glDeleteVertexArrays(1, &empty_vao);
    glDeleteBuffers(1, &instance_vbo);
    glDeleteProgram(scene);
    glDeleteProgram(shadow);
    glDeleteProgram(labels_only);
    glDeleteProgram(sky);
    glDeleteFramebuffers(1, &fbo);
    glDeleteRenderbuffers(1, &colour_rb);
    glDeleteRenderbuffers(1, &label_rb);
    glDeleteRenderbuffers(1, &depth_rb);
    glDeleteFramebuffers(1, &shadow_fbo);
    glDeleteTextures(1, &shadow_tex);
  }

  void build_programs();
  int upload_mesh(const mesh::Mesh& m, bool may_cull);
  void upload_models(const field::Field& field, const mesh::ModelMeshes& model_meshes);
  void bake_levels();
  void upload_terrain(const field::Terrain& terrain);
  void ensure_framebuffer(int w, int h);
  void ensure_shadow_map();
  // The draws of the instances that pass `planes`, each at the level its
  // distance from `eye` asks for, or all at `fixed_level`.
  DrawList collect(const std::array<Plane, 6>& planes, const Eigen::Vector3d& eye, double lod_scale,
                   int fixed_level, std::array<int, kLevels>* level_counts);
  // Each draws with the bound program and returns the triangles drawn.
  // draw_list sets `label_uniform` per draw (-1: none); with `cull` it culls
  // the back faces of the meshes that allow it, and with `pipelined` it
  // flushes between the instances and the batches (see render()).
  std::int64_t draw(const Draw& d);
  std::int64_t draw_batch(const BatchDraw& d);
  std::int64_t draw_list(const DrawList& list, GLint label_uniform, bool cull, bool pipelined, int& draw_calls);
};

void Renderer::Gl::build_programs() {
  scene = link(shaders::kScenePlace, shaders::kSceneVertex, shaders::kSceneFragment, "scene");
  labels_only = link(shaders::kScenePlace, shaders::kPlaceVertex, shaders::kLabelFragment, "labels");
  shadow = link(shaders::kScenePlace, shaders::kPlaceVertex, shaders::kShadowFragment, "shadow");
  sky = link(nullptr, shaders::kSkyVertex, shaders::kSkyFragment, "sky");
  auto at = [](GLuint p, const char* name) { return glGetUniformLocation(p, name); };
  u_view_proj = at(scene, "u_view_proj");
  u_light_view_proj = at(scene, "u_light_view_proj");
  u_label = at(scene, "u_label");
  u_sun_dir = at(scene, "u_sun_dir");
  u_sun_colour = at(scene, "u_sun_colour");
  u_fill_colour = at(scene, "u_fill_colour");
  u_bounce_colour = at(scene, "u_bounce_colour");
  u_haze_colour = at(scene, "u_haze_colour");
  u_camera = at(scene, "u_camera");
  u_exposure = at(scene, "u_exposure");
  u_use_shadow = at(scene, "u_use_shadow");
  u_shadow_bias = at(scene, "u_shadow_bias");
  u_shadow = at(scene, "u_shadow");
  s_view_proj = at(shadow, "u_view_proj");
  l_view_proj = at(labels_only, "u_view_proj");
  l_label = at(labels_only, "u_label");
  k_forward = at(sky, "u_forward");
  k_right = at(sky, "u_right");
  k_up = at(sky, "u_up");
  k_zenith = at(sky, "u_zenith");
  k_horizon = at(sky, "u_horizon");
  k_sun_dir = at(sky, "u_sun_dir");
  k_sun_glow = at(sky, "u_sun_glow");
  k_exposure = at(sky, "u_exposure");
  glGenVertexArrays(1, &empty_vao);
  glGenBuffers(1, &instance_vbo);
}

int Renderer::Gl::upload_mesh(const mesh::Mesh& m, bool may_cull) {
  if (m.indices.empty() || m.indices.size() % 3 != 0) {
    throw InputError(m.source + ": mesh has no triangles or an index count not a multiple of 3");
  }
  for (std::uint32_t i : m.indices) {
    if (i >= m.positions.size()) throw InputError(m.source + ": mesh index " + std::to_string(i) + " out of range");
  }
  std::vector<Vertex> vertices(m.positions.size());
  // Normals and colours are optional in the files; fill in what is missing.
  std::vector<Eigen::Vector3f> normals = m.normals;
  if (normals.size() != m.positions.size()) {
    normals.assign(m.positions.size(), Eigen::Vector3f::Zero());
    for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3) {
      const auto& a = m.positions[m.indices[t]];
      const Eigen::Vector3f n = (m.positions[m.indices[t + 1]] - a).cross(m.positions[m.indices[t + 2]] - a);
      for (int k = 0; k < 3; ++k) normals[m.indices[t + k]] += n;
    }
    for (auto& n : normals) n = n.norm() > 0 ? n.normalized() : Eigen::Vector3f::UnitZ();
  }
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    const Eigen::Vector3f c = i < m.colours.size() ? m.colours[i] : Eigen::Vector3f(0.6f, 0.6f, 0.6f);
    vertices[i] = {{m.positions[i].x(), m.positions[i].y(), m.positions[i].z()},
                   {normals[i].x(), normals[i].y(), normals[i].z()},
                   {decode_srgb(c.x()), decode_srgb(c.y()), decode_srgb(c.z())}};
  }
  MeshGpu g;
  upload_indexed(vertices, m.indices, g.vao, g.vbo, g.ibo);
  for (GLuint a = 3; a <= 5; ++a) {
    glEnableVertexAttribArray(a);
    glVertexAttribDivisor(a, 1);
  }
  glBindVertexArray(0);
  g.indices = static_cast<GLsizei>(m.indices.size());
  g.cull = may_cull && outward_oriented(m);
  meshes.push_back(g);
  mesh_vertices.push_back(std::move(vertices));
  mesh_indices.push_back(m.indices);
  mesh_triangles.push_back(static_cast<std::int64_t>(m.indices.size() / 3));
  return static_cast<int>(meshes.size()) - 1;
}

void Renderer::Gl::upload_models(const field::Field& field, const mesh::ModelMeshes& model_meshes) {
  if (model_meshes.size() != field.models.size()) {
    throw InputError("renderer: " + std::to_string(model_meshes.size()) + " model meshes given for " +
                     std::to_string(field.models.size()) + " models in field " + field.name);
  }
  std::vector<Eigen::Vector3d> centres(field.models.size());
  std::vector<double> radii(field.models.size(), 0.0);
  for (std::size_t m = 0; m < field.models.size(); ++m) {
    ModelGpu model;
    model.label = static_cast<GLuint>(field.models[m].kind == field::InstanceKind::kWeed ? Label::kWeed
                                                                                           : Label::kLavender);
    if (!model_meshes[m][0]) throw InputError("renderer: model " + field.models[m].name + " has no fine mesh");
    // The bounding sphere covers every level: centre of the fine mesh's box.
    Eigen::AlignedBox3d box;
    for (const auto& p : model_meshes[m][0]->positions) box.extend(p.cast<double>());
    centres[m] = box.center();
    const mesh::Mesh* coarsest = nullptr;
    for (int l = 0; l < kFirstBlobLevel; ++l) {
      const mesh::Mesh* mesh = model_meshes[m][std::size_t(l)] ? model_meshes[m][std::size_t(l)].get() : nullptr;
      if (mesh == nullptr) {
        model.mesh[std::size_t(l)] = model.mesh[std::size_t(l - 1)];
        continue;
      }
      for (const auto& p : mesh->positions) radii[m] = std::max(radii[m], (p.cast<double>() - centres[m]).norm());
      // Lavender is solid; weeds' blades and leaves are single-sided sheets.
      model.mesh[std::size_t(l)] = upload_mesh(*mesh, field.models[m].kind == field::InstanceKind::kLavender);
      mesh_label.push_back(model.label);
      coarsest = mesh;
    }
    const Reach reach = field.models[m].kind == field::InstanceKind::kLavender ? Reach::kFarthest : Reach::kMean;
    for (int l = kFirstBlobLevel; l < kLevels; ++l) {
      model.mesh[std::size_t(l)] = upload_mesh(far_mesh(*coarsest, reach, kBlobSegments[std::size_t(l - kFirstBlobLevel)]), true);
      mesh_label.push_back(model.label);
    }
    models.push_back(model);
  }
  auto add = [&](const field::Instance& in) {
    if (in.model < 0 || in.model >= static_cast<int>(models.size())) {
      throw InputError("renderer: instance refers to model " + std::to_string(in.model) + " of " +
                       std::to_string(models.size()));
    }
    InstanceStatic s;
    s.model = in.model;
    s.base = in.position;
    const Eigen::Matrix3d r = Eigen::AngleAxisd(in.yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    s.centre = in.position + r * (in.scale * centres[in.model]);
    s.radius = in.scale * radii[in.model];
    s.height = in.height_m > 0 ? in.height_m : 2 * s.radius;
    s.data = {{float(in.position.x()), float(in.position.y()), float(in.position.z()), float(in.scale)},
              {float(std::cos(in.yaw_rad)), float(std::sin(in.yaw_rad)), 0, 0},
              {in.tint.x(), in.tint.y(), in.tint.z(), 1}};
    instances.push_back(s);
  };
  for (const auto& p : field.plants) add(p);
  for (const auto& w : field.weeds) add(w);
  buckets.resize(meshes.size());
  bake_levels();
}

void Renderer::Gl::bake_levels() {
  std::vector<Vertex> vertices;
  std::vector<std::vector<std::uint32_t>> batch_indices;
  baked.assign(instances.size(), {});
  // Level by level, so that the batches come in level order, as draws want.
  for (int level = kFirstBakedLevel; level < kLevels; ++level) {
    for (std::size_t i = 0; i < instances.size(); ++i) {
      const InstanceStatic& s = instances[i];
      const InstanceData& d = s.data;
      const float scale = d.position_scale[3], c = d.cos_sin[0], sn = d.cos_sin[1];
      const auto m = std::size_t(models[std::size_t(s.model)].mesh[std::size_t(level)]);
      const Batch key{level, mesh_label[m], meshes[m].cull};
      std::size_t b = 0;
      while (b < batches.size() && !(batches[b].level == key.level && batches[b].label == key.label &&
                                     batches[b].cull == key.cull)) {
        ++b;
      }
      if (b == batches.size()) batches.push_back(key), batch_indices.emplace_back();
      // The placement of the scene shader's place(), in float as there.
      const auto base = static_cast<std::uint32_t>(vertices.size());
      for (Vertex v : mesh_vertices[m]) {
        const float px = v.position[0] * scale, py = v.position[1] * scale, pz = v.position[2] * scale;
        v.position[0] = c * px - sn * py + d.position_scale[0];
        v.position[1] = sn * px + c * py + d.position_scale[1];
        v.position[2] = pz + d.position_scale[2];
        const float nx = v.normal[0], ny = v.normal[1];
        v.normal[0] = c * nx - sn * ny;
        v.normal[1] = sn * nx + c * ny;
        for (int k = 0; k < 3; ++k) v.colour[k] *= d.tint[k];
        vertices.push_back(v);
      }
      std::vector<std::uint32_t>& out = batch_indices[b];
      BakedRange& r = baked[i][std::size_t(level - kFirstBakedLevel)];
      r.batch = static_cast<int>(b);
      r.offset = out.size() * sizeof(std::uint32_t);  // within the batch, until the batches are joined
      r.count = static_cast<GLsizei>(mesh_indices[m].size());
      for (std::uint32_t k : mesh_indices[m]) out.push_back(base + k);
    }
  }
  // One index buffer, batch after batch.
  std::vector<std::uint32_t> indices;
  std::vector<std::size_t> batch_start;
  for (const auto& b : batch_indices) {
    batch_start.push_back(indices.size() * sizeof(std::uint32_t));
    indices.insert(indices.end(), b.begin(), b.end());
  }
  for (auto& levels : baked) {
    for (BakedRange& r : levels) r.offset += batch_start[std::size_t(r.batch)];
  }
  mesh_vertices = {};
  mesh_indices = {};
  if (vertices.empty()) return;
  upload_indexed(vertices, indices, baked_vao, baked_vbo, baked_ibo);
  glBindVertexArray(0);
}

void Renderer::Gl::upload_terrain(const field::Terrain& t) {
  if (t.nx < 2 || t.ny < 2 || t.height_m.size() != static_cast<std::size_t>(t.nx) * t.ny) {
    throw InputError("renderer: terrain grid " + std::to_string(t.nx) + " x " + std::to_string(t.ny) + " with " +
                     std::to_string(t.height_m.size()) + " heights");
  }
  const bool coloured = t.colour.size() == t.height_m.size();
  auto h = [&](int ix, int iy) {
    ix = std::clamp(ix, 0, t.nx - 1);
    iy = std::clamp(iy, 0, t.ny - 1);
    return double(t.height_m[std::size_t(iy) * t.nx + ix]);
  };
  std::vector<Vertex> vertices(std::size_t(t.nx) * t.ny);
  for (int iy = 0; iy < t.ny; ++iy) {
    for (int ix = 0; ix < t.nx; ++ix) {
      const std::size_t i = std::size_t(iy) * t.nx + ix;
      const Eigen::Vector3d n =
          Eigen::Vector3d(-(h(ix + 1, iy) - h(ix - 1, iy)) / (2 * t.cell_m), -(h(ix, iy + 1) - h(ix, iy - 1)) / (2 * t.cell_m), 1)
              .normalized();
      // A soil brown where the field gives no colour.
      const Eigen::Vector3f c = coloured ? t.colour[i] : Eigen::Vector3f(0.22f, 0.14f, 0.08f);
      vertices[i] = {{float(t.origin_x_m + ix * t.cell_m), float(t.origin_y_m + iy * t.cell_m), float(h(ix, iy))},
                     {float(n.x()), float(n.y()), float(n.z())},
                     {decode_srgb(c.x()), decode_srgb(c.y()), decode_srgb(c.z())}};
    }
  }
  std::vector<std::uint32_t> indices;
  for (int cy = 0; cy < t.ny - 1; cy += kChunkCells) {
    for (int cx = 0; cx < t.nx - 1; cx += kChunkCells) {
      const int x0 = cx, x1 = std::min(cx + kChunkCells, t.nx - 1);
      const int y0 = cy, y1 = std::min(cy + kChunkCells, t.ny - 1);
      Chunk chunk;
      double lo = 1e30, hi = -1e30;
      for (int iy = y0; iy <= y1; ++iy) {
        for (int ix = x0; ix <= x1; ++ix) lo = std::min(lo, h(ix, iy)), hi = std::max(hi, h(ix, iy));
      }
      // Skirts hang below the chunk's edges and hide the cracks between
      // chunks drawn at different strides; they never need to reach below
      // the chunk's own lowest point.
      const double skirt = hi - lo + 0.02;
      chunk.box = Eigen::AlignedBox3d(Eigen::Vector3d(t.origin_x_m + x0 * t.cell_m, t.origin_y_m + y0 * t.cell_m, lo - skirt),
                                      Eigen::Vector3d(t.origin_x_m + x1 * t.cell_m, t.origin_y_m + y1 * t.cell_m, hi));
      // Lowered copies of the edge samples, shared by every stride.
      auto lowered = [&](int ix, int iy) {
        Vertex v = vertices[std::size_t(iy) * t.nx + ix];
        v.position[2] = static_cast<float>(v.position[2] - skirt);
        vertices.push_back(v);
        return static_cast<std::uint32_t>(vertices.size() - 1);
      };
      std::vector<std::uint32_t> low_bottom, low_top, low_left, low_right;
      for (int ix = x0; ix <= x1; ++ix) low_bottom.push_back(lowered(ix, y0)), low_top.push_back(lowered(ix, y1));
      for (int iy = y0; iy <= y1; ++iy) low_left.push_back(lowered(x0, iy)), low_right.push_back(lowered(x1, iy));
      for (int level = 0; level < kTerrainLevels; ++level) {
        const int stride = 1 << level;
        auto samples = [stride](int a, int b) {
          std::vector<int> s;
          for (int i = a; i < b; i += stride) s.push_back(i);
          s.push_back(b);
          return s;
        };
        const std::vector<int> xs = samples(x0, x1), ys = samples(y0, y1);
        chunk.offset[level] = indices.size() * sizeof(std::uint32_t);
        auto top = [&](int ix, int iy) { return static_cast<std::uint32_t>(std::size_t(iy) * t.nx + ix); };
        // Counter-clockwise seen from above.
        for (std::size_t j = 0; j + 1 < ys.size(); ++j) {
          for (std::size_t i = 0; i + 1 < xs.size(); ++i) {
            const std::uint32_t a = top(xs[i], ys[j]), b = top(xs[i + 1], ys[j]);
            const std::uint32_t c = top(xs[i + 1], ys[j + 1]), d = top(xs[i], ys[j + 1]);
            indices.insert(indices.end(), {a, b, c, a, c, d});
          }
        }
        auto skirt_strip = [&](const std::vector<int>& along, bool along_x, int fixed,
                               const std::vector<std::uint32_t>& low, int start) {
          for (std::size_t i = 0; i + 1 < along.size(); ++i) {
            const std::uint32_t a = along_x ? top(along[i], fixed) : top(fixed, along[i]);
            const std::uint32_t b = along_x ? top(along[i + 1], fixed) : top(fixed, along[i + 1]);
            const std::uint32_t la = low[std::size_t(along[i] - start)], lb = low[std::size_t(along[i + 1] - start)];
            indices.insert(indices.end(), {a, b, lb, a, lb, la});
          }
        };
        chunk.count[level] = static_cast<GLsizei>(indices.size() - chunk.offset[level] / sizeof(std::uint32_t));
        for (int e = 0; e < 4; ++e) {
          const std::size_t start = indices.size();
          if (e == 0) skirt_strip(xs, true, y0, low_bottom, x0);
          if (e == 1) skirt_strip(xs, true, y1, low_top, x0);
          if (e == 2) skirt_strip(ys, false, x0, low_left, y0);
          if (e == 3) skirt_strip(ys, false, x1, low_right, y0);
          chunk.skirt_offset[level][e] = start * sizeof(std::uint32_t);
          chunk.skirt_count[level][e] = static_cast<GLsizei>(indices.size() - start);
        }
      }
      chunks.push_back(chunk);
    }
  }
  // Chunks run along x, then y: neighbours across the four edges.
  const int ncx = (t.nx - 2) / kChunkCells + 1, ncy = (t.ny - 2) / kChunkCells + 1;
  for (int j = 0; j < ncy; ++j) {
    for (int i = 0; i < ncx; ++i) {
      Chunk& c = chunks[std::size_t(j) * ncx + i];
      c.neighbour = {j > 0 ? (j - 1) * ncx + i : -1, j + 1 < ncy ? (j + 1) * ncx + i : -1,
                     i > 0 ? j * ncx + i - 1 : -1, i + 1 < ncx ? j * ncx + i + 1 : -1};
    }
  }
  if (chunks.size() != std::size_t(ncx) * ncy) throw std::logic_error("renderer: terrain chunk grid miscounted");
  upload_indexed(vertices, indices, terrain_vao, terrain_vbo, terrain_ibo);
  glBindVertexArray(0);
}

void Renderer::Gl::ensure_framebuffer(int w, int h) {
  if (fbo != 0 && w == width && h == height) return;
  if (fbo == 0) {
    glGenFramebuffers(1, &fbo);
    glGenRenderbuffers(1, &colour_rb);
    glGenRenderbuffers(1, &label_rb);
    glGenRenderbuffers(1, &depth_rb);
  }
  glBindRenderbuffer(GL_RENDERBUFFER, colour_rb);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
  glBindRenderbuffer(GL_RENDERBUFFER, label_rb);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_R8UI, w, h);
  glBindRenderbuffer(GL_RENDERBUFFER, depth_rb);
  // 32-bit float depth: the depth image is decoded from it (1 mm over 10 m).
  glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT32F, w, h);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour_rb);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT1, GL_RENDERBUFFER, label_rb);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_rb);
  const GLenum buffers[] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
  glDrawBuffers(2, buffers);
  const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
  if (status != GL_FRAMEBUFFER_COMPLETE) {
    throw std::runtime_error("renderer: framebuffer " + std::to_string(w) + " x " + std::to_string(h) +
                             " incomplete (status " + std::to_string(status) + ")");
  }
  width = w;
  height = h;
  rgba.resize(std::size_t(w) * h * 4);
  labels.resize(std::size_t(w) * h);
  depth.resize(std::size_t(w) * h);
}

void Renderer::Gl::ensure_shadow_map() {
  if (shadow_fbo != 0) return;
  glGenTextures(1, &shadow_tex);
  glBindTexture(GL_TEXTURE_2D, shadow_tex);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_DEPTH_COMPONENT32F, params.shadow_map_px, params.shadow_map_px, 0,
               GL_DEPTH_COMPONENT, GL_FLOAT, nullptr);
  // Linear filtering of a comparison sampler gives 2 x 2 percentage-closer
  // filtering for free: softer, less aliased shadow edges.
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
  glGenFramebuffers(1, &shadow_fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, shadow_fbo);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, shadow_tex, 0);
  glDrawBuffer(GL_NONE);
  glReadBuffer(GL_NONE);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    throw std::runtime_error("renderer: shadow framebuffer incomplete");
  }
}

Renderer::Gl::DrawList Renderer::Gl::collect(const std::array<Plane, 6>& planes, const Eigen::Vector3d& eye,
                                             double lod_scale, int fixed_level, std::array<int, kLevels>* level_counts) {
  DrawList list;
  list.baked.resize(batches.size());
  for (std::size_t b = 0; b < batches.size(); ++b) list.baked[b].batch = static_cast<int>(b);
  for (auto& b : buckets) b.clear();
  const std::array<double, kLevels - 1> starts = {params.lod_medium_m * lod_scale, params.lod_coarse_m * lod_scale,
                                                 params.lod_far_m * lod_scale, params.lod_distant_m * lod_scale};
  for (std::size_t i = 0; i < instances.size(); ++i) {
    const InstanceStatic& s = instances[i];
    if (!sphere_visible(planes, s.centre, s.radius)) continue;
    const double d = (s.base - eye).norm();
    int level = fixed_level;
    if (level < 0) {
      level = 0;
      while (level < kLevels - 1 && d >= starts[std::size_t(level)]) ++level;
    }
    if (level_counts != nullptr) ++(*level_counts)[std::size_t(level)];
    if (level < kFirstBakedLevel) {
      buckets[std::size_t(models[std::size_t(s.model)].mesh[std::size_t(level)])].emplace_back(d, static_cast<int>(i));
      continue;
    }
    const BakedRange& r = baked[i][std::size_t(level - kFirstBakedLevel)];
    BatchDraw& b = list.baked[std::size_t(r.batch)];
    const auto end = [](const BatchDraw& bd) {
      return reinterpret_cast<std::size_t>(bd.offsets.back()) + std::size_t(bd.counts.back()) * sizeof(std::uint32_t);
    };
    if (!b.counts.empty() && end(b) == r.offset) {
      b.counts.back() += r.count;
    } else {
      b.counts.push_back(r.count);
      b.offsets.push_back(reinterpret_cast<const void*>(r.offset));
    }
  }
  // Front to back, within a draw and across draws: nearer surfaces fill the
  // depth buffer first, and llvmpipe skips shading what lies behind them.
  // The baked batches come after, the coarse level before the far one.
  std::vector<Draw>& out = list.instanced;
  std::vector<double> nearest;
  for (std::size_t m = 0; m < buckets.size(); ++m) {
    if (buckets[m].empty()) continue;
    std::sort(buckets[m].begin(), buckets[m].end());
    Draw d;
    d.mesh = static_cast<int>(m);
    d.first = frame_instances.size();
    d.count = static_cast<GLsizei>(buckets[m].size());
    d.label = mesh_label[m];
    d.cull = meshes[m].cull;
    for (const auto& [distance, i] : buckets[m]) frame_instances.push_back(instances[std::size_t(i)].data);
    out.push_back(d);
    nearest.push_back(buckets[m].front().first);
  }
  std::vector<std::size_t> order(nearest.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return nearest[a] < nearest[b]; });
  std::vector<Draw> sorted;
  for (std::size_t i : order) sorted.push_back(out[i]);
  out = std::move(sorted);
  return list;
}

std::int64_t Renderer::Gl::draw(const Draw& d) {
  const MeshGpu& m = meshes[std::size_t(d.mesh)];
  glBindVertexArray(m.vao);
  glBindBuffer(GL_ARRAY_BUFFER, instance_vbo);
  // GL 3.3 has no base instance: point the instance attributes at this
  // draw's slice of the frame's instance buffer instead.
  const std::size_t base = d.first * sizeof(InstanceData);
  glVertexAttribPointer(3, 4, GL_FLOAT, GL_FALSE, sizeof(InstanceData),
                        reinterpret_cast<void*>(base + offsetof(InstanceData, position_scale)));
  glVertexAttribPointer(4, 4, GL_FLOAT, GL_FALSE, sizeof(InstanceData),
                        reinterpret_cast<void*>(base + offsetof(InstanceData, cos_sin)));
  glVertexAttribPointer(5, 4, GL_FLOAT, GL_FALSE, sizeof(InstanceData),
                        reinterpret_cast<void*>(base + offsetof(InstanceData, tint)));
  glDrawElementsInstanced(GL_TRIANGLES, m.indices, GL_UNSIGNED_INT, nullptr, d.count);
  return mesh_triangles[std::size_t(d.mesh)] * d.count;
}

std::int64_t Renderer::Gl::draw_batch(const BatchDraw& d) {
  glBindVertexArray(baked_vao);
  glMultiDrawElements(GL_TRIANGLES, d.counts.data(), GL_UNSIGNED_INT, d.offsets.data(),
                      static_cast<GLsizei>(d.counts.size()));
  std::int64_t indices = 0;
  for (GLsizei c : d.counts) indices += c;
  return indices / 3;
}

std::int64_t Renderer::Gl::draw_list(const DrawList& list, GLint label_uniform, bool cull, bool pipelined,
                                     int& draw_calls) {
  std::int64_t triangles = 0;
  auto set = [&](GLuint label, bool closed) {
    if (cull && closed) glEnable(GL_CULL_FACE); else glDisable(GL_CULL_FACE);
    if (label_uniform >= 0) glUniform1ui(label_uniform, label);
  };
  for (const Draw& d : list.instanced) {
    set(d.label, d.cull);
    triangles += draw(d);
    ++draw_calls;
  }
  if (pipelined) glFlush();
  identity_placement();
  for (const BatchDraw& d : list.baked) {
    if (d.counts.empty()) continue;
    const Batch& b = batches[std::size_t(d.batch)];
    set(b.label, b.cull);
    triangles += draw_batch(d);
    ++draw_calls;
  }
  return triangles;
}

Renderer::Renderer(const field::Field& field, const mesh::ModelMeshes& meshes, const RenderParams& params,
                   DeviceChoice device)
    : context_(std::make_unique<EglContext>(device)), gl_(std::make_unique<Gl>()) {
  // Parameters built in code meet the rules a file's would: the same reader checks them.
  config::read_document<RenderParams>(config::from_string(config::to_json(params).dump(), "render parameters"));
  gl_->params = params;
  gl_->build_programs();
  gl_->upload_models(field, meshes);
  gl_->upload_terrain(field.terrain);
  check_gl("scene upload");
}

Renderer::~Renderer() {
  // GL objects belong to this context: make it current before deleting them.
  context_->make_current();
  gl_.reset();
}

const ContextInfo& Renderer::context_info() const { return context_->info(); }

RgbdFrame Renderer::render(const Eigen::Isometry3d& world_from_camera, const CameraParams& camera,
                           const Lighting& lighting, std::uint64_t frame_seed, RenderOutputs outputs) {
  const bool colour = outputs == RenderOutputs::kAll;
  context_->make_current();
  Gl& g = *gl_;
  stats_ = RenderStats{};
  const int w = camera.width, h = camera.height;
  g.ensure_framebuffer(w, h);

  // Camera matrices in double, sent as float.
  const double near = std::min(0.05, 0.5 * camera.depth_min_m), far = g.params.far_m;
  const Eigen::Matrix4d view = gl_from_camera() * world_from_camera.inverse().matrix();
  const Eigen::Matrix4d view_proj = perspective(camera, near, far) * view;
  const std::array<Plane, 6> planes = frustum_planes(view_proj);
  const Eigen::Vector3d eye = world_from_camera.translation();
  const Eigen::Matrix3d axes = world_from_camera.linear();  // columns: forward, left, up
  // Levels of detail are set for the default 224-pixel D435 view and follow
  // the pixels per radian at other sizes and fields of view.
  const double fx = intrinsics(camera).fx;
  const double lod_scale = std::max(1.0, fx / intrinsics(CameraParams{}).fx);

  // Light: direct sun dimmed by clouds, its share returned as diffuse fill.
  const Eigen::Vector3d sun = lighting.sun_direction.normalized();
  const double sun_up = std::max(0.0, sun.z());
  const double direct = sun.z() > 0 ? lighting.sun_strength * (1.0 - 0.9 * lighting.cloud_cover) : 0.0;
  const double diffuse = lighting.ambient + 0.6 * lighting.sun_strength * 0.9 * lighting.cloud_cover * sun_up;
  const Eigen::Vector3f sky = lighting.sky_colour;
  const Eigen::Vector3f grey = Eigen::Vector3f::Constant(sky.mean() * 0.5f + 0.35f);
  const float cloud = static_cast<float>(lighting.cloud_cover);
  const Eigen::Vector3f zenith = sky * (1 - cloud) + grey * cloud;
  const Eigen::Vector3f horizon = (zenith * 0.4f + Eigen::Vector3f(0.85f, 0.88f, 0.92f) * 0.6f) * (0.6f + 0.4f * cloud);
  // Fill light takes the sky's hue, half way to white.
  const Eigen::Vector3f fill_hue = (zenith / std::max(zenith.mean(), 1e-3f) + Eigen::Vector3f::Ones()) * 0.5f;
  const Eigen::Vector3f fill = fill_hue * static_cast<float>(diffuse);
  const Eigen::Vector3f bounce = Eigen::Vector3f(0.25f, 0.2f, 0.15f) * static_cast<float>(diffuse + direct * sun_up);
  const Eigen::Vector3f sun_colour = Eigen::Vector3f(1.0f, 0.97f, 0.9f) * static_cast<float>(direct);

  g.frame_instances.clear();
  const Gl::DrawList camera_draws = g.collect(planes, eye, lod_scale, -1, &stats_.instances_per_level);
  Gl::DrawList shadow_draws;
  for (int n : stats_.instances_per_level) stats_.instances_drawn += n;
  stats_.instances_culled = static_cast<int>(g.instances.size()) - stats_.instances_drawn;

  // The shadow map covers a square of ground ahead of the camera, centred on
  // a 1 m grid so that it can be kept while the camera moves within a cell.
  const bool shadows = colour && lighting.shadows && direct > 0 && sun.z() > 0.05;
  Eigen::Matrix4d light_view_proj = Eigen::Matrix4d::Identity();
  double shadow_bias = 0;
  bool draw_shadow_map = false;
  if (shadows) {
    g.ensure_shadow_map();
    Eigen::Vector3d forward(axes(0, 0), axes(1, 0), 0);
    forward = forward.norm() > 1e-6 ? forward.normalized() : Eigen::Vector3d::UnitX();
    const double half = g.params.shadow_extent_m / 2;
    const Eigen::Vector3d ahead = eye + forward * (half * 0.7);
    const Eigen::Vector2d cell(std::round(ahead.x()), std::round(ahead.y()));
    const Eigen::Vector3d centre(cell.x(), cell.y(), 0.0);  // z = 0 is the field's mean ground
    // Light frame: z towards the sun.
    const Eigen::Vector3d lz = sun;
    const Eigen::Vector3d lx = (std::abs(lz.z()) < 0.99 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX()).cross(lz).normalized();
    const Eigen::Vector3d ly = lz.cross(lx);
    Eigen::Matrix3d r;
    r.row(0) = lx.transpose();
    r.row(1) = ly.transpose();
    r.row(2) = lz.transpose();
    const double reach = 20.0;  // metres along the sun ray either side of the centre
    Eigen::Matrix4d light_view = Eigen::Matrix4d::Identity();
    light_view.topLeftCorner<3, 3>() = r;
    light_view.topRightCorner<3, 1>() = -(r * centre) - Eigen::Vector3d(0, 0, reach);
    light_view_proj = orthographic(half, 0.0, 2 * reach) * light_view;
    shadow_bias = 0.02 / (2 * reach);  // 2 cm, in depth units
    draw_shadow_map = !(g.shadow_valid && g.shadow_centre == cell && g.shadow_sun == sun);
    if (draw_shadow_map) {
      // Every caster in the box at the coarse level, whatever the camera
      // sees: the map must not depend on where in the cell the camera is.
      shadow_draws = g.collect(frustum_planes(light_view_proj), eye, lod_scale, 2, nullptr);
      g.shadow_valid = true;
      g.shadow_centre = cell;
      g.shadow_sun = sun;
    }
  }
  glBindBuffer(GL_ARRAY_BUFFER, g.instance_vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(g.frame_instances.size() * sizeof(InstanceData)),
               g.frame_instances.data(), GL_STREAM_DRAW);

  const Eigen::Matrix4f vp = to_float(view_proj), lvp = to_float(light_view_proj);
  glDisable(GL_CULL_FACE);
  glEnable(GL_DEPTH_TEST);
  if (draw_shadow_map) {
    glBindFramebuffer(GL_FRAMEBUFFER, g.shadow_fbo);
    glViewport(0, 0, g.params.shadow_map_px, g.params.shadow_map_px);
    glClear(GL_DEPTH_BUFFER_BIT);
    glDepthFunc(GL_LESS);
    glEnable(GL_POLYGON_OFFSET_FILL);
    glPolygonOffset(1.5f, 2.0f);
    glUseProgram(g.shadow);
    glUniformMatrix4fv(g.s_view_proj, 1, GL_FALSE, lvp.data());
    stats_.shadow_triangles += g.draw_list(shadow_draws, -1, /*cull=*/false, /*pipelined=*/false, stats_.draw_calls);
    glDisable(GL_POLYGON_OFFSET_FILL);
  }

  glBindFramebuffer(GL_FRAMEBUFFER, g.fbo);
  glViewport(0, 0, w, h);
  // Depth and labels only: the colour attachment is left out of the draws.
  const GLenum all_buffers[] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
  const GLenum label_buffers[] = {GL_NONE, GL_COLOR_ATTACHMENT1};
  glDrawBuffers(2, colour ? all_buffers : label_buffers);
  const GLfloat black[] = {0, 0, 0, 1};
  const GLuint sky_label[] = {static_cast<GLuint>(Label::kSky), 0, 0, 0};
  const GLfloat far_depth = 1.0f;
  if (colour) glClearBufferfv(GL_COLOR, 0, black);
  glClearBufferuiv(GL_COLOR, 1, sky_label);
  glClearBufferfv(GL_DEPTH, 0, &far_depth);
  glDepthFunc(GL_LESS);
  GLint label_uniform = g.l_label;
  if (colour) {
    label_uniform = g.u_label;
    glUseProgram(g.scene);
    glUniformMatrix4fv(g.u_view_proj, 1, GL_FALSE, vp.data());
    glUniformMatrix4fv(g.u_light_view_proj, 1, GL_FALSE, lvp.data());
    glUniform3f(g.u_sun_dir, float(sun.x()), float(sun.y()), float(sun.z()));
    glUniform3fv(g.u_sun_colour, 1, sun_colour.data());
    glUniform3fv(g.u_fill_colour, 1, fill.data());
    glUniform3fv(g.u_bounce_colour, 1, bounce.data());
    glUniform3fv(g.u_haze_colour, 1, horizon.data());
    glUniform3f(g.u_camera, float(eye.x()), float(eye.y()), float(eye.z()));
    glUniform1f(g.u_exposure, float(camera.exposure));
    glUniform1i(g.u_use_shadow, shadows ? 1 : 0);
    glUniform1f(g.u_shadow_bias, float(shadow_bias));
    glUniform1i(g.u_shadow, 0);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, g.shadow_tex);
  } else {
    glUseProgram(g.labels_only);
    glUniformMatrix4fv(g.l_view_proj, 1, GL_FALSE, vp.data());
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
  stats_.triangles += g.draw_list(camera_draws, label_uniform, /*cull=*/true, /*pipelined=*/true, stats_.draw_calls);
  glFlush();
  // The terrain's skirts face one way only: no culling for it.
  glDisable(GL_CULL_FACE);

  // Terrain: visible chunks, each at the stride its distance allows.
  g.chunk_counts.clear();
  g.chunk_offsets.clear();
  g.chunk_level.assign(g.chunks.size(), -1);
  for (std::size_t i = 0; i < g.chunks.size(); ++i) {
    const Gl::Chunk& c = g.chunks[i];
    if (!box_visible(planes, c.box)) continue;
    const double d = c.box.exteriorDistance(eye) / (g.params.terrain_lod_m * lod_scale);
    g.chunk_level[i] = d < 1 ? 0 : std::min(kTerrainLevels - 1, 1 + static_cast<int>(std::floor(std::log2(d))));
    ++stats_.terrain_chunks_drawn;
  }
  auto add_range = [&](GLsizei count, std::size_t offset) {
    if (count == 0) return;
    g.chunk_counts.push_back(count);
    g.chunk_offsets.push_back(reinterpret_cast<const void*>(offset));
    stats_.terrain_triangles += count / 3;
  };
  for (std::size_t i = 0; i < g.chunks.size(); ++i) {
    const int level = g.chunk_level[i];
    if (level < 0) continue;
    const Gl::Chunk& c = g.chunks[i];
    const auto l = std::size_t(level);
    add_range(c.count[l], c.offset[l]);
    for (std::size_t e = 0; e < 4; ++e) {
      const int n = c.neighbour[e];
      if (n < 0 || (g.chunk_level[std::size_t(n)] >= 0 && g.chunk_level[std::size_t(n)] != level)) {
        add_range(c.skirt_count[l][e], c.skirt_offset[l][e]);
      }
    }
  }
  stats_.triangles += stats_.terrain_triangles;
  if (!g.chunk_counts.empty()) {
    glUniform1ui(label_uniform, static_cast<GLuint>(Label::kSoil));
    glBindVertexArray(g.terrain_vao);
    identity_placement();
    glMultiDrawElements(GL_TRIANGLES, g.chunk_counts.data(), GL_UNSIGNED_INT, g.chunk_offsets.data(),
                        static_cast<GLsizei>(g.chunk_counts.size()));
    ++stats_.draw_calls;
  }

  // Sky where nothing was drawn: on the far plane, depth test only. Its
  // label is the clear value, so the depth-and-labels pass skips it.
  if (colour) {
    glDepthFunc(GL_LEQUAL);
    glDepthMask(GL_FALSE);
    glUseProgram(g.sky);
    const double tx = std::tan(camera.hfov_deg * kDegToRad / 2), ty = std::tan(camera.vfov_deg * kDegToRad / 2);
    const Eigen::Vector3f fwd = axes.col(0).cast<float>(), right = (-axes.col(1) * tx).cast<float>(),
                          up = (axes.col(2) * ty).cast<float>();
    const Eigen::Vector3f glow = Eigen::Vector3f(1.0f, 0.95f, 0.85f) * static_cast<float>(direct);
    glUniform3fv(g.k_forward, 1, fwd.data());
    glUniform3fv(g.k_right, 1, right.data());
    glUniform3fv(g.k_up, 1, up.data());
    glUniform3fv(g.k_zenith, 1, zenith.data());
    glUniform3fv(g.k_horizon, 1, horizon.data());
    glUniform3f(g.k_sun_dir, float(sun.x()), float(sun.y()), float(sun.z()));
    glUniform3fv(g.k_sun_glow, 1, glow.data());
    glUniform1f(g.k_exposure, float(camera.exposure));
    glBindVertexArray(g.empty_vao);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    ++stats_.draw_calls;
    glDepthMask(GL_TRUE);
  }
  glBindVertexArray(0);

  // Read back the buffers of the one framebuffer.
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
  const double lo = camera.depth_min_m, hi = camera.depth_max_m;
  for (int r = 0; r < h; ++r) {
    // GL's rows run bottom-up.
    const std::size_t src = std::size_t(h - 1 - r) * w;
    std::copy_n(g.labels.data() + src, w, frame.label.ptr<std::uint8_t>(r));
    if (colour) {
      auto* rgb = frame.rgb.ptr<std::uint8_t>(r);
      const std::uint8_t* p = g.rgba.data() + 4 * src;
      for (int c = 0; c < w; ++c) {
        rgb[3 * c] = p[4 * c];
        rgb[3 * c + 1] = p[4 * c + 1];
        rgb[3 * c + 2] = p[4 * c + 2];
      }
    }
    auto* dep = frame.depth_m.ptr<float>(r);
    for (int c = 0; c < w; ++c) {
      const double d = g.depth[src + c];
      // Window depth to distance along the optical axis (glDepthRange 0..1).
      const double z = d >= 1.0 ? 0.0 : 2 * near * far / (far + near - (2 * d - 1) * (far - near));
      dep[c] = (z >= lo && z <= hi) ? static_cast<float>(z) : 0.0f;
    }
  }
  add_depth_noise(frame.depth_m, camera, frame_seed);
  if (colour) add_rgb_noise(frame.rgb, camera, frame_seed);
  return frame;
}

}  // namespace lavender::render
