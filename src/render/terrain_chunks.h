// The terrain as the renderer draws it: square chunks of the height grid,
// each with index ranges at five strides (levels of detail) and, per stride,
// four skirts that hang below its edges and hide the cracks towards a
// neighbour drawn at another stride. Built once per scene on the CPU;
// culling.h picks the levels and skirts per frame.
// Private to src/render/; no GL.
// Threading: pure functions and plain data.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include <Eigen/Geometry>

#include "lavender/field/field.h"
#include "vertex.h"

namespace lavender::render {

inline constexpr int kChunkCells = 16;    // chunk side, in cells
inline constexpr int kTerrainLevels = 5;  // strides 1, 2, 4, 8, 16

// A chunk's index ranges per level: its surface, then its four skirts
// (towards -y, +y, -x, +x). Offsets are bytes into the terrain's index
// buffer, as GL takes them.
struct Chunk {
  Eigen::AlignedBox3d box;  // the surface and its skirts
  std::array<int, kTerrainLevels> count{};
  std::array<std::size_t, kTerrainLevels> offset{};
  std::array<std::array<int, 4>, kTerrainLevels> skirt_count{};
  std::array<std::array<std::size_t, 4>, kTerrainLevels> skirt_offset{};
  std::array<int, 4> neighbour{-1, -1, -1, -1};  // chunk index across each skirt's edge, -1 at the border
};

struct TerrainChunks {
  Geometry geometry;          // every chunk's vertices and indices; emptied once uploaded
  std::vector<Chunk> chunks;  // along x, then y
};

// Chunks of kChunkCells x kChunkCells cells (fewer at the far edges), with
// vertex normals from central differences and a soil brown where the field
// gives no colour. Throws InputError on a grid smaller than 2 x 2 or heights
// that do not fill it.
TerrainChunks build_terrain_chunks(const field::Terrain& terrain);

}  // namespace lavender::render
