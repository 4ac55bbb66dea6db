// A plant or weed model's meshes at its three levels of detail, and the
// meshes of every model a field uses, as the renderer takes them. Loading
// takes the files' paths (field::Model::lods), so this module knows nothing
// of fields. Loaded meshes are immutable and shared.
// Threading: loading is reentrant; the loaded meshes are read-only.
#pragma once

#include <array>
#include <filesystem>
#include <memory>
#include <vector>

#include "lavender/mesh/mesh.h"

namespace lavender::mesh {

// levels[l]: level l, 0 = fine, 1 = medium, 2 = coarse. A null coarser
// level means "the next finer one again" (the renderer reuses it);
// load_model_levels leaves none null, but may share one level's mesh with the
// next when simplifying takes nothing away.
using ModelLevels = std::array<std::shared_ptr<const Mesh>, 3>;

// One ModelLevels per model, indexed like field::Field::models.
using ModelMeshes = std::vector<ModelLevels>;

// How the levels a model does not bring are made from the next finer one
// (simplify.h): each keeps at most its budget of triangles (the shipped
// models' level budgets) and, within that, the simplifier stops where its
// error would pass one pixel of the default 224-pixel D435 view (87 degrees,
// focal length 118 px) at the distance where the renderer switches to the
// level (render/params.h: 1 m and 3 m), or at a quarter of the budget.
struct LevelRule {
  std::array<std::size_t, 2> max_triangles{500, 120};  // medium, coarse
  std::array<float, 2> max_error_m{1.0f / 118.0f, 3.0f / 118.0f};
};

// Loads each level's file with load_mesh and `options`. The fine level's
// file is required; an empty medium or coarse path makes that level from
// the next finer one by `rule` (mesh::simplify). Throws InputError naming
// the file (load_mesh's), or saying that the fine file is missing.
ModelLevels load_model_levels(const std::array<std::filesystem::path, 3>& files, const LoadOptions& options = {},
                              const LevelRule& rule = {});

}  // namespace lavender::mesh
