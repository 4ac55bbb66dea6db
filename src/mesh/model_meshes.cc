// A model's levels loaded from their files (model_meshes.h).
// Threading: reentrant.
#include "lavender/mesh/model_meshes.h"

#include "lavender/common/error.h"
#include "lavender/mesh/simplify.h"

namespace lavender::mesh {

ModelLevels load_model_levels(const std::array<std::filesystem::path, 3>& files, const LoadOptions& options,
                              const LevelRule& rule) {
  if (files[0].empty()) throw InputError("a model needs its fine level's file (only medium and coarse are made from it)");
  ModelLevels levels;
  levels[0] = std::make_shared<const Mesh>(load_mesh(files[0], options));
  for (std::size_t l = 1; l < files.size(); ++l) {
    if (!files[l].empty()) {
      levels[l] = std::make_shared<const Mesh>(load_mesh(files[l], options));
      continue;
    }
    const Mesh& finer = *levels[l - 1];
    Mesh made = simplify(finer, rule.max_triangles[l - 1], rule.max_error_m[l - 1]);
    // Nothing to take away: the finer level again, shared.
    levels[l] = made.indices.size() == finer.indices.size() ? levels[l - 1] : std::make_shared<const Mesh>(std::move(made));
  }
  return levels;
}

}  // namespace lavender::mesh
