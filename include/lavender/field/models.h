// The catalogue of plant and weed models: assets/plants/models.yaml, written
// by tools/meshgen next to the PLY files it describes. Sizes are measured
// from the fine mesh, so the generator never has to load a mesh.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "lavender/config/visit.h"
#include "lavender/field/field.h"

namespace lavender::field {

// One model as the manifest lists it.
struct ModelEntry {
  std::string name;                 // e.g. "lavender_mature_0"
  std::string kind = "lavender";    // lavender | weed
  std::string group;                // growth stage (young | mature | blooming) or weed type (grass | broadleaf)
  std::vector<std::string> lods;    // three files, fine to coarse, relative to the manifest
  std::vector<int> triangles;       // per LOD, for the record
  double height_m = 0;
  double canopy_radius_m = 0;
  double core_radius_m = 0;

  template <class V>
  void visit(V& v) {
    v("name", name);
    v("kind", kind, config::one_of({"lavender", "weed"}));
    v("group", group, config::one_of({"young", "mature", "blooming", "grass", "broadleaf"}));
    v("lods", lods);
    v("triangles", triangles);
    v("height_m", height_m, config::positive());
    v("canopy_radius_m", canopy_radius_m, config::positive());
    v("core_radius_m", core_radius_m, config::positive());
  }
  void validate(const config::Checker& c) const;
};

struct Manifest {
  std::string generator;            // the command that wrote it
  std::vector<ModelEntry> models;

  template <class V>
  void visit(V& v) {
    v("generator", generator);
    v("models", models);
  }
};

// The models loaded from `assets_dir`/plants/models.yaml, with their groups.
struct ModelCatalog {
  std::vector<Model> models;        // lods resolved to paths under assets_dir
  std::vector<std::string> groups;  // per model, as in the manifest
  std::filesystem::path assets_dir;

  // Indices of the models in a group, in manifest order.
  std::vector<int> in_group(const std::string& group) const;
};

// Throws InputError naming the manifest and key when it is missing or bad,
// or when a listed mesh file does not exist.
ModelCatalog load_models(const std::filesystem::path& assets_dir);

inline constexpr const char* kManifestPath = "plants/models.yaml";

// The assets folder a world file's fields use when none is given: an
// `assets/` holding plants/models.yaml beside the world file, or beside its
// folder (worlds/ and assets/ side by side, as shipped), else the first in
// the data folders (config/search_path.h). Throws InputError listing the
// places searched.
std::filesystem::path assets_folder_for(const std::filesystem::path& world_file);

}  // namespace lavender::field
