// A model's levels loaded from their files (model_meshes.h).
// Threading: reentrant.
#include "lavender/mesh/model_meshes.h"

namespace lavender::mesh {

ModelLevels load_model_levels(const std::array<std::filesystem::path, 3>& files) {
  ModelLevels levels;
  for (std::size_t l = 0; l < files.size(); ++l) {
    if (!files[l].empty()) levels[l] = std::make_shared<const Mesh>(load_mesh(files[l]));
  }
  return levels;
}

}  // namespace lavender::mesh
