// Sweeps in parts: shard K of N takes every N-th run of a plan's flat run
// list (every variant x run, in plan order), starting with the K-th, so the
// N shards are disjoint, together the whole, and each about as long as the
// others. A run's result does not depend on which shard ran it.
//
// A shard's folder holds the usual run folders and shard.json: the plan's
// outline (outline.h), a hash of every run's configuration as used, the
// program's version, K and N, and the command that runs it. `lavender
// merge` joins shard folders into the files one unsharded run writes.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "lavender/sim/outline.h"
#include "lavender/sim/result.h"
#include "lavender/sim/sweep_report.h"

namespace lavender::campaign {

struct ShardSpec {
  int k = 1, n = 1;  // 1 <= k <= n
  bool owns(std::size_t flat_index) const { return flat_index % static_cast<std::size_t>(n) == static_cast<std::size_t>(k - 1); }
};

// "K/N", 1 <= K <= N <= 100000. Throws InputError naming `option`.
ShardSpec parse_shard(const std::string& text, const std::string& option = "--shard");

// A 64-bit FNV-1a hash of `text`, as 16 hex digits: a fingerprint, not a
// security measure.
std::string fingerprint(const std::string& text);

struct ShardManifest {
  sim::PlanOutline outline;
  std::string plan_hash;        // of the plan: every run's configuration as used
  nlohmann::json software;      // name, version, commit of the program that ran it
  ShardSpec shard;
  std::string scenario;         // the scenario as given to `lavender run`
  std::vector<std::string> sets;  // its --set arguments
  nlohmann::json inputs;        // the files the plan reads (provenance.h); null in shards written before
};

nlohmann::json shard_json(const ShardManifest& m);
// Throws InputError naming the file and the key.
ShardManifest read_shard_json(const std::filesystem::path& file);

// The command that runs (or, with --resume, completes) shard `shard` into `dir`.
std::string shard_command(const ShardManifest& m, const ShardSpec& shard, const std::filesystem::path& dir);

// Merging. Every shard folder's shard.json is read and checked against the
// first: InputError naming both folders and what differs (the plan, or
// the program's version) when they are parts of different sweeps.
struct Shard {
  std::filesystem::path dir;
  ShardManifest manifest;
};
std::vector<Shard> read_shards(const std::vector<std::filesystem::path>& dirs);

struct MergedRun {
  std::size_t variant = 0, run = 0;  // in the outline
  std::string id;
  std::uint64_t seed = 0;
  int owner = 0;                     // the shard (K) that owns it
  std::vector<std::filesystem::path> found_in;  // the run folders that hold its finished result
};

struct Merge {
  std::vector<MergedRun> runs;             // every run of the plan, in flat order
  std::vector<const MergedRun*> missing;   // finished in no given shard
  std::vector<const MergedRun*> duplicated;  // finished in more than one
  bool complete() const { return missing.empty() && duplicated.empty(); }
};
// Finds every run's finished result (its result.json) in the shards.
Merge find_runs(const std::vector<Shard>& shards);

// What went wrong, a line per run by id and seed, then the commands that
// re-run the shards that own the missing ones.
std::string merge_report(const std::vector<Shard>& shards, const Merge& merge);

// The results of a complete merge, per variant, read from their result.json
// (trajectories come from their files when the reports need them).
std::vector<sim::VariantResult> merged_results(const std::vector<Shard>& shards, const Merge& merge);

}  // namespace lavender::campaign
