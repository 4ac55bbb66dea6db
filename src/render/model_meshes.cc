// Kept apart from renderer.cc: it is the only part of the renderer that needs
// the mesh loader (and so assimp).
#include "lavender/render/renderer.h"

namespace lavender::render {

ModelMeshes load_model_meshes(const field::Field& field) {
  ModelMeshes meshes(field.models.size());
  for (std::size_t m = 0; m < field.models.size(); ++m) {
    for (std::size_t l = 0; l < 3; ++l) {
      const std::filesystem::path& file = field.models[m].lods[l];
      if (file.empty()) continue;  // the renderer reuses the next finer level
      meshes[m][l] = std::make_shared<const mesh::Mesh>(mesh::load_mesh(file));
    }
  }
  return meshes;
}

}  // namespace lavender::render
