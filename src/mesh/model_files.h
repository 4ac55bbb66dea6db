// The files a model file names (material libraries, images, buffers),
// checked before assimp reads the model: assimp skips a missing one without
// an error, and the model would load untextured or not at all.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "mtl_refs.h"

namespace lavender::mesh {

// An OBJ's material libraries and their images; `obj` is the file's bytes.
// Every library must exist, and every image (relative to the OBJ's folder)
// must exist and be PNG or JPEG by its first bytes. Returns the libraries'
// materials (which of them give a diffuse colour). Each file checked is
// appended to `named` when given.
std::vector<MtlMaterial> check_obj_files(const std::filesystem::path& file, std::string_view obj,
                                         std::vector<std::filesystem::path>* named = nullptr);

// A .gltf's or .glb's buffers and images (read_gltf_refs): every external
// one must exist, a buffer hold its byteLength, an image be PNG or JPEG.
void check_gltf_files(const std::filesystem::path& file, std::string_view bytes, bool binary,
                      std::vector<std::filesystem::path>* named = nullptr);

}  // namespace lavender::mesh
