#include "lavender/field/models.h"

#include "lavender/common/error.h"
#include "lavender/config/document.h"
#include "lavender/config/search_path.h"

namespace lavender::field {

void ModelEntry::validate(const config::Checker& c) const {
  if (name.empty()) c.fail("name", "must not be empty", name);
  if (lods.size() != 3) c.fail("lods", "must list three files (fine, medium, coarse)", lods);
  const bool weed_group = group == "grass" || group == "broadleaf";
  if ((kind == "weed") != weed_group) c.fail("group", "does not belong to kind " + kind, group);
  if (core_radius_m > canopy_radius_m) c.fail("core_radius_m", "must be <= canopy_radius_m", core_radius_m);
}

std::vector<int> ModelCatalog::in_group(const std::string& group) const {
  std::vector<int> out;
  for (std::size_t i = 0; i < groups.size(); ++i) {
    if (groups[i] == group) out.push_back(static_cast<int>(i));
  }
  return out;
}

ModelCatalog load_models(const std::filesystem::path& assets_dir) {
  const std::filesystem::path manifest_file = assets_dir / kManifestPath;
  const Manifest manifest = config::read_document<Manifest>(config::load_file(manifest_file, "model manifest"));
  ModelCatalog catalog;
  catalog.assets_dir = assets_dir;
  for (std::size_t i = 0; i < manifest.models.size(); ++i) {
    const ModelEntry& e = manifest.models[i];
    Model m;
    m.name = e.name;
    m.kind = e.kind == "weed" ? InstanceKind::kWeed : InstanceKind::kLavender;
    for (std::size_t l = 0; l < 3; ++l) {
      m.lods[l] = manifest_file.parent_path() / e.lods[l];
      if (!std::filesystem::is_regular_file(m.lods[l])) {
        throw InputError(manifest_file.string() + ": models[" + std::to_string(i) + "].lods[" + std::to_string(l) +
                         "]: no such file, got " + m.lods[l].string());
      }
    }
    m.height_m = e.height_m;
    m.canopy_radius_m = e.canopy_radius_m;
    m.core_radius_m = e.core_radius_m;
    catalog.models.push_back(std::move(m));
    catalog.groups.push_back(e.group);
  }
  return catalog;
}

std::filesystem::path assets_folder_for(const std::filesystem::path& world_file) {
  const std::filesystem::path manifest = std::filesystem::path("assets") / kManifestPath;
  const std::filesystem::path here = config::folder_of(world_file);
  if (std::filesystem::is_regular_file(here / manifest)) return (here / "assets").lexically_normal();
  // The shipped layout: worlds/ and assets/ side by side.
  const std::filesystem::path found = config::find_path(manifest.string(), here / "..", world_file.string(), "assets folder");
  return found.parent_path().parent_path();
}

}  // namespace lavender::field
