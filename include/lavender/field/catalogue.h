// Catalogues of plant and weed models: YAML files that list mesh files (OBJ
// with its MTL and images, glTF 2.0, Collada, PLY, STL: whatever mesh.h
// loads), each with its kind (crop or weed: the label its pixels get), its
// group (a growth stage, a weed type), its unit and up axis, and its sizes
// and collision core, stated or measured from the mesh. A world names one
// for its crop (`plants.catalogue`) and one for its weeds
// (`weeds.catalogue`); the shipped one, assets/plants/models.yaml, is written
// by tools/meshgen in the same format. docs/catalogue.md is the reference.
//
// Threading: reentrant; a loaded catalogue is a plain value.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "lavender/config/visit.h"
#include "lavender/field/field.h"
#include "lavender/field/spec.h"
#include "lavender/mesh/model_meshes.h"

namespace lavender::field {

// The collision core: a cylinder on the ground at the model's origin. A zero
// radius is derived from the mesh (catalogue.md: the base's reach); a zero
// height is the model's.
struct CoreSpec {
  double radius_m = 0;
  double height_m = 0;

  template <class V>
  void visit(V& v) {
    v("radius_m", radius_m, config::non_negative());
    v("height_m", height_m, config::non_negative());
  }
};

// One model as a catalogue lists it.
struct CatalogueEntry {
  std::string name;                // unique in the catalogue
  std::string kind;                // crop | weed
  std::string group;               // free: e.g. young, mature, grass
  std::string mesh;                // the fine mesh file, relative to the catalogue (or the data folders)
  std::vector<std::string> lods;   // none (made at load time) or the medium and coarse files
  double scale = 1;                // metres per file unit: 0.01 for a file in cm
  std::string up = "z";            // the file's up axis: z | y (glTF's)
  std::string origin = "file";     // file: the file's origin stands on the ground; base: the mesh's footprint centre and lowest point do
  double height_m = 0;             // 0: measured from the fine mesh (its top above the origin)
  double canopy_radius_m = 0;      // 0: measured (the widest horizontal reach from the origin)
  CoreSpec core;

  template <class V>
  void visit(V& v) {
    v("name", name);
    v("kind", kind, config::one_of({"crop", "weed"}));
    v("group", group);
    v("mesh", mesh);
    v("lods", lods);
    v("scale", scale, config::positive());
    v("up", up, config::one_of({"z", "y"}));
    v("origin", origin, config::one_of({"file", "base"}));
    v("height_m", height_m, config::non_negative());
    v("canopy_radius_m", canopy_radius_m, config::non_negative());
    v("core", core);
  }
  void validate(const config::Checker& c) const;
};

struct CatalogueFile {
  std::string description;
  std::vector<CatalogueEntry> models;

  template <class V>
  void visit(V& v) {
    v("description", description);
    v("models", models);
  }
  void validate(const config::Checker& c) const;  // names unique, at least one model
};

// The budget of a model's mesh files, each level: a model past it is
// refused (the renderer draws every near plant's fine mesh: 20,000
// triangles is ten shipped plants).
inline constexpr std::size_t kMaxModelTriangles = 20000;
// A model whose height is outside this range is in the wrong unit (a 40 m
// plant is a file in cm read as m; a 4 mm one, in m read as mm).
inline constexpr double kMinModelHeightM = 0.02;
inline constexpr double kMaxModelHeightM = 6.0;

// Models ready for the generator: every path resolved, every size known.
struct ModelCatalog {
  std::vector<Model> models;        // in the order the catalogues list them
  std::vector<std::string> files;   // the catalogue files, for messages and provenance

  // Indices of the models of `kind` in `group` ("": any group), in order.
  std::vector<int> find(InstanceKind kind, const std::string& group = "") const;
  // The index of the model named `name`, or -1.
  int index_of(const std::string& name) const;
};

// Reads a catalogue file: its keys checked, its mesh files found, the sizes
// it does not state measured from the fine mesh (loaded with its scale, up
// axis and origin). Throws InputError "file: models[i].key: rule, got value"
// for a bad key, a missing mesh file, or a mesh that does not load.
ModelCatalog read_catalogue(const std::filesystem::path& file);

// Every level of every model, loaded with its materials (the MTL and images
// an OBJ names, the buffers and images of a glTF, each present and PNG or
// JPEG) and the levels a model does not bring made (mesh::LevelRule), in
// the models' order: a Field's meshes as the renderer takes them. Throws
// InputError naming the catalogue, the model and the file.
mesh::ModelMeshes load_model_meshes(const std::vector<Model>& models);

// Everything read_catalogue does not: the models' meshes loaded
// (load_model_meshes), a level past kMaxModelTriangles and a model whose
// height says it is in the wrong unit refused. For the check before any
// run; returns the meshes, for a caller that renders the catalogue's field.
mesh::ModelMeshes check_catalogue_meshes(const ModelCatalog& catalogue);

// The models a world's fields are made from: the crop models of its
// plants.catalogue, then the weed models of its weeds.catalogue (each the
// shipped catalogue when not set, found as assets_folder_for says; relative
// paths are found from the world file's folder, then the data folders;
// `assets_dir`, when given, holds the shipped one instead). A shipped
// world's list is the shipped catalogue's, in its order. Checks that what
// the world plants is there (plants.growth_stage, plants.models,
// weeds.models). Throws InputError naming the world file and key.
ModelCatalog catalogue_for_world(const WorldSpec& spec, const std::filesystem::path& world_file,
                                 const std::filesystem::path& assets_dir = {});

// A file a field's models are read from, with its role in a run's
// provenance: "plant catalogue", "plant mesh", or "plant material" (what a
// mesh names: MTL files, images, glTF buffers).
struct ModelInput {
  std::string role;
  std::filesystem::path file;
};

// Every file the catalogues' models read, each once: the catalogues, then
// the meshes and what they name, in path order.
std::vector<ModelInput> catalogue_inputs(const ModelCatalog& catalogue);

inline constexpr const char* kShippedCatalogue = "plants/models.yaml";

// The assets folder a world file's fields use when none is given: an
// `assets/` holding plants/models.yaml beside the world file, or beside its
// folder (worlds/ and assets/ side by side, as shipped), else the first in
// the data folders (config/search_path.h). Throws InputError listing the
// places searched.
std::filesystem::path assets_folder_for(const std::filesystem::path& world_file);

}  // namespace lavender::field
