// What the reports of a plan need to know of it, apart from the results:
// its name, its configuration as given and as used, the swept keys, and
// each variant's folder, values and runs. Plain data, with a JSON form, so
// that results can be reported (and shards merged, shard.h) without the
// scenario file, the world or the loop.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace lavender::sim {

struct OutlineRun {
  std::string id;          // the run's folder name
  std::uint64_t seed = 0;
};

struct OutlineVariant {
  std::string id;          // "" without a sweep, else "variant_000"...
  std::vector<std::pair<std::string, std::string>> values;  // the swept keys' values, as written
  std::vector<OutlineRun> runs;
};

struct PlanOutline {
  std::string name;
  nlohmann::json config_given, config_used;
  std::vector<std::string> sweep_keys;
  std::vector<OutlineVariant> variants;

  bool swept() const { return !sweep_keys.empty(); }
  std::size_t run_count() const;
  // A variant's folder under `out`, and a run's.
  std::filesystem::path variant_dir(const std::filesystem::path& out, std::size_t variant) const;
  std::filesystem::path run_dir(const std::filesystem::path& out, std::size_t variant, std::size_t run) const;
  // The title of a variant's table: the plan's name and the variant's values.
  std::string title(std::size_t variant) const;
};

// Removes what `out` holds beyond the plan's run folders (and, in a sweep,
// its variant folders): an earlier plan's runs and reports, which a resumed
// run would otherwise leave beside its own. The reports are written again
// from the runs. The folder's lock file (io/output_folder.h) stays.
void remove_entries_outside(const std::filesystem::path& out, const PlanOutline& outline);

// Throws InputError unless `out` is absent, empty, or holds what lavender
// run writes (summary.json, shard.json, or a run's result.json or error.txt
// one or two folders down): --resume removes what the plan does not write,
// and must never do so in a folder of other files.
void check_resumable(const std::filesystem::path& out, const std::string& label);

nlohmann::json outline_json(const PlanOutline& outline);
// Throws InputError naming `file` and the key when `j` is not an outline_json.
PlanOutline outline_from_json(const nlohmann::json& j, const std::filesystem::path& file);

}  // namespace lavender::sim
