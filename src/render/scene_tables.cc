// A scene's tables, built on the CPU (scene_tables.h): meshes as vertex
// lists, the far and distant lathes, placed instances, baked levels.
// Threading: pure functions.
#include "scene_tables.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "far_mesh.h"
#include "lavender/common/error.h"
#include "lavender/perception/labels.h"

namespace lavender::render {

namespace {

// How a material draws, its texture found in (or added to) `textures`.
Look look_of(const mesh::Mesh& m, int material, std::vector<std::shared_ptr<const mesh::Texture>>& textures) {
  if (material < -1 || material >= static_cast<int>(m.materials.size())) {
    throw InputError(m.source + ": a part names material " + std::to_string(material) + " of " +
                     std::to_string(m.materials.size()));
  }
  const mesh::Material* mat = material >= 0 ? &m.materials[std::size_t(material)] : nullptr;
  if (mat == nullptr || !mat->base_colour) return {};
  const mesh::Texture& t = *mat->base_colour;
  if (t.width <= 0 || t.height <= 0 || t.rgba.size() != std::size_t(t.width) * std::size_t(t.height) * 4) {
    throw InputError(m.source + ": texture " + t.source + " has no texels or not width x height of them");
  }
  if (m.uvs.size() != m.positions.size()) {
    throw InputError(m.source + ": textured mesh has " + std::to_string(m.uvs.size()) + " uvs for " +
                     std::to_string(m.positions.size()) + " vertices");
  }
  const auto found = std::find(textures.begin(), textures.end(), mat->base_colour);
  Look look;
  look.texture = static_cast<int>(found - textures.begin());
  if (found == textures.end()) textures.push_back(mat->base_colour);
  look.style = mat->alpha_test ? PartStyle::kCutout : PartStyle::kTextured;
  look.cutoff = mat->alpha_test ? mat->alpha_cutoff : 0.0f;
  return look;
}

// The mesh's parts, which must cover its indices in order; a mesh without
// parts is one of vertex colours.
std::vector<PartTable> part_tables(const mesh::Mesh& m, std::vector<std::shared_ptr<const mesh::Texture>>& textures) {
  if (m.parts.empty()) return {{Look{}, 0, static_cast<int>(m.indices.size())}};
  const InputError uncovered(m.source + ": parts do not cover the indices in order, three per triangle");
  std::vector<PartTable> parts;
  std::size_t end = 0;
  for (const mesh::Part& part : m.parts) {
    if (part.first_index != end || part.index_count % 3 != 0 || end + part.index_count > m.indices.size()) {
      throw uncovered;
    }
    parts.push_back({look_of(m, part.material, textures), end * sizeof(std::uint32_t),
                     static_cast<int>(part.index_count)});
    end += part.index_count;
  }
  if (end != m.indices.size()) throw uncovered;
  return parts;
}

// The mesh as the GPU takes it. Normals and colours are optional in the
// files; what is missing is filled in.
MeshTable mesh_table(const mesh::Mesh& m, std::uint32_t label, bool may_cull,
                     std::vector<std::shared_ptr<const mesh::Texture>>& textures) {
  if (m.indices.empty() || m.indices.size() % 3 != 0) {
    throw InputError(m.source + ": mesh has no triangles or an index count not a multiple of 3");
  }
  for (std::uint32_t i : m.indices) {
    if (i >= m.positions.size()) throw InputError(m.source + ": mesh index " + std::to_string(i) + " out of range");
  }
  MeshTable table;
  table.parts = part_tables(m, textures);
  std::vector<Vertex>& vertices = table.geometry.vertices;
  vertices.resize(m.positions.size());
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
  const bool has_uvs = m.uvs.size() == m.positions.size();
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    const Eigen::Vector3f c = i < m.colours.size() ? m.colours[i] : Eigen::Vector3f(0.6f, 0.6f, 0.6f);
    const Eigen::Vector2f uv = has_uvs ? m.uvs[i] : Eigen::Vector2f::Zero();
    vertices[i] = {{m.positions[i].x(), m.positions[i].y(), m.positions[i].z()},
                   {normals[i].x(), normals[i].y(), normals[i].z()},
                   {decode_srgb(c.x()), decode_srgb(c.y()), decode_srgb(c.z())},
                   {uv.x(), uv.y()}};
  }
  table.geometry.indices = m.indices;
  table.triangles = static_cast<std::int64_t>(m.indices.size() / 3);
  table.label = label;
  // A cut-out's back shows through its holes.
  const bool cutouts = std::any_of(table.parts.begin(), table.parts.end(),
                                   [](const PartTable& p) { return p.look.style == PartStyle::kCutout; });
  table.cull = may_cull && !cutouts && outward_oriented(m);
  return table;
}

// Every model's five levels, and every instance placed.
void add_models(const field::Field& field, const mesh::ModelMeshes& model_meshes, SceneTables& out) {
  if (model_meshes.size() != field.models.size()) {
    throw InputError("renderer: " + std::to_string(model_meshes.size()) + " model meshes given for " +
                     std::to_string(field.models.size()) + " models in field " + field.name);
  }
  std::vector<Eigen::Vector3d> centres(field.models.size());
  std::vector<double> radii(field.models.size(), 0.0);
  for (std::size_t m = 0; m < field.models.size(); ++m) {
    ModelTable model;
    const bool lavender = field.models[m].kind == field::InstanceKind::kLavender;
    model.label = static_cast<std::uint32_t>(field.models[m].kind == field::InstanceKind::kWeed
                                                 ? perception::Label::kWeed
                                                 : perception::Label::kLavender);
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
      out.meshes.push_back(mesh_table(*mesh, model.label, lavender, out.textures));
      model.mesh[std::size_t(l)] = static_cast<int>(out.meshes.size()) - 1;
      coarsest = mesh;
    }
    const Reach reach = lavender ? Reach::kFarthest : Reach::kMean;
    const mesh::Mesh lathe_source = texture_colours(*coarsest);
    for (int l = kFirstBlobLevel; l < kLevels; ++l) {
      const int segments = kBlobSegments[std::size_t(l - kFirstBlobLevel)];
      out.meshes.push_back(mesh_table(far_mesh(lathe_source, reach, segments), model.label, true, out.textures));
      model.mesh[std::size_t(l)] = static_cast<int>(out.meshes.size()) - 1;
    }
    out.models.push_back(model);
  }
  auto add = [&](const field::Instance& in) {
    if (in.model < 0 || in.model >= static_cast<int>(out.models.size())) {
      throw InputError("renderer: instance refers to model " + std::to_string(in.model) + " of " +
                       std::to_string(out.models.size()));
    }
    PlacedInstance s;
    s.model = in.model;
    s.base = in.position;
    const Eigen::Matrix3d r = Eigen::AngleAxisd(in.yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    s.centre = in.position + r * (in.scale * centres[in.model]);
    s.radius = in.scale * radii[in.model];
    s.height = in.height_m > 0 ? in.height_m : 2 * s.radius;
    s.data = {{float(in.position.x()), float(in.position.y()), float(in.position.z()), float(in.scale)},
              {float(std::cos(in.yaw_rad)), float(std::sin(in.yaw_rad)), 0, 0},
              {in.tint.x(), in.tint.y(), in.tint.z(), 1}};
    out.instances.push_back(s);
  };
  for (const auto& p : field.plants) add(p);
  for (const auto& w : field.weeds) add(w);
}

// The coarse, far and distant levels of every instance in world space.
BakedLevels bake_levels(const SceneTables& t) {
  BakedLevels out;
  std::vector<std::vector<std::uint32_t>> batch_indices;
  out.spans.assign(t.instances.size(), {});
  // Level by level, so that the batches come in level order, as draws want.
  for (int level = kFirstBakedLevel; level < kLevels; ++level) {
    for (std::size_t i = 0; i < t.instances.size(); ++i) {
      const PlacedInstance& s = t.instances[i];
      const InstanceData& d = s.data;
      const float scale = d.position_scale[3], c = d.cos_sin[0], sn = d.cos_sin[1];
      const MeshTable& mesh = t.meshes[std::size_t(t.models[std::size_t(s.model)].mesh[std::size_t(level)])];
      // The placement of the scene shader's place(), in float as there.
      const auto base = static_cast<std::uint32_t>(out.geometry.vertices.size());
      for (Vertex v : mesh.geometry.vertices) {
        const float px = v.position[0] * scale, py = v.position[1] * scale, pz = v.position[2] * scale;
        v.position[0] = c * px - sn * py + d.position_scale[0];
        v.position[1] = sn * px + c * py + d.position_scale[1];
        v.position[2] = pz + d.position_scale[2];
        const float nx = v.normal[0], ny = v.normal[1];
        v.normal[0] = c * nx - sn * ny;
        v.normal[1] = sn * nx + c * ny;
        for (int k = 0; k < 3; ++k) v.colour[k] *= d.tint[k];
        out.geometry.vertices.push_back(v);
      }
      // A range per part, in the batch of its level, label, culling and look.
      RangeSpan& span = out.spans[i][std::size_t(level - kFirstBakedLevel)];
      span = {static_cast<std::uint32_t>(out.ranges.size()), static_cast<std::uint32_t>(mesh.parts.size())};
      for (const PartTable& part : mesh.parts) {
        const Batch key{level, mesh.label, mesh.cull, part.look};
        const auto b = static_cast<std::size_t>(std::find(out.batches.begin(), out.batches.end(), key) -
                                                out.batches.begin());
        if (b == out.batches.size()) out.batches.push_back(key), batch_indices.emplace_back();
        std::vector<std::uint32_t>& indices = batch_indices[b];
        // Offsets within the batch, until the batches are joined.
        out.ranges.push_back({static_cast<int>(b), part.count, indices.size() * sizeof(std::uint32_t)});
        const auto first = mesh.geometry.indices.begin() + static_cast<long>(part.offset / sizeof(std::uint32_t));
        for (auto k = first; k != first + part.count; ++k) indices.push_back(base + *k);
      }
    }
  }
  // One index buffer, batch after batch.
  std::vector<std::size_t> batch_start;
  for (const auto& b : batch_indices) {
    batch_start.push_back(out.geometry.indices.size() * sizeof(std::uint32_t));
    out.geometry.indices.insert(out.geometry.indices.end(), b.begin(), b.end());
  }
  for (BakedRange& r : out.ranges) r.offset += batch_start[std::size_t(r.batch)];
  return out;
}

}  // namespace

SceneTables build_scene_tables(const field::Field& field, const mesh::ModelMeshes& meshes) {
  SceneTables t;
  add_models(field, meshes, t);
  t.baked = bake_levels(t);
  t.terrain = build_terrain_chunks(field.terrain);
  return t;
}

}  // namespace lavender::render
