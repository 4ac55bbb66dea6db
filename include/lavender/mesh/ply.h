// Writes a Mesh as binary little-endian PLY with 8-bit vertex colours (and
// normals when the mesh has them): the format of the project's own plant assets (compact, and
// read by assimp faster than OBJ). Reading goes through load_mesh (assimp).
#pragma once

#include <filesystem>
#include <string>

#include "lavender/mesh/mesh.h"

namespace lavender::mesh {

// The file's bytes; `comment` lands in the header (e.g. how it was made).
std::string encode_ply(const Mesh& mesh, const std::string& comment = "");

// Writes atomically. Throws std::runtime_error naming the file on failure.
void write_ply(const std::filesystem::path& file, const Mesh& mesh, const std::string& comment = "");

}  // namespace lavender::mesh
