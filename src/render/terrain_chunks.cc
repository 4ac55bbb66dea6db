// The terrain's chunks with their strides and skirts (terrain_chunks.h).
// Threading: pure functions.
#include "terrain_chunks.h"

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "lavender/common/error.h"

namespace lavender::render {

TerrainChunks build_terrain_chunks(const field::Terrain& t) {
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
  TerrainChunks out;
  std::vector<Vertex>& vertices = out.geometry.vertices;
  std::vector<std::uint32_t>& indices = out.geometry.indices;
  vertices.resize(std::size_t(t.nx) * t.ny);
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
                     {decode_srgb(c.x()), decode_srgb(c.y()), decode_srgb(c.z())},
                     {0, 0}};
    }
  }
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
        chunk.count[level] = static_cast<int>(indices.size() - chunk.offset[level] / sizeof(std::uint32_t));
        for (int e = 0; e < 4; ++e) {
          const std::size_t start = indices.size();
          if (e == 0) skirt_strip(xs, true, y0, low_bottom, x0);
          if (e == 1) skirt_strip(xs, true, y1, low_top, x0);
          if (e == 2) skirt_strip(ys, false, x0, low_left, y0);
          if (e == 3) skirt_strip(ys, false, x1, low_right, y0);
          chunk.skirt_offset[level][e] = start * sizeof(std::uint32_t);
          chunk.skirt_count[level][e] = static_cast<int>(indices.size() - start);
        }
      }
      out.chunks.push_back(chunk);
    }
  }
  // Chunks run along x, then y: neighbours across the four edges.
  const int ncx = (t.nx - 2) / kChunkCells + 1, ncy = (t.ny - 2) / kChunkCells + 1;
  if (out.chunks.size() != std::size_t(ncx) * ncy) throw std::logic_error("renderer: terrain chunk grid miscounted");
  for (int j = 0; j < ncy; ++j) {
    for (int i = 0; i < ncx; ++i) {
      Chunk& c = out.chunks[std::size_t(j) * ncx + i];
      c.neighbour = {j > 0 ? (j - 1) * ncx + i : -1, j + 1 < ncy ? (j + 1) * ncx + i : -1,
                     i > 0 ? j * ncx + i - 1 : -1, i + 1 < ncx ? j * ncx + i + 1 : -1};
    }
  }
  return out;
}

}  // namespace lavender::render
