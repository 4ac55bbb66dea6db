#include "lavender/campaign/shard.h"

#include <charconv>
#include <cstdio>
#include <map>

#include "lavender/common/error.h"
#include "lavender/common/text.h"
#include "lavender/io/files.h"
#include "lavender/sim/provenance.h"
#include "lavender/sim/report.h"

namespace lavender::campaign {

using sim::PlanOutline;
using sim::RunResult;
using sim::VariantResult;
using sim::changed_inputs;
using sim::outline_from_json;
using sim::outline_json;
using sim::read_result_json;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

bool parse_int(const std::string& text, int& out) {
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), out);
  return ec == std::errc() && ptr == text.data() + text.size();
}

// A word as a POSIX shell reads it back.
std::string quoted(const std::string& word) {
  if (!word.empty() && word.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-./=:,+@%") ==
                           std::string::npos) {
    return word;
  }
  std::string out = "'";
  for (char c : word) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

const json& member(const json& j, const char* key, const fs::path& file) {
  if (!j.is_object() || !j.contains(key)) throw InputError(file.string() + ": " + key + ": missing");
  return j.at(key);
}

// Where shard k's folder is, going by the others: the Slurm layout names
// each folder by its K (tools/slurm_submit.sh); otherwise we cannot know.
fs::path folder_of_shard(const std::vector<Shard>& shards, int k) {
  for (const Shard& s : shards) {
    if (s.manifest.shard.k == k) return s.dir;
  }
  const fs::path& first = shards.front().dir;
  if (first.filename() == std::to_string(shards.front().manifest.shard.k)) return first.parent_path() / std::to_string(k);
  return "FOLDER_FOR_SHARD_" + std::to_string(k);
}

}  // namespace

ShardSpec parse_shard(const std::string& text, const std::string& option) {
  const std::size_t slash = text.find('/');
  ShardSpec s;
  const bool ok = slash != std::string::npos && parse_int(text.substr(0, slash), s.k) &&
                  parse_int(text.substr(slash + 1), s.n) && s.n >= 1 && s.n <= 100000 && s.k >= 1 && s.k <= s.n;
  if (!ok) throw InputError(option + ": must be K/N with 1 <= K <= N <= 100000, got \"" + text + "\"");
  return s;
}

std::string fingerprint(const std::string& text) {
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

json shard_json(const ShardManifest& m) {
  return {{"plan", outline_json(m.outline)},
          {"plan_hash", m.plan_hash},
          {"software", m.software},
          {"shard", {{"k", m.shard.k}, {"n", m.shard.n}}},
          {"command", {{"scenario", m.scenario}, {"sets", m.sets}}},
          {"inputs", m.inputs}};
}

ShardManifest read_shard_json(const fs::path& file) {
  json j;
  try {
    j = json::parse(io::read_file(file, "shard.json"));
  } catch (const json::exception& e) {  // parse_error, and out_of_range for a number beyond a double
    throw InputError(file.string() + ": not valid JSON: " + e.what());
  }
  ShardManifest m;
  m.outline = outline_from_json(member(j, "plan", file), file);
  const json& hash = member(j, "plan_hash", file);
  if (!hash.is_string()) throw InputError(file.string() + ": plan_hash: must be a string");
  m.plan_hash = hash.get<std::string>();
  m.software = member(j, "software", file);
  const json& shard = member(j, "shard", file);
  const json& k = member(shard, "k", file);
  const json& n = member(shard, "n", file);
  if (!k.is_number_integer() || !n.is_number_integer()) throw InputError(file.string() + ": shard: k and n must be integers");
  m.shard = parse_shard(std::to_string(k.get<long long>()) + "/" + std::to_string(n.get<long long>()),
                        file.string() + ": shard");
  const json& command = member(j, "command", file);
  const json& scenario = member(command, "scenario", file);
  const json& sets = member(command, "sets", file);
  if (!scenario.is_string() || !sets.is_array()) throw InputError(file.string() + ": command: must name a scenario and its sets");
  m.scenario = scenario.get<std::string>();
  for (const json& s : sets) {
    if (!s.is_string()) throw InputError(file.string() + ": command.sets: must hold strings");
    m.sets.push_back(s.get<std::string>());
  }
  m.inputs = j.value("inputs", json());
  return m;
}

std::string shard_command(const ShardManifest& m, const ShardSpec& shard, const fs::path& dir) {
  std::string cmd = "lavender run " + quoted(m.scenario) + " --shard " + std::to_string(shard.k) + "/" +
                    std::to_string(shard.n) + " --resume --out " + quoted(dir.string());
  for (const std::string& s : m.sets) cmd += " --set " + quoted(s);
  return cmd;
}

std::vector<Shard> read_shards(const std::vector<fs::path>& dirs) {
  if (dirs.empty()) throw InputError("merge: name at least one shard folder");
  std::vector<Shard> shards;
  for (const fs::path& dir : dirs) {
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) throw InputError(dir.string() + ": not a folder");
    if (!fs::exists(dir / "shard.json", ec)) {
      throw InputError(dir.string() + ": holds no shard.json (not the output of lavender run --shard)");
    }
    shards.push_back({dir, read_shard_json(dir / "shard.json")});
    const Shard& first = shards.front();
    const Shard& s = shards.back();
    const auto differ = [&](const std::string& what) {
      throw InputError("merge: " + first.dir.string() + " and " + s.dir.string() + " are shards of different " + what);
    };
    if (s.manifest.plan_hash != first.manifest.plan_hash) {
      differ("plans (their configurations as used differ: plan_hash " + first.manifest.plan_hash + " vs " +
             s.manifest.plan_hash + ")");
    }
    if (s.manifest.software != first.manifest.software) {
      differ("program versions (" + first.manifest.software.dump() + " vs " + s.manifest.software.dump() + ")");
    }
    if (const std::string changed = changed_inputs(first.manifest.inputs, s.manifest.inputs); !changed.empty()) {
      differ("inputs: " + changed);
    }
    if (s.manifest.shard.n != first.manifest.shard.n) {
      differ("splits (" + std::to_string(first.manifest.shard.n) + " vs " + std::to_string(s.manifest.shard.n) +
             " shards)");
    }
  }
  return shards;
}

Merge find_runs(const std::vector<Shard>& shards) {
  const PlanOutline& outline = shards.front().manifest.outline;
  const int n = shards.front().manifest.shard.n;
  Merge merge;
  std::size_t flat = 0;
  for (std::size_t v = 0; v < outline.variants.size(); ++v) {
    for (std::size_t r = 0; r < outline.variants[v].runs.size(); ++r, ++flat) {
      MergedRun run{v, r, outline.variants[v].runs[r].id, outline.variants[v].runs[r].seed,
                    static_cast<int>(flat % static_cast<std::size_t>(n)) + 1, {}};
      for (const Shard& s : shards) {
        const fs::path dir = outline.run_dir(s.dir, v, r);
        std::error_code ec;
        if (fs::exists(dir / "result.json", ec)) run.found_in.push_back(dir);
      }
      merge.runs.push_back(std::move(run));
    }
  }
  for (const MergedRun& run : merge.runs) {
    if (run.found_in.empty()) merge.missing.push_back(&run);
    if (run.found_in.size() > 1) merge.duplicated.push_back(&run);
  }
  return merge;
}

std::string merge_report(const std::vector<Shard>& shards, const Merge& merge) {
  const PlanOutline& outline = shards.front().manifest.outline;
  const auto name = [&](const MergedRun& r) {
    const std::string& variant = outline.variants[r.variant].id;
    return (variant.empty() ? "" : variant + "/") + r.id + " (seed " + std::to_string(r.seed) + ", shard " +
           std::to_string(r.owner) + ")";
  };
  std::string out;
  for (const MergedRun* r : merge.missing) out += "missing: " + name(*r) + "\n";
  for (const MergedRun* r : merge.duplicated) {
    out += "duplicated: ";
    out += name(*r);
    out += " in";
    for (const fs::path& dir : r->found_in) out.append(" ").append(dir.string());
    out += "\n";
  }
  std::map<int, int> owners;  // shard -> missing runs
  for (const MergedRun* r : merge.missing) ++owners[r->owner];
  if (!owners.empty()) out += "to complete them, run:\n";
  const ShardManifest& m = shards.front().manifest;
  for (const auto& [k, count] : owners) {
    out += "  ";
    out += shard_command(m, {k, m.shard.n}, folder_of_shard(shards, k));
    out += "   # " + count_of(count, "run") + "\n";
  }
  if (!merge.duplicated.empty()) out += "a run must come from one shard folder only: leave the extra folders out\n";
  return out;
}

std::vector<VariantResult> merged_results(const std::vector<Shard>& shards, const Merge& merge) {
  const PlanOutline& outline = shards.front().manifest.outline;
  std::vector<VariantResult> variants(outline.variants.size());
  for (std::size_t v = 0; v < variants.size(); ++v) variants[v].values = outline.variants[v].values;
  for (const MergedRun& run : merge.runs) {
    if (run.found_in.size() != 1) throw std::logic_error("merged_results: the merge is not complete");
    const fs::path file = run.found_in.front() / "result.json";
    RunResult r = read_result_json(file);
    const json& made_by = shards.front().manifest.software;  // every shard's: read_shards checked
    if (r.software != made_by) {
      throw InputError(file.string() + ": software: made by " + r.software.dump() + ", but its shard by " + made_by.dump() +
                       ": run it again with the shard's command (see lavender merge's report)");
    }
    if (r.id != run.id || r.seed != run.seed) {
      throw InputError((run.found_in.front() / "result.json").string() + ": holds run " + r.id + " (seed " +
                       std::to_string(r.seed) + "), not " + run.id + " (seed " + std::to_string(run.seed) + ")");
    }
    variants[run.variant].runs.push_back(std::move(r));
  }
  return variants;
}

}  // namespace lavender::campaign
