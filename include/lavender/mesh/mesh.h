// Triangle meshes loaded from files with assimp (PLY, OBJ, glTF, Collada,
// STL...). Loaded meshes are immutable and shared by the renderer and the
// physics; this module is the only place the project touches assimp.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace lavender::mesh {

struct Mesh {
  std::vector<Eigen::Vector3f> positions;  // m, in the file's frame after unit scaling
  std::vector<Eigen::Vector3f> normals;    // unit, one per position
  std::vector<Eigen::Vector3f> colours;    // sRGB-encoded in [0, 1], as PLY and OBJ files hold them; one per position
  std::vector<std::uint32_t> indices;      // three per triangle
  std::string source;                      // the file it came from

  std::size_t triangle_count() const { return indices.size() / 3; }
  Eigen::AlignedBox3f bounds() const;
};

struct LoadOptions {
  float scale = 1.0f;  // applied to positions (e.g. 0.001 for a mesh in mm)
  // Used where the file has neither vertex colours nor a diffuse material colour.
  Eigen::Vector3f default_colour{0.6f, 0.6f, 0.6f};
};

// Loads every mesh of a file into one, in the file's root frame (node
// transforms applied). Throws InputError naming the file when it is missing,
// a folder, empty or unreadable (io::check_input_file), cannot be parsed, or
// holds no triangles.
Mesh load_mesh(const std::filesystem::path& file, const LoadOptions& options = {});

}  // namespace lavender::mesh
