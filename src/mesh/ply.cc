#include "lavender/mesh/ply.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>

#include "lavender/io/files.h"

namespace lavender::mesh {
namespace {

static_assert(std::endian::native == std::endian::little, "PLY output assumes a little-endian host");

template <class T>
void put(std::string& out, T value) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  out.append(bytes, sizeof(T));
}

std::uint8_t to_byte(float c) { return static_cast<std::uint8_t>(std::lround(std::clamp(c, 0.0f, 1.0f) * 255.0f)); }

}  // namespace

std::string encode_ply(const Mesh& mesh, const std::string& comment) {
  std::string out = "ply\nformat binary_little_endian 1.0\n";
  if (!comment.empty()) out += "comment " + comment + "\n";
  out += "element vertex " + std::to_string(mesh.positions.size()) + "\n";
  // Normals are optional: assimp computes smooth ones on load, and leaving
  // them out makes the file 40 % smaller.
  const bool normals = !mesh.normals.empty() && mesh.normals.size() == mesh.positions.size();
  out += "property float x\nproperty float y\nproperty float z\n";
  if (normals) out += "property float nx\nproperty float ny\nproperty float nz\n";
  out += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  out += "element face " + std::to_string(mesh.triangle_count()) + "\n";
  out += "property list uchar uint vertex_indices\nend_header\n";
  for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
    for (int k = 0; k < 3; ++k) put(out, mesh.positions[i][k]);
    if (normals) {
      for (int k = 0; k < 3; ++k) put(out, mesh.normals[i][k]);
    }
    const Eigen::Vector3f c = i < mesh.colours.size() ? mesh.colours[i] : Eigen::Vector3f(0.6f, 0.6f, 0.6f);
    for (int k = 0; k < 3; ++k) put(out, to_byte(c[k]));
  }
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
    put(out, std::uint8_t{3});
    for (int k = 0; k < 3; ++k) put(out, mesh.indices[3 * t + k]);
  }
  return out;
}

void write_ply(const std::filesystem::path& file, const Mesh& mesh, const std::string& comment) {
  io::write_file_atomic(file, encode_ply(mesh, comment));
}

}  // namespace lavender::mesh
