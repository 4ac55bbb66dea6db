// Frustum culling and the choice of levels (culling.h). No GL.
// Threading: pure functions; the scratch arguments are the caller's.
#include "culling.h"

#include <algorithm>
#include <cmath>

namespace lavender::render {

Frustum frustum_planes(const Eigen::Matrix4d& m) {
  Frustum planes;
  for (int i = 0; i < 3; ++i) {
    planes[2 * i] = (m.row(3) + m.row(i)).transpose();
    planes[2 * i + 1] = (m.row(3) - m.row(i)).transpose();
  }
  for (Plane& p : planes) p /= p.head<3>().norm();
  return planes;
}

bool sphere_visible(const Frustum& planes, const Eigen::Vector3d& c, double r) {
  for (const Plane& p : planes) {
    if (p.head<3>().dot(c) + p[3] < -r) return false;
  }
  return true;
}

bool box_visible(const Frustum& planes, const Eigen::AlignedBox3d& box) {
  for (const Plane& p : planes) {
    // The box corner farthest along the plane's normal.
    const Eigen::Vector3d v((p[0] >= 0 ? box.max() : box.min()).x(), (p[1] >= 0 ? box.max() : box.min()).y(),
                            (p[2] >= 0 ? box.max() : box.min()).z());
    if (p.head<3>().dot(v) + p[3] < 0) return false;
  }
  return true;
}

double lod_scale(const CameraParams& camera) {
  return std::max(1.0, intrinsics(camera).fx / intrinsics(CameraParams{}).fx);
}

LevelStarts level_starts(const RenderParams& params, double lod_scale) {
  return {params.lod_medium_m * lod_scale, params.lod_coarse_m * lod_scale, params.lod_far_m * lod_scale,
          params.lod_distant_m * lod_scale};
}

int plant_level(double distance_m, const LevelStarts& starts) {
  int level = 0;
  while (level < kLevels - 1 && distance_m >= starts[std::size_t(level)]) ++level;
  return level;
}

int terrain_level(double distance_m, double lod_m) {
  const double d = distance_m / lod_m;
  return d < 1 ? 0 : std::min(kTerrainLevels - 1, 1 + static_cast<int>(std::floor(std::log2(d))));
}

DrawList collect(const SceneTables& scene, const Frustum& planes, const Eigen::Vector3d& eye,
                 const LevelStarts& starts, int fixed_level, Buckets& buckets,
                 std::vector<InstanceData>& frame_instances, std::array<int, kLevels>* level_counts) {
  DrawList list;
  list.baked.resize(scene.baked.batches.size());
  for (std::size_t b = 0; b < list.baked.size(); ++b) list.baked[b].batch = static_cast<int>(b);
  buckets.resize(scene.meshes.size());
  for (auto& b : buckets) b.clear();
  for (std::size_t i = 0; i < scene.instances.size(); ++i) {
    const PlacedInstance& s = scene.instances[i];
    if (!sphere_visible(planes, s.centre, s.radius)) continue;
    const double d = (s.base - eye).norm();
    const int level = fixed_level >= 0 ? fixed_level : plant_level(d, starts);
    if (level_counts != nullptr) ++(*level_counts)[std::size_t(level)];
    if (level < kFirstBakedLevel) {
      const int mesh = scene.models[std::size_t(s.model)].mesh[std::size_t(level)];
      buckets[std::size_t(mesh)].emplace_back(d, static_cast<int>(i));
      continue;
    }
    // Baked ranges, one per part: each joined to the previous one of its
    // batch where they touch.
    const RangeSpan span = scene.baked.spans[i][std::size_t(level - kFirstBakedLevel)];
    for (std::uint32_t k = span.first; k < span.first + span.count; ++k) {
      const BakedRange& r = scene.baked.ranges[k];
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
  }
  // Front to back, within a draw and across draws: nearer surfaces fill the
  // depth buffer first, and llvmpipe skips shading what lies behind them.
  // The baked batches come after, the coarse level before the far one.
  std::vector<InstancedDraw> unsorted;
  std::vector<double> nearest;
  for (std::size_t m = 0; m < buckets.size(); ++m) {
    if (buckets[m].empty()) continue;
    std::sort(buckets[m].begin(), buckets[m].end());
    InstancedDraw d;
    d.mesh = static_cast<int>(m);
    d.first = frame_instances.size();
    d.count = static_cast<int>(buckets[m].size());
    d.label = scene.meshes[m].label;
    d.cull = scene.meshes[m].cull;
    for (const auto& [distance, i] : buckets[m]) frame_instances.push_back(scene.instances[std::size_t(i)].data);
    unsorted.push_back(d);
    nearest.push_back(buckets[m].front().first);
  }
  std::vector<std::size_t> order(nearest.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return nearest[a] < nearest[b]; });
  for (std::size_t i : order) list.instanced.push_back(unsorted[i]);
  return list;
}

void collect_terrain(const TerrainChunks& terrain, const Frustum& planes, const Eigen::Vector3d& eye, double lod_m,
                     std::vector<int>& levels, TerrainDraw& out) {
  out.counts.clear();
  out.offsets.clear();
  out.triangles = 0;
  out.chunks = 0;
  levels.assign(terrain.chunks.size(), -1);
  for (std::size_t i = 0; i < terrain.chunks.size(); ++i) {
    const Chunk& c = terrain.chunks[i];
    if (!box_visible(planes, c.box)) continue;
    levels[i] = terrain_level(c.box.exteriorDistance(eye), lod_m);
    ++out.chunks;
  }
  auto add_range = [&](int count, std::size_t offset) {
    if (count == 0) return;
    out.counts.push_back(count);
    out.offsets.push_back(reinterpret_cast<const void*>(offset));
    out.triangles += count / 3;
  };
  for (std::size_t i = 0; i < terrain.chunks.size(); ++i) {
    const int level = levels[i];
    if (level < 0) continue;
    const Chunk& c = terrain.chunks[i];
    const auto l = std::size_t(level);
    add_range(c.count[l], c.offset[l]);
    for (std::size_t e = 0; e < 4; ++e) {
      const int n = c.neighbour[e];
      if (n < 0 || (levels[std::size_t(n)] >= 0 && levels[std::size_t(n)] != level)) {
        add_range(c.skirt_count[l][e], c.skirt_offset[l][e]);
      }
    }
  }
}

}  // namespace lavender::render
