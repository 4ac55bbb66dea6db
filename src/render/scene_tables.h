// What a scene holds on the CPU: each model's meshes at five levels of
// detail (the model's three and the renderer's far and distant lathes) as
// vertex lists, every plant and weed placed, the coarse, far and distant
// levels baked into world space, and the terrain's chunks. Scene uploads the
// geometry once and keeps the rest for culling (culling.h) every frame.
// Private to src/render/; no GL.
// Threading: built once, then read-only.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "lavender/field/field.h"
#include "lavender/mesh/model_meshes.h"
#include "terrain_chunks.h"
#include "vertex.h"

namespace lavender::render {

inline constexpr int kLevels = 5;          // plant levels: fine, medium, coarse, far, distant
inline constexpr int kFirstBlobLevel = 3;  // far and distant: lathes made here (far_mesh.h) ...
inline constexpr std::array<int, 2> kBlobSegments = {5, 3};  // ... with these many segments
inline constexpr int kCoarseLevel = 2;     // the shadow map draws every caster at this level
inline constexpr int kFirstBakedLevel = kCoarseLevel;  // coarse, far and distant: drawn from baked geometry
inline constexpr int kBakedLevels = kLevels - kFirstBakedLevel;

// How a part of a mesh is drawn: vertex colours only; times a base-colour
// texture; or times a texture whose texels below a cutoff are not drawn
// (leaf cut-outs). Each pass has a program per style (gl_objects.h).
enum class PartStyle { kColours, kTextured, kCutout };
inline constexpr int kPartStyles = 3;

// What a run of a mesh's triangles is drawn with.
struct Look {
  PartStyle style = PartStyle::kColours;
  int texture = -1;            // index into SceneTables::textures; -1 with kColours
  float cutoff = 0;            // kCutout: alpha below this is not drawn
  bool operator==(const Look&) const = default;
};

// A run of a mesh's indices drawn with one look.
struct PartTable {
  Look look;
  std::size_t offset = 0;      // bytes into the mesh's index buffer
  int count = 0;               // indices
};

// One mesh as uploaded: vertices in the model's frame, colours linear.
struct MeshTable {
  Geometry geometry;           // emptied once uploaded
  std::vector<PartTable> parts;  // cover the indices in order; one for a mesh without textures
  std::int64_t triangles = 0;
  std::uint32_t label = 0;     // a perception::Label: the model's
  bool cull = false;           // back faces skipped: closed and outward (far_mesh.h), no cut-outs
};

struct ModelTable {
  std::array<int, kLevels> mesh{};  // index into SceneTables::meshes per level
  std::uint32_t label = 0;
};

// A plant or weed, placed.
struct PlacedInstance {
  int model = 0;
  Eigen::Vector3d base;    // for the level-of-detail distance
  Eigen::Vector3d centre;  // bounding sphere of every level
  double radius = 0;
  double height = 0;
  InstanceData data;       // as the instanced draws take it
};

// Plants at the coarse, far and distant levels are many and each covers a
// few pixels. Their meshes are baked into world space, one batch per level,
// label and culling (batches in level order), each instance a range of its
// batch's indices in instance order; a frame draws the visible ranges with
// one multi-draw per batch, neighbours in a row merged into one range: 47
// ranges instead of 296 instances for the far plants of the benchmark's
// view. On llvmpipe this costs the same as instancing (the cost is per
// triangle); it separates the near draws from the far ones for the frame's
// flush, and GPU drivers prefer few draws.
struct Batch {
  int level = kFirstBakedLevel;
  std::uint32_t label = 0;
  bool cull = false;
  Look look;
  bool operator==(const Batch&) const = default;
};
struct BakedRange {
  int batch = -1;
  int count = 0;           // indices
  std::size_t offset = 0;  // bytes into the baked index buffer
};
// An instance's ranges at one level: one per part of its mesh.
struct RangeSpan {
  std::uint32_t first = 0;  // into BakedLevels::ranges
  std::uint32_t count = 0;
};
struct BakedLevels {
  Geometry geometry;  // every batch's, batch after batch; emptied once uploaded
  std::vector<Batch> batches;
  std::vector<BakedRange> ranges;
  std::vector<std::array<RangeSpan, kBakedLevels>> spans;  // per instance, per baked level
};

struct SceneTables {
  // Every distinct base-colour texture of the meshes; released once uploaded.
  std::vector<std::shared_ptr<const mesh::Texture>> textures;
  std::vector<MeshTable> meshes;
  std::vector<ModelTable> models;         // like Field::models
  std::vector<PlacedInstance> instances;  // Field::plants, then Field::weeds
  BakedLevels baked;
  TerrainChunks terrain;
};

// Throws InputError when `meshes` does not match field.models, a model has
// no fine mesh, a mesh has no triangles or an index out of range, its parts
// do not cover its indices in order or name a material it lacks, a
// textured mesh lacks a uv per vertex or a texture its texels, an instance
// names a model that does not exist, or the terrain grid is bad.
SceneTables build_scene_tables(const field::Field& field, const mesh::ModelMeshes& meshes);

}  // namespace lavender::render
