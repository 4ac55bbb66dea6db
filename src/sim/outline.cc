#include "lavender/sim/outline.h"

#include <set>

#include "lavender/common/error.h"
#include "lavender/io/output_folder.h"

namespace lavender::sim {
namespace fs = std::filesystem;
using nlohmann::json;

std::size_t PlanOutline::run_count() const {
  std::size_t n = 0;
  for (const OutlineVariant& v : variants) n += v.runs.size();
  return n;
}

fs::path PlanOutline::variant_dir(const fs::path& out, std::size_t variant) const {
  const std::string& id = variants.at(variant).id;
  return id.empty() ? out : out / id;
}

fs::path PlanOutline::run_dir(const fs::path& out, std::size_t variant, std::size_t run) const {
  return variant_dir(out, variant) / variants.at(variant).runs.at(run).id;
}

std::string PlanOutline::title(std::size_t variant) const {
  std::string title = name;
  for (const auto& [key, value] : variants.at(variant).values) title += " " + key + "=" + value;
  return title;
}

void remove_entries_outside(const fs::path& out, const PlanOutline& outline) {
  std::set<fs::path> keep;  // folders to keep, and the folders that hold them
  for (std::size_t v = 0; v < outline.variants.size(); ++v) {
    keep.insert(outline.variant_dir(out, v));
    for (std::size_t r = 0; r < outline.variants[v].runs.size(); ++r) keep.insert(outline.run_dir(out, v, r));
  }
  std::set<fs::path> parents{out};
  for (std::size_t v = 0; v < outline.variants.size(); ++v) parents.insert(outline.variant_dir(out, v));
  for (const fs::path& parent : parents) {
    std::error_code ec;
    if (!fs::is_directory(parent, ec)) continue;
    for (const fs::path& entry : io::folder_entries(parent)) {
      if (keep.count(entry) != 0 && fs::is_directory(entry, ec)) continue;
      fs::remove_all(entry, ec);
      if (ec) throw InputError(entry.string() + ": cannot remove (" + ec.message() + ")");
    }
  }
}

void check_resumable(const fs::path& out, const std::string& label) {
  std::error_code ec;
  if (!fs::is_directory(out, ec) || io::folder_entries(out).empty()) return;
  const auto is_run = [&](const fs::path& dir) {
    return fs::exists(dir / "result.json", ec) || fs::exists(dir / "error.txt", ec);
  };
  if (fs::exists(out / "summary.json", ec) || fs::exists(out / "shard.json", ec)) return;
  for (const fs::path& entry : io::folder_entries(out)) {
    if (!fs::is_directory(entry, ec)) continue;
    if (is_run(entry)) return;
    for (const fs::path& inner : io::folder_entries(entry)) {
      if (fs::is_directory(inner, ec) && is_run(inner)) return;
    }
  }
  throw InputError(label + ": --resume: the folder holds no results of lavender run (no summary.json, shard.json or "
                   "run folder): give --replace to replace what it holds, or choose another folder");
}

json outline_json(const PlanOutline& o) {
  json variants = json::array();
  for (const OutlineVariant& v : o.variants) {
    json values = json::array(), runs = json::array();
    for (const auto& [key, value] : v.values) values.push_back({key, value});
    for (const OutlineRun& r : v.runs) runs.push_back({{"id", r.id}, {"seed", r.seed}});
    variants.push_back({{"id", v.id}, {"values", values}, {"runs", runs}});
  }
  return {{"name", o.name},
          {"config_given", o.config_given},
          {"config_used", o.config_used},
          {"sweep_keys", o.sweep_keys},
          {"variants", variants}};
}

namespace {

// Reads `j` as an outline, naming file and key on anything unexpected.
class OutlineReader {
 public:
  explicit OutlineReader(const fs::path& file) : file_(file) {}

  const json& at(const json& object, const std::string& key, const std::string& where) const {
    if (!object.is_object() || !object.contains(key)) fail(where + key, "missing");
    return object.at(key);
  }
  std::string string(const json& object, const std::string& key, const std::string& where) const {
    const json& v = at(object, key, where);
    if (!v.is_string()) fail(where + key, "must be a string, got " + v.dump());
    return v.get<std::string>();
  }
  const json& array(const json& object, const std::string& key, const std::string& where) const {
    const json& v = at(object, key, where);
    if (!v.is_array()) fail(where + key, "must be a list, got " + v.dump());
    return v;
  }
  // A folder name from the file: one plain path component, nothing that
  // would reach outside the results folder.
  std::string folder(const json& object, const std::string& key, const std::string& where, bool may_be_empty) const {
    const std::string name = string(object, key, where);
    const bool plain = name.find('/') == std::string::npos && name != "." && name != "..";
    if (!plain || (name.empty() && !may_be_empty)) fail(where + key, "must be a plain folder name, got \"" + name + "\"");
    return name;
  }
  [[noreturn]] void fail(const std::string& key, const std::string& rule) const {
    throw InputError(file_.string() + ": " + key + ": " + rule);
  }

 private:
  const fs::path& file_;
};

}  // namespace

PlanOutline outline_from_json(const json& j, const fs::path& file) {
  const OutlineReader in(file);
  PlanOutline o;
  o.name = in.string(j, "name", "plan.");
  o.config_given = in.at(j, "config_given", "plan.");
  o.config_used = in.at(j, "config_used", "plan.");
  for (const json& key : in.array(j, "sweep_keys", "plan.")) {
    if (!key.is_string()) in.fail("plan.sweep_keys", "must hold strings, got " + key.dump());
    o.sweep_keys.push_back(key.get<std::string>());
  }
  const json& variants = in.array(j, "variants", "plan.");
  for (std::size_t k = 0; k < variants.size(); ++k) {
    const std::string where = "plan.variants[" + std::to_string(k) + "].";
    OutlineVariant v;
    v.id = in.folder(variants[k], "id", where, true);
    for (const json& pair : in.array(variants[k], "values", where)) {
      if (!pair.is_array() || pair.size() != 2 || !pair[0].is_string() || !pair[1].is_string()) {
        in.fail(where + "values", "must hold [key, value] pairs of strings, got " + pair.dump());
      }
      v.values.emplace_back(pair[0].get<std::string>(), pair[1].get<std::string>());
    }
    const json& runs = in.array(variants[k], "runs", where);
    for (std::size_t r = 0; r < runs.size(); ++r) {
      const std::string run_where = where + "runs[" + std::to_string(r) + "].";
      const json& seed = in.at(runs[r], "seed", run_where);
      if (!seed.is_number_unsigned()) in.fail(run_where + "seed", "must be a non-negative integer, got " + seed.dump());
      v.runs.push_back({in.folder(runs[r], "id", run_where, false), seed.get<std::uint64_t>()});
    }
    o.variants.push_back(std::move(v));
  }
  return o;
}

}  // namespace lavender::sim
