// The terrain's chunks on the CPU (src/render/terrain_chunks.h): the chunk
// grid, triangles per stride, skirts below the edges, neighbours.
#include "../../src/render/terrain_chunks.h"

#include <gtest/gtest.h>

#include "lavender/common/error.h"

namespace lavender::render {
namespace {

field::Terrain grid(int nx, int ny, float height = 0.0f) {
  field::Terrain t;
  t.nx = nx;
  t.ny = ny;
  t.cell_m = 0.1;
  t.origin_x_m = -1;
  t.origin_y_m = 2;
  t.height_m.assign(std::size_t(nx) * ny, height);
  return t;
}

TEST(TerrainChunks, SixteenCellChunksWithStridesOneToSixteen) {
  // 69 x 16 cells: four full chunks along x and a fifth of 5 cells.
  const TerrainChunks t = build_terrain_chunks(grid(70, 17));
  ASSERT_EQ(t.chunks.size(), 5u);
  const Chunk& full = t.chunks[0];
  // Two triangles per cell of the stride: 16 x 16, 8 x 8, 4 x 4, 2 x 2, 1.
  EXPECT_EQ(full.count, (std::array<int, kTerrainLevels>{3 * 512, 3 * 128, 3 * 32, 3 * 8, 3 * 2}));
  // A skirt: two triangles per segment of its edge.
  for (int e = 0; e < 4; ++e) {
    EXPECT_EQ(full.skirt_count[0][std::size_t(e)], 3 * 32) << e;
    EXPECT_EQ(full.skirt_count[4][std::size_t(e)], 3 * 2) << e;
  }
  // The last chunk, 5 cells wide: at stride 4 its columns are 64-68 and 68-69.
  const Chunk& last = t.chunks[4];
  EXPECT_EQ(last.count[0], 3 * 5 * 16 * 2);
  EXPECT_EQ(last.count[2], 3 * 2 * 4 * 2);
  EXPECT_EQ(last.skirt_count[2][0], 3 * 2 * 2);  // along x: 2 segments
  EXPECT_EQ(last.skirt_count[2][2], 3 * 4 * 2);  // along y: 4 segments
  // Ranges follow each other in the index buffer.
  EXPECT_EQ(full.offset[0], 0u);
  EXPECT_EQ(full.skirt_offset[0][0], full.count[0] * sizeof(std::uint32_t));
  EXPECT_EQ(t.geometry.indices.size() * sizeof(std::uint32_t),
            last.skirt_offset[4][3] + std::size_t(last.skirt_count[4][3]) * sizeof(std::uint32_t));
}

TEST(TerrainChunks, NeighboursAcrossEachEdgeAndBoxesWithTheirSkirts) {
  // 2 x 2 chunks: neighbours towards -y, +y, -x, +x; -1 at the border.
  const TerrainChunks t = build_terrain_chunks(grid(33, 33, 0.25f));
  ASSERT_EQ(t.chunks.size(), 4u);
  EXPECT_EQ(t.chunks[0].neighbour, (std::array<int, 4>{-1, 2, -1, 1}));
  EXPECT_EQ(t.chunks[3].neighbour, (std::array<int, 4>{1, -1, 2, -1}));
  // Chunk 1 spans cells 16-32 in x: x from -1 + 1.6 to -1 + 3.2, y from 2 to
  // 3.6; flat at 0.25, its skirts hang 2 cm below.
  const Eigen::AlignedBox3d& box = t.chunks[1].box;
  EXPECT_NEAR(box.min().x(), 0.6, 1e-12);
  EXPECT_NEAR(box.max().x(), 2.2, 1e-12);
  EXPECT_NEAR(box.min().y(), 2.0, 1e-12);
  EXPECT_NEAR(box.max().y(), 3.6, 1e-12);
  EXPECT_NEAR(box.min().z(), 0.23, 1e-7);
  EXPECT_NEAR(box.max().z(), 0.25, 1e-7);
  // The grid's vertices first, then each chunk's lowered edge copies.
  EXPECT_EQ(t.geometry.vertices.size(), 33u * 33 + 4 * 4 * 17);
  EXPECT_FLOAT_EQ(t.geometry.vertices[33 * 33].position[2], 0.23f);
}

TEST(TerrainChunks, RejectsAGridTooSmallOrUnfilled) {
  EXPECT_THROW(build_terrain_chunks(grid(1, 5)), InputError);
  field::Terrain t = grid(4, 4);
  t.height_m.pop_back();
  EXPECT_THROW(build_terrain_chunks(t), InputError);
}

}  // namespace
}  // namespace lavender::render
