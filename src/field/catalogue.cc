// Catalogues (catalogue.h): reading, measuring, checking, and the models a
// world's fields use. Threading: reentrant.
#include "lavender/field/catalogue.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

#include "lavender/common/error.h"
#include "lavender/config/document.h"
#include "lavender/config/search_path.h"
#include "lavender/mesh/model_meshes.h"

namespace lavender::field {
namespace {

std::string model_at(std::size_t i) { return "models[" + std::to_string(i) + "]"; }

std::string metres(double x) {
  std::ostringstream out;
  out.precision(4);
  out << x << " m";
  return out.str();
}

// The sizes a catalogue leaves out, from the fine mesh in the model's frame.
struct Measured {
  double height_m = 0;         // top above the origin
  double canopy_radius_m = 0;  // widest horizontal reach from the origin
  double core_radius_m = 0;    // the base's reach (below)
  double extent_m = 0;         // the bounding box's largest side
};

Measured measure(const mesh::Mesh& m) {
  Measured out;
  const Eigen::AlignedBox3f box = m.bounds();
  out.extent_m = box.sizes().maxCoeff();
  for (const auto& p : m.positions) {
    out.height_m = std::max(out.height_m, double(p.z()));
    out.canopy_radius_m = std::max(out.canopy_radius_m, double(p.head<2>().norm()));
  }
  // The core: the median reach of the vertices in the lowest tenth of the
  // mesh, a stem's or trunk's; leaves spreading near the ground are fewer
  // than the stem's rings only in a few models, and the median ignores them.
  const double base_top = box.min().z() + 0.1 * (box.max().z() - box.min().z());
  std::vector<double> reach;
  for (const auto& p : m.positions) {
    if (p.z() <= base_top) reach.push_back(p.head<2>().norm());
  }
  if (!reach.empty()) {
    std::nth_element(reach.begin(), reach.begin() + std::ptrdiff_t(reach.size() / 2), reach.end());
    out.core_radius_m = reach[reach.size() / 2];
  }
  out.core_radius_m = std::clamp(out.core_radius_m, 0.005, std::max(0.005, out.canopy_radius_m));
  return out;
}

std::filesystem::path find_file(const std::string& name, const std::filesystem::path& catalogue,
                                const std::string& key) {
  return config::find_path(name, config::folder_of(catalogue), catalogue.string() + ": " + key, "mesh file");
}

// One entry as a Model: paths found, the origin placed, the sizes it leaves
// out measured.
Model model_of(const CatalogueEntry& e, std::size_t i, const std::filesystem::path& file) {
  Model m;
  m.name = e.name;
  m.kind = e.kind == "weed" ? InstanceKind::kWeed : InstanceKind::kLavender;
  m.group = e.group;
  m.catalogue = file;
  m.lods[0] = find_file(e.mesh, file, model_at(i) + ".mesh");
  for (std::size_t l = 0; l < e.lods.size(); ++l) {
    m.lods[l + 1] = find_file(e.lods[l], file, model_at(i) + ".lods[" + std::to_string(l) + "]");
  }
  m.load.scale = static_cast<float>(e.scale);
  m.load.up = e.up == "y" ? mesh::UpAxis::kY : mesh::UpAxis::kZ;
  m.height_m = e.height_m;
  m.canopy_radius_m = e.canopy_radius_m;
  m.core_radius_m = e.core.radius_m;
  m.core_height_m = e.core.height_m;
  const bool stated = e.height_m > 0 && e.canopy_radius_m > 0 && e.core.radius_m > 0;
  if (stated && e.origin == "file") return m;
  mesh::Mesh fine;
  try {
    fine = mesh::load_mesh(m.lods[0], m.load);
  } catch (const InputError& err) {
    throw InputError(file.string() + ": " + model_at(i) + ".mesh: " + err.what());
  }
  if (e.origin == "base") {
    const Eigen::AlignedBox3f box = fine.bounds();
    m.load.offset = {-box.center().x(), -box.center().y(), -box.min().z()};
    for (auto& p : fine.positions) p += m.load.offset;
  }
  const Measured measured = measure(fine);
  if (m.height_m == 0) m.height_m = measured.height_m;
  if (m.canopy_radius_m == 0) m.canopy_radius_m = measured.canopy_radius_m;
  if (m.core_radius_m == 0) m.core_radius_m = std::min(measured.core_radius_m, m.canopy_radius_m);
  if (!(m.height_m > 0)) {
    throw InputError(file.string() + ": " + model_at(i) + ".mesh: the mesh has no height above its origin (" +
                     m.lods[0].string() + "); set origin: base, or up: y for a y-up file");
  }
  return m;
}

// "a, b, c", each once, in first-seen order.
std::string joined_once(const std::vector<std::string>& items) {
  std::vector<std::string> seen;
  std::string out;
  for (const auto& item : items) {
    if (std::find(seen.begin(), seen.end(), item) != seen.end()) continue;
    seen.push_back(item);
    out += (out.empty() ? "" : ", ") + item;
  }
  return out;
}

}  // namespace

void CatalogueEntry::validate(const config::Checker& c) const {
  if (name.empty()) c.fail("name", "must not be empty", name);
  if (group.empty()) c.fail("group", "must not be empty", group);
  if (mesh.empty()) c.fail("mesh", "must name the model's mesh file", mesh);
  if (!lods.empty() && lods.size() != 2) {
    c.fail("lods", "must be empty (levels made at load time) or list the medium and coarse files", lods);
  }
  if (core.radius_m > 0 && canopy_radius_m > 0 && core.radius_m > canopy_radius_m) {
    c.fail("core.radius_m", "must be <= " + c.other("canopy_radius_m", metres(canopy_radius_m)), core.radius_m);
  }
}

void CatalogueFile::validate(const config::Checker& c) const {
  if (models.empty()) c.fail("models", "must list at least one model", "[]");
  std::set<std::string> names;
  for (std::size_t i = 0; i < models.size(); ++i) {
    if (!names.insert(models[i].name).second) c.fail(model_at(i) + ".name", "must be unique in the catalogue", models[i].name);
  }
}

std::vector<int> ModelCatalog::find(InstanceKind kind, const std::string& group) const {
  std::vector<int> out;
  for (std::size_t i = 0; i < models.size(); ++i) {
    if (models[i].kind == kind && (group.empty() || models[i].group == group)) out.push_back(static_cast<int>(i));
  }
  return out;
}

int ModelCatalog::index_of(const std::string& name) const {
  for (std::size_t i = 0; i < models.size(); ++i) {
    if (models[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

ModelCatalog read_catalogue(const std::filesystem::path& file) {
  const CatalogueFile listed = config::read_document<CatalogueFile>(config::load_file(file, "model catalogue"));
  ModelCatalog catalogue;
  catalogue.files.push_back(file.string());
  for (std::size_t i = 0; i < listed.models.size(); ++i) catalogue.models.push_back(model_of(listed.models[i], i, file));
  return catalogue;
}

mesh::ModelMeshes load_model_meshes(const std::vector<Model>& models) {
  mesh::ModelMeshes meshes;
  meshes.reserve(models.size());
  for (const Model& m : models) {
    try {
      meshes.push_back(mesh::load_model_levels(m.lods, m.load));
    } catch (const InputError& e) {
      throw InputError(m.catalogue.string() + ": model " + m.name + ": " + e.what());
    }
  }
  return meshes;
}

mesh::ModelMeshes check_catalogue_meshes(const ModelCatalog& catalogue) {
  mesh::ModelMeshes meshes = load_model_meshes(catalogue.models);
  for (std::size_t i = 0; i < meshes.size(); ++i) {
    const Model& m = catalogue.models[i];
    const mesh::ModelLevels& levels = meshes[i];
    const std::string where = m.catalogue.string() + ": model " + m.name;
    for (std::size_t l = 0; l < levels.size(); ++l) {
      if (m.lods[l].empty()) continue;  // made here, within the level's budget
      const std::size_t triangles = levels[l]->triangle_count();
      if (triangles > kMaxModelTriangles) {
        throw InputError(where + ": " + m.lods[l].string() + " has " + std::to_string(triangles) +
                         " triangles, more than the budget of " + std::to_string(kMaxModelTriangles) +
                         " per level (docs/catalogue.md); simplify it, or give its levels");
      }
    }
    const double extent = measure(*levels[0]).extent_m;
    if (extent < kMinModelHeightM || extent > kMaxModelHeightM || m.height_m < kMinModelHeightM ||
        m.height_m > kMaxModelHeightM) {
      throw InputError(where + ": the mesh is " + metres(extent) + " across and " + metres(m.height_m) +
                       " tall at scale " + config::describe(double(m.load.scale)) + " (" + m.lods[0].string() +
                       "): a plant must be " + metres(kMinModelHeightM) + " to " + metres(kMaxModelHeightM) +
                       "; is the file in another unit? set scale (0.01 for cm, 0.001 for mm)");
    }
  }
  return meshes;
}

ModelCatalog catalogue_for_world(const WorldSpec& spec, const std::filesystem::path& world_file,
                                 const std::filesystem::path& assets_dir) {
  const auto catalogue_file = [&](const std::string& named, const char* key) {
    if (named.empty()) {
      return ((assets_dir.empty() ? assets_folder_for(world_file) : assets_dir) / kShippedCatalogue).lexically_normal();
    }
    return config::find_path(named, config::folder_of(world_file), spec.source + ": " + key, "model catalogue");
  };
  const std::filesystem::path crop_file = catalogue_file(spec.plants.catalogue, "plants.catalogue");
  const std::filesystem::path weed_file = catalogue_file(spec.weeds.catalogue, "weeds.catalogue");
  const ModelCatalog crops = read_catalogue(crop_file);
  const ModelCatalog weeds = weed_file == crop_file ? crops : read_catalogue(weed_file);

  ModelCatalog out;
  out.files.push_back(crop_file.string());
  if (weed_file != crop_file) out.files.push_back(weed_file.string());
  for (int i : crops.find(InstanceKind::kLavender)) out.models.push_back(crops.models[std::size_t(i)]);
  for (int i : weeds.find(InstanceKind::kWeed)) {
    const Model& w = weeds.models[std::size_t(i)];
    if (out.index_of(w.name) >= 0) {
      throw InputError(spec.source + ": weeds.catalogue: model " + w.name + " of " + weed_file.string() +
                       " has the name of a crop model of " + crop_file.string() + " (names must be unique in a field)");
    }
    out.models.push_back(w);
  }

  // What the world plants must be there.
  const auto listed = [&](InstanceKind kind, std::string Model::*field) {
    std::vector<std::string> items;
    for (int i : out.find(kind)) items.push_back(out.models[std::size_t(i)].*field);
    return joined_once(items);
  };
  const auto check_named = [&](const std::vector<std::string>& names, InstanceKind kind, const std::string& key,
                               const std::filesystem::path& file) {
    for (std::size_t k = 0; k < names.size(); ++k) {
      const int i = out.index_of(names[k]);
      if (i < 0 || out.models[std::size_t(i)].kind != kind) {
        throw InputError(spec.source + ": " + key + "[" + std::to_string(k) + "]: must name a " +
                         (kind == InstanceKind::kWeed ? "weed" : "crop") + " model of " + file.string() + " (" +
                         listed(kind, &Model::name) + "), got " + names[k]);
      }
    }
  };
  if (!spec.plants.models.empty()) {
    check_named(spec.plants.models, InstanceKind::kLavender, "plants.models", crop_file);
  } else if (out.find(InstanceKind::kLavender, spec.plants.growth_stage).empty()) {
    const std::string groups = listed(InstanceKind::kLavender, &Model::group);
    throw InputError(spec.source + ": plants.growth_stage: must be a group of the crop models of " +
                     crop_file.string() + " (" + (groups.empty() ? "it has none" : groups) + "), got " +
                     spec.plants.growth_stage);
  }
  if (spec.weeds.density_per_m2 > 0) {
    if (!spec.weeds.models.empty()) {
      check_named(spec.weeds.models, InstanceKind::kWeed, "weeds.models", weed_file);
    } else if (out.find(InstanceKind::kWeed).empty()) {
      throw InputError(spec.source + ": weeds.density_per_m2: " + weed_file.string() +
                       " has no weed model (set weeds.catalogue, or density 0), got " +
                       config::describe(spec.weeds.density_per_m2));
    }
  }
  return out;
}

std::vector<ModelInput> catalogue_inputs(const ModelCatalog& catalogue) {
  std::set<std::filesystem::path> meshes, materials;
  for (const Model& m : catalogue.models) {
    for (const auto& level : m.lods) {
      if (level.empty()) continue;
      const std::vector<std::filesystem::path> files = mesh::files_read_by(level);
      meshes.insert(files.front());
      materials.insert(files.begin() + 1, files.end());
    }
  }
  std::vector<ModelInput> out;
  for (const auto& f : catalogue.files) out.push_back({"plant catalogue", f});
  for (const auto& f : meshes) out.push_back({"plant mesh", f});
  for (const auto& f : materials) out.push_back({"plant material", f});
  return out;
}

std::filesystem::path assets_folder_for(const std::filesystem::path& world_file) {
  const std::filesystem::path manifest = std::filesystem::path("assets") / kShippedCatalogue;
  const std::filesystem::path here = config::folder_of(world_file);
  if (std::filesystem::is_regular_file(here / manifest)) return (here / "assets").lexically_normal();
  // The shipped layout: worlds/ and assets/ side by side.
  const std::filesystem::path found = config::find_path(manifest.string(), here / "..", world_file.string(), "assets folder");
  return found.parent_path().parent_path();
}

}  // namespace lavender::field
