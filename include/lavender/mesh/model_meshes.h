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
// level means "the next finer one again" (the renderer reuses it).
using ModelLevels = std::array<std::shared_ptr<const Mesh>, 3>;

// One ModelLevels per model, indexed like field::Field::models.
using ModelMeshes = std::vector<ModelLevels>;

// Loads each level's file with load_mesh; an empty path leaves that level
// null. Throws InputError naming the file (load_mesh's).
ModelLevels load_model_levels(const std::array<std::filesystem::path, 3>& files);

}  // namespace lavender::mesh
