// Culling and level choice on the CPU (src/render/culling.h): which
// instances and terrain chunks a frustum keeps, the level boundaries, the
// draw lists and the skirts, against hand-computed expectations.
#include "../../src/render/culling.h"

#include <cmath>

#include <gtest/gtest.h>

#include "../../src/render/projection.h"
#include "test_scene.h"

namespace lavender::render {
namespace {

using testing::add_model;
using testing::box_mesh;
using testing::flat_field;
using testing::instance;

// The default camera at `eye`, looking along +x, level: its frustum.
Frustum level_frustum(const CameraParams& camera, const Eigen::Vector3d& eye) {
  Eigen::Isometry3d world_from_camera = Eigen::Isometry3d::Identity();
  world_from_camera.translation() = eye;
  return frustum_planes(perspective(camera, near_plane_m(camera), 300.0) * gl_from_camera() *
                        world_from_camera.inverse().matrix());
}

TEST(Frustum, SpheresAndBoxesAgainstTheClipBox) {
  // The identity's planes are the clip cube |x|, |y|, |z| <= 1.
  const Frustum cube = frustum_planes(Eigen::Matrix4d::Identity());
  EXPECT_TRUE(sphere_visible(cube, {0, 0, 0}, 0.1));
  EXPECT_TRUE(sphere_visible(cube, {1.05, 0, 0}, 0.1));  // pokes in
  EXPECT_FALSE(sphere_visible(cube, {1.2, 0, 0}, 0.1));
  EXPECT_FALSE(sphere_visible(cube, {0, 0, -1.11}, 0.1));
  EXPECT_TRUE(box_visible(cube, Eigen::AlignedBox3d(Eigen::Vector3d(0.9, 0.9, 0.9), Eigen::Vector3d(3, 3, 3))));
  EXPECT_FALSE(box_visible(cube, Eigen::AlignedBox3d(Eigen::Vector3d(1.1, -3, -3), Eigen::Vector3d(3, 3, 3))));
}

TEST(Frustum, TheCamerasFieldOfView) {
  // Half the horizontal field of view is 34.7 deg: 3 m ahead the edge is
  // 3 tan(34.7 deg) = 2.077 m to the side. A 0.1 m sphere at 2.0 m is inside
  // (0.064 m in from the side plane), one at 2.5 m is 0.347 m outside.
  const CameraParams camera;
  const Frustum f = level_frustum(camera, {0, 0, 0.55});
  EXPECT_TRUE(sphere_visible(f, {3, 0, 0.55}, 0.1));
  EXPECT_TRUE(sphere_visible(f, {3, 2.0, 0.55}, 0.1));
  EXPECT_TRUE(sphere_visible(f, {3, -2.0, 0.55}, 0.1));
  EXPECT_FALSE(sphere_visible(f, {3, 2.5, 0.55}, 0.1));
  EXPECT_FALSE(sphere_visible(f, {3, -2.5, 0.55}, 0.1));
  EXPECT_FALSE(sphere_visible(f, {-0.5, 0, 0.55}, 0.1));  // behind
  EXPECT_FALSE(sphere_visible(f, {301, 0, 0.55}, 0.1));   // past the far plane
}

TEST(LevelOfDetail, BoundariesAreTheStartsThemselves) {
  const LevelStarts starts = level_starts(RenderParams{}, 1.0);
  EXPECT_EQ(starts, (LevelStarts{1, 3, 7, 14}));
  EXPECT_EQ(plant_level(0.999, starts), 0);
  EXPECT_EQ(plant_level(1.0, starts), 1);  // a level starts at its distance
  EXPECT_EQ(plant_level(2.999, starts), 1);
  EXPECT_EQ(plant_level(3.0, starts), 2);
  EXPECT_EQ(plant_level(7.0, starts), 3);
  EXPECT_EQ(plant_level(13.99, starts), 3);
  EXPECT_EQ(plant_level(14.0, starts), 4);
  EXPECT_EQ(plant_level(1000, starts), 4);
  // Equal starts skip a level.
  RenderParams skip;
  skip.lod_far_m = skip.lod_distant_m = 14;
  EXPECT_EQ(plant_level(10, level_starts(skip, 1.0)), 2);
  EXPECT_EQ(plant_level(14, level_starts(skip, 1.0)), 4);
}

TEST(LevelOfDetail, DistancesFollowThePixelsPerRadian) {
  EXPECT_EQ(lod_scale(CameraParams{}), 1.0);
  CameraParams wide;
  wide.width = 640;  // same field of view: 640 / 224 = 2.857 times the pixels per radian
  EXPECT_NEAR(lod_scale(wide), 640.0 / 224.0, 1e-12);
  EXPECT_NEAR(level_starts(RenderParams{}, lod_scale(wide))[0], 2.857, 1e-3);
  CameraParams small;
  small.width = 112;  // coarser pixels never bring the levels nearer
  EXPECT_EQ(lod_scale(small), 1.0);
}

TEST(LevelOfDetail, TerrainStridesDoubleWithDistance) {
  // terrain_lod_m 0.75: stride 1 nearer than 0.75 m, 2 to 1.5 m, 4 to 3 m,
  // 8 to 6 m, 16 beyond.
  EXPECT_EQ(terrain_level(0.0, 0.75), 0);
  EXPECT_EQ(terrain_level(0.749, 0.75), 0);
  EXPECT_EQ(terrain_level(0.75, 0.75), 1);
  EXPECT_EQ(terrain_level(1.49, 0.75), 1);
  EXPECT_EQ(terrain_level(1.5, 0.75), 2);
  EXPECT_EQ(terrain_level(3.0, 0.75), 3);
  EXPECT_EQ(terrain_level(5.99, 0.75), 3);
  EXPECT_EQ(terrain_level(6.0, 0.75), 4);
  EXPECT_EQ(terrain_level(500, 0.75), 4);
}

// Lavender boxes on the x axis, the camera at the origin 0.55 m up, looking along +x.
struct Row {
  field::Field field = flat_field(-5, 30, -5, 5, 0.5);
  mesh::ModelMeshes meshes;
  SceneTables tables;
  explicit Row(const std::vector<double>& xs) {
    const int model =
        add_model(field, meshes, field::InstanceKind::kLavender, {box_mesh(0.2, 0.2, 0.5), nullptr, nullptr});
    for (double x : xs) field.plants.push_back(instance(field::InstanceKind::kLavender, model, {x, 0, 0}));
    tables = build_scene_tables(field, meshes);
  }
};

TEST(Collect, KeepsWhatTheFrustumSeesAtItsLevel) {
  // Ahead at 0.5, 2, 5, 10 and 20 m, one behind, one far to the side.
  Row row({0.5, 2, 5, 10, 20, -3});
  row.field.plants.push_back(instance(field::InstanceKind::kLavender, 0, {4, 8, 0}));
  row.tables = build_scene_tables(row.field, row.meshes);
  const Eigen::Vector3d eye(0, 0, 0.55);
  Buckets buckets;
  std::vector<InstanceData> frame_instances;
  std::array<int, kLevels> per_level{};
  const DrawList list = collect(row.tables, level_frustum(CameraParams{}, eye), eye, level_starts(RenderParams{}, 1),
                                -1, buckets, frame_instances, &per_level);
  EXPECT_EQ(per_level, (std::array<int, kLevels>{1, 1, 1, 1, 1}));
  // Fine and medium are instanced (the same box: level 1 reuses level 0's
  // mesh), nearest first; the other three levels come from baked batches.
  ASSERT_EQ(list.instanced.size(), 1u);
  EXPECT_EQ(list.instanced[0].mesh, row.tables.models[0].mesh[0]);
  EXPECT_EQ(list.instanced[0].count, 2);
  ASSERT_EQ(frame_instances.size(), 2u);
  EXPECT_EQ(frame_instances[0].position_scale[0], 0.5f);  // front to back
  EXPECT_EQ(frame_instances[1].position_scale[0], 2.0f);
  ASSERT_EQ(list.baked.size(), row.tables.baked.batches.size());
  int ranges = 0;
  for (const BatchDraw& b : list.baked) {
    const int level = row.tables.baked.batches[std::size_t(b.batch)].level;
    ranges += static_cast<int>(b.counts.size());
    if (b.counts.empty()) continue;
    // One plant per level: the coarse box, the 15- and the 9-triangle lathes.
    ASSERT_EQ(b.counts.size(), 1u);
    EXPECT_EQ(b.counts[0], level == kCoarseLevel ? 36 : level == 3 ? 45 : 27) << level;
  }
  EXPECT_EQ(ranges, 3);
}

TEST(Collect, NeighboursInABatchMergeIntoOneRange) {
  // The shadow map's pass: every plant at the coarse level. Consecutive
  // plants in one batch are consecutive index ranges: one multi-draw range.
  Row row({3, 4, 5, 6});
  const Eigen::Vector3d eye(0, 0, 0.55);
  Buckets buckets;
  std::vector<InstanceData> frame_instances;
  const DrawList list = collect(row.tables, frustum_planes(orthographic(100, -100, 100)), eye,
                                level_starts(RenderParams{}, 1), kCoarseLevel, buckets, frame_instances, nullptr);
  EXPECT_TRUE(list.instanced.empty());
  EXPECT_TRUE(frame_instances.empty());
  std::size_t drawn = 0;
  for (const BatchDraw& b : list.baked) {
    if (b.counts.empty()) continue;
    ++drawn;
    ASSERT_EQ(b.counts.size(), 1u);
    EXPECT_EQ(b.counts[0], 4 * 36);
    EXPECT_EQ(row.tables.baked.batches[std::size_t(b.batch)].level, kCoarseLevel);
  }
  EXPECT_EQ(drawn, 1u);
}

// Four chunks in a row along x (64 x 16 cells of 0.1 m), flat at z = 0.
TerrainChunks four_chunks() {
  field::Terrain t;
  t.nx = 65;
  t.ny = 17;
  t.cell_m = 0.1;
  t.height_m.assign(std::size_t(t.nx) * t.ny, 0.0f);
  return build_terrain_chunks(t);
}

TEST(CollectTerrain, LevelsByDistanceAndSkirtsOnlyWhereStridesDiffer) {
  // The eye 0.5 m before the first chunk, 0.5 m up, over its middle: the
  // chunks' boxes (1.6 m each) are 0.707, 2.159, 3.733 and 5.324 m away; at
  // 0.75 m that is strides 1, 4, 8, 8 (levels 0, 2, 3, 3).
  const TerrainChunks terrain = four_chunks();
  ASSERT_EQ(terrain.chunks.size(), 4u);
  std::vector<int> levels;
  TerrainDraw draw;
  collect_terrain(terrain, frustum_planes(orthographic(100, -100, 100)), {-0.5, 0.8, 0.5}, 0.75, levels, draw);
  EXPECT_EQ(levels, (std::vector<int>{0, 2, 3, 3}));
  EXPECT_EQ(draw.chunks, 4);
  // Surfaces: 16 x 16 cells x 2 = 512 triangles at stride 1, 32 at 4, 8 at 8.
  // Skirts, 2 triangles per segment of an edge (16, 4, 2 segments): all four
  // of chunk 0 and chunk 1 (the border, or a neighbour at another stride);
  // chunks 2 and 3 skip the edge between them.
  EXPECT_EQ(draw.counts.size(), 4u + 4 + 4 + 3 + 3);
  EXPECT_EQ(draw.triangles, (512 + 4 * 32) + (32 + 4 * 8) + (8 + 3 * 4) + (8 + 3 * 4));
}

TEST(CollectTerrain, ChunksBehindTheCameraAreCulled) {
  // Standing at x = 3.3 and looking along +x: chunks 0 and 1 (x <= 3.2) are
  // behind; 2 (under the eye, 0.5 m away) and 3 (1.58 m) are drawn at
  // strides 1 and 4.
  const TerrainChunks terrain = four_chunks();
  const Eigen::Vector3d eye(3.3, 0.8, 0.5);
  std::vector<int> levels;
  TerrainDraw draw;
  collect_terrain(terrain, level_frustum(CameraParams{}, eye), eye, 0.75, levels, draw);
  EXPECT_EQ(levels, (std::vector<int>{-1, -1, 0, 2}));
  EXPECT_EQ(draw.chunks, 2);
  // Chunk 2 towards culled chunk 1: no skirt there (nothing drawn to crack against).
  EXPECT_EQ(draw.triangles, (512 + 3 * 32) + (32 + 4 * 8));
}

}  // namespace
}  // namespace lavender::render
