// What one pass draws, chosen on the CPU: the view frustum's planes, which
// plants, weeds and terrain chunks fall inside it, the level of detail each
// is drawn at (by distance, or one fixed level for the shadow map), and the
// resulting draw lists and index ranges for the GL passes (renderer.cc).
// Private to src/render/; no GL.
// Threading: pure functions; the scratch arguments belong to the caller.
#pragma once

#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "lavender/render/camera.h"
#include "lavender/render/params.h"
#include "scene_tables.h"

namespace lavender::render {

using Plane = Eigen::Vector4d;  // n . p + d >= 0 inside, |n| = 1
using Frustum = std::array<Plane, 6>;

// The planes of a view-projection matrix's clip volume (Gribb and Hartmann).
Frustum frustum_planes(const Eigen::Matrix4d& view_proj);
bool sphere_visible(const Frustum& planes, const Eigen::Vector3d& centre, double radius);
bool box_visible(const Frustum& planes, const Eigen::AlignedBox3d& box);

// Levels of detail are set for the default 224-pixel D435 view and follow
// the pixels per radian at other sizes and fields of view (never below 1).
double lod_scale(const CameraParams& camera);

// Where the medium, coarse, far and distant levels start, in metres.
using LevelStarts = std::array<double, kLevels - 1>;
LevelStarts level_starts(const RenderParams& params, double lod_scale);
// The level of a plant at `distance_m`: the last whose start it has reached.
int plant_level(double distance_m, const LevelStarts& starts);

// A terrain chunk's stride level at `distance_m` from the eye: 0 nearer than
// lod_m, then one more per doubling of the distance, up to kTerrainLevels - 1.
int terrain_level(double distance_m, double lod_m);

struct InstancedDraw {
  int mesh = 0;            // index into SceneTables::meshes
  std::uint32_t label = 0;
  bool cull = false;
  std::size_t first = 0;   // instance index into the frame's instance buffer
  int count = 0;
};
// A baked batch's visible index ranges, as glMultiDrawElements takes them.
struct BatchDraw {
  int batch = 0;
  std::vector<int> counts;
  std::vector<const void*> offsets;  // bytes into the baked index buffer
};
// What one pass draws of the plants: instances front to back, then the
// baked batches (one entry per batch, in batch order, maybe empty).
struct DrawList {
  std::vector<InstancedDraw> instanced;
  std::vector<BatchDraw> baked;
};

// Per mesh, the (distance, instance index) pairs of a pass; reused between
// frames to avoid allocations.
using Buckets = std::vector<std::vector<std::pair<double, int>>>;

// The plants and weeds whose bounding spheres pass `planes`, each at the
// level its distance from `eye` asks for, or all at `fixed_level` when it is
// >= 0. Appends the instanced draws' attributes to `frame_instances` (each
// draw's `first` points there) and counts the instances per level into
// `level_counts` when given.
DrawList collect(const SceneTables& scene, const Frustum& planes, const Eigen::Vector3d& eye,
                 const LevelStarts& starts, int fixed_level, Buckets& buckets,
                 std::vector<InstanceData>& frame_instances, std::array<int, kLevels>* level_counts);

// The terrain's index ranges for one view, as glMultiDrawElements takes them.
struct TerrainDraw {
  std::vector<int> counts;
  std::vector<const void*> offsets;  // bytes into the terrain's index buffer
  std::int64_t triangles = 0;
  int chunks = 0;                    // chunks drawn
};

// The visible chunks, each at its terrain_level(); a chunk's skirt is drawn
// only where it can show: towards a neighbour drawn at another stride (the
// two edges then differ and leave cracks) and at the field's border; between
// chunks at the same stride the edges share their vertices and close
// exactly. `levels` is scratch: afterwards each chunk's level, -1 culled.
void collect_terrain(const TerrainChunks& terrain, const Frustum& planes, const Eigen::Vector3d& eye, double lod_m,
                     std::vector<int>& levels, TerrainDraw& out);

}  // namespace lavender::render
