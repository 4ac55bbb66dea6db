#include "lavender/mesh/simplify.h"

#include <limits>
#include <numeric>

#include <meshoptimizer.h>

namespace lavender::mesh {
namespace {

struct PartIndices {
  std::vector<std::uint32_t> indices;
  int material = -1;
  std::size_t target = 0;  // indices: the part's share of the budget
  std::size_t floor = 0;   // indices: its share of the least a level keeps
};

// The parts' index lists; a mesh without parts is one part.
std::vector<PartIndices> split_parts(const Mesh& mesh) {
  if (mesh.parts.empty()) return {{mesh.indices, -1, 0, 0}};
  std::vector<PartIndices> parts;
  for (const Part& part : mesh.parts) {
    const auto from = mesh.indices.begin() + part.first_index;
    parts.push_back({{from, from + part.index_count}, part.material, 0, 0});
  }
  return parts;
}

std::size_t index_count(const std::vector<PartIndices>& parts) {
  return std::accumulate(parts.begin(), parts.end(), std::size_t{0},
                         [](std::size_t n, const PartIndices& p) { return n + p.indices.size(); });
}

// One pass of `simplifier` (out, part) -> index count over every part with
// more indices than its `least` (target or floor).
template <class Simplifier>
void simplify_parts(std::vector<PartIndices>& parts, Simplifier&& simplifier, std::size_t PartIndices::*least) {
  for (PartIndices& part : parts) {
    if (part.indices.size() <= part.*least) continue;
    std::vector<std::uint32_t> out(part.indices.size());
    out.resize(simplifier(out.data(), part));
    part.indices = std::move(out);
  }
}

// The mesh of the parts' indices, with only the vertices they use, in the order of first use.
Mesh compact(const Mesh& mesh, const std::vector<PartIndices>& parts) {
  Mesh out;
  out.source = mesh.source;
  out.materials = mesh.materials;
  std::vector<std::uint32_t> remap(mesh.positions.size(), std::numeric_limits<std::uint32_t>::max());
  for (const PartIndices& part : parts) {
    if (part.indices.empty()) continue;
    if (!mesh.parts.empty()) {
      out.parts.push_back({static_cast<std::uint32_t>(out.indices.size()),
                           static_cast<std::uint32_t>(part.indices.size()), part.material});
    }
    for (const std::uint32_t i : part.indices) {
      if (remap[i] == std::numeric_limits<std::uint32_t>::max()) {
        remap[i] = static_cast<std::uint32_t>(out.positions.size());
        out.positions.push_back(mesh.positions[i]);
        out.normals.push_back(mesh.normals[i]);
        out.colours.push_back(mesh.colours[i]);
        if (!mesh.uvs.empty()) out.uvs.push_back(mesh.uvs[i]);
      }
      out.indices.push_back(remap[i]);
    }
  }
  return out;
}

}  // namespace

Mesh simplify(const Mesh& mesh, std::size_t max_triangles, float max_error_m) {
  std::vector<PartIndices> parts = split_parts(mesh);
  const std::size_t total = mesh.triangle_count();
  // Each part's share of the budget, rounded down: the shares stay within
  // it; and of a quarter of it, which the error bound alone never goes
  // below: thin blades and leaves collapse into lines within any error
  // bound (meshopt's error is a distance, blind to the area lost).
  for (PartIndices& part : parts) {
    const std::size_t triangles = part.indices.size() / 3;
    part.target = total == 0 ? 0 : 3 * (triangles * std::min(max_triangles, total) / total);
    part.floor = total == 0 ? 0 : 3 * std::max<std::size_t>(1, triangles * std::min(max_triangles / 4, total) / total);
  }
  const float* positions = mesh.positions.empty() ? nullptr : mesh.positions.front().data();
  const std::size_t count = mesh.positions.size(), stride = sizeof(Eigen::Vector3f);
  static_assert(sizeof(Eigen::Vector3f) == 3 * sizeof(float));
  // meshopt's error is relative to the mesh's extent.
  const float scale = count == 0 ? 1.0f : meshopt_simplifyScale(positions, count, stride);
  const float relative_error = scale > 0 ? max_error_m / scale : 0.0f;
  const auto edge_collapse = [&](float error, bool to_budget) {
    return [&, error, to_budget](std::uint32_t* out, const PartIndices& part) {
      return meshopt_simplify(out, part.indices.data(), part.indices.size(), positions, count, stride,
                              to_budget ? part.target : part.floor, error, 0, nullptr);
    };
  };
  // As far as the error bound allows, down to the floor; then, where that
  // is above the budget, down to it whatever the error.
  simplify_parts(parts, edge_collapse(relative_error, false), &PartIndices::floor);
  if (index_count(parts) > 3 * max_triangles) {
    simplify_parts(parts, edge_collapse(std::numeric_limits<float>::max(), true), &PartIndices::target);
  }
  if (index_count(parts) > 3 * max_triangles) {
    simplify_parts(parts, [&](std::uint32_t* out, const PartIndices& part) {
      return meshopt_simplifySloppy(out, part.indices.data(), part.indices.size(), positions, count, stride,
                                    part.target, std::numeric_limits<float>::max(), nullptr);
    }, &PartIndices::target);
  }
  return compact(mesh, parts);
}

}  // namespace lavender::mesh
