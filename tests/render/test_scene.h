// Small scenes built in memory for the render tests: a flat field and boxes
// as plant models, so expected pixels and depths can be worked out by hand;
// textured quads and generated textures; and a Rig, one scene with its own
// Context and View.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <memory>

#include "lavender/field/field.h"
#include "lavender/mesh/mesh.h"
#include "lavender/mesh/model_meshes.h"
#include "lavender/render/renderer.h"

namespace lavender::render::testing {

// An axis-aligned box with its base centred on the origin: 12 triangles.
inline std::shared_ptr<const mesh::Mesh> box_mesh(double half_x, double half_y, double height,
                                                  Eigen::Vector3f colour = {0.5f, 0.3f, 0.7f}) {
  auto m = std::make_shared<mesh::Mesh>();
  const float x = float(half_x), y = float(half_y), z = float(height);
  // Four vertices per face so each face has its own normal.
  auto face = [&](Eigen::Vector3f a, Eigen::Vector3f b, Eigen::Vector3f c, Eigen::Vector3f d) {
    const Eigen::Vector3f n = (b - a).cross(c - a).normalized();
    const auto base = static_cast<std::uint32_t>(m->positions.size());
    for (const auto& p : {a, b, c, d}) m->positions.push_back(p), m->normals.push_back(n), m->colours.push_back(colour);
    m->indices.insert(m->indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
  };
  face({-x, -y, 0}, {-x, y, 0}, {x, y, 0}, {x, -y, 0});  // bottom
  face({-x, -y, z}, {x, -y, z}, {x, y, z}, {-x, y, z});  // top
  face({x, -y, 0}, {x, y, 0}, {x, y, z}, {x, -y, z});    // +x
  face({-x, -y, 0}, {-x, -y, z}, {-x, y, z}, {-x, y, 0});// -x
  face({-x, y, 0}, {-x, y, z}, {x, y, z}, {x, y, 0});    // +y
  face({-x, -y, 0}, {x, -y, 0}, {x, -y, z}, {-x, -y, z});// -y
  m->source = "box";
  return m;
}

// A w x h texture whose texel (x, y) (y = 0 the top row) is rgba(x, y).
inline std::shared_ptr<const mesh::Texture> make_texture(
    int w, int h, const std::function<std::array<std::uint8_t, 4>(int, int)>& rgba) {
  auto t = std::make_shared<mesh::Texture>();
  t->width = w;
  t->height = h;
  t->source = "generated";
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const auto texel = rgba(x, y);
      t->rgba.insert(t->rgba.end(), texel.begin(), texel.end());
      t->has_transparency = t->has_transparency || texel[3] < 255;
    }
  }
  return t;
}

// `m` drawn with `texture` as one part; its vertex colours made white
// unless `keep_colours`.
inline std::shared_ptr<const mesh::Mesh> with_texture(const mesh::Mesh& m, std::shared_ptr<const mesh::Texture> texture,
                                                      bool alpha_test, bool keep_colours = false) {
  auto out = std::make_shared<mesh::Mesh>(m);
  if (!keep_colours) out->colours.assign(out->positions.size(), Eigen::Vector3f::Ones());
  mesh::Material material;
  material.name = "leaf";
  material.base_colour = std::move(texture);
  material.alpha_test = alpha_test;
  out->materials = {material};
  out->parts = {{0, static_cast<std::uint32_t>(out->indices.size()), 0}};
  return out;
}

// A vertical quad facing -x (a camera on the x axis looking along +x), y in
// [-half_width, half_width], z in [0, height], untextured but with uvs: u
// from the camera's left (+y) to its right, v from the top down.
inline mesh::Mesh facing_quad(double half_width, double height) {
  mesh::Mesh m;
  const float w = float(half_width), h = float(height);
  m.positions = {{0, w, h}, {0, -w, h}, {0, -w, 0}, {0, w, 0}};
  m.uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  m.normals.assign(4, -Eigen::Vector3f::UnitX());
  m.colours.assign(4, Eigen::Vector3f::Ones());
  m.indices = {0, 2, 1, 0, 3, 2};
  m.source = "quad";
  return m;
}

// A horizontal quad facing up at `z` over [x0, x1] x [y0, y1], uvs over it.
inline mesh::Mesh level_quad(double x0, double x1, double y0, double y1, double z) {
  mesh::Mesh m;
  const float a = float(x0), b = float(x1), c = float(y0), d = float(y1), h = float(z);
  m.positions = {{a, c, h}, {b, c, h}, {b, d, h}, {a, d, h}};
  m.uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  m.normals.assign(4, Eigen::Vector3f::UnitZ());
  m.colours.assign(4, Eigen::Vector3f::Ones());
  m.indices = {0, 1, 2, 0, 2, 3};
  m.source = "canopy";
  return m;
}

// Flat ground at z = 0 over [x0, x1] x [y0, y1], soil coloured.
inline field::Field flat_field(double x0 = -5, double x1 = 45, double y0 = -20, double y1 = 20, double cell = 0.1) {
  field::Field f;
  f.name = "flat";
  field::Terrain& t = f.terrain;
  t.origin_x_m = x0;
  t.origin_y_m = y0;
  t.cell_m = cell;
  t.nx = static_cast<int>(std::lround((x1 - x0) / cell)) + 1;
  t.ny = static_cast<int>(std::lround((y1 - y0) / cell)) + 1;
  t.height_m.assign(std::size_t(t.nx) * t.ny, 0.0f);
  t.colour.assign(t.height_m.size(), Eigen::Vector3f(0.25f, 0.16f, 0.09f));
  return f;
}

// Adds a model whose three levels are the given meshes; returns its index.
inline int add_model(field::Field& f, mesh::ModelMeshes& meshes, field::InstanceKind kind,
                     std::array<std::shared_ptr<const mesh::Mesh>, 3> lods) {
  field::Model m;
  m.name = "model_" + std::to_string(f.models.size());
  m.kind = kind;
  f.models.push_back(m);
  meshes.push_back(lods);
  return static_cast<int>(f.models.size()) - 1;
}

inline field::Instance instance(field::InstanceKind kind, int model, Eigen::Vector3d position, double yaw = 0,
                                double scale = 1) {
  field::Instance in;
  in.kind = kind;
  in.model = model;
  in.position = position;
  in.yaw_rad = yaw;
  in.scale = scale;
  return in;
}

// A Context, a Scene on it and a View of it: for tests that draw one scene.
struct Rig {
  Context context;
  Scene scene;
  View view;
  explicit Rig(const field::Field& field, const mesh::ModelMeshes& meshes = {}, const RenderParams& params = {})
      : scene(context, field, meshes, params), view(scene) {}
};

}  // namespace lavender::render::testing
