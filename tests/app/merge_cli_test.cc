// Sharded sweeps: N shards merged equal one unsharded run (N = 1, 3, 4); a
// shard killed part way is named by the merge, and the command it prints
// completes the result; shards of different plans are refused.
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli.h"

namespace lavender {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using testing::run_lavender;
using testing::ScratchDir;

// Six runs: three variants of two runs, each on its own field.
fs::path write_sweep(const ScratchDir& dir) {
  const fs::path file = dir / "sweep.yaml";
  std::ofstream(file) << "name: shards\n"
                         "world: {file: " LAVENDER_SOURCE_DIR "/worlds/smoke.yaml, seed_per_run: true, set: [rows.length_m=6]}\n"
                         "corridors: [0]\n"
                         "runs: {count: 2}\n"
                         "monitors: {time_limit_s: 4}\n"
                         "perception: {segmenter: oracle}\n"
                         "sweep: {mode: grid, keys: [{key: controller.v_max, values: [0.3, 0.4, 0.5]}]}\n";
  return file;
}

const char* kVariants[] = {"variant_000", "variant_001", "variant_002"};

// summary.json without what depends on the clock.
nlohmann::json metrics_of(const fs::path& summary) {
  nlohmann::json j = nlohmann::json::parse(testing::read_text(summary));
  // And the command lines, which differ between shards and the unsharded run.
  for (const char* key : {"wall_seconds", "real_time_factor", "timing", "commands"}) j.erase(key);
  for (auto& run : j["per_run"]) run.erase("wall_seconds"), run.erase("real_time_factor");
  return j;
}

// Everything but wall-clock timings equal: tables, sweep, plots, each run's files.
void expect_same_results(const fs::path& expected, const fs::path& actual) {
  for (const char* f : {"sweep.csv", "sweep_controller.v_max.png"}) {
    EXPECT_EQ(testing::read_text(actual / f), testing::read_text(expected / f)) << f;
  }
  for (const char* v : kVariants) {
    for (const char* f : {"table.csv", "table.md", "trajectories.png"}) {
      EXPECT_EQ(testing::read_text(actual / v / f), testing::read_text(expected / v / f)) << v << "/" << f;
    }
    EXPECT_EQ(metrics_of(actual / v / "summary.json"), metrics_of(expected / v / "summary.json")) << v;
    for (const char* run : {"run_00_seed_1", "run_01_seed_2"}) {
      for (const char* f : {"trajectory.csv", "events.jsonl"}) {
        const fs::path file = fs::path(v) / run / f;
        EXPECT_FALSE(testing::read_text(expected / file).empty()) << file;
        EXPECT_EQ(testing::read_text(actual / file), testing::read_text(expected / file)) << file;
      }
    }
  }
}

std::string shard_run(const fs::path& sweep, int k, int n, const fs::path& out, int jobs = 2) {
  return "run " + sweep.string() + " -j " + std::to_string(jobs) + " --shard " + std::to_string(k) + "/" +
         std::to_string(n) + " --out " + out.string();
}

class MergeCli : public ::testing::Test {
 protected:
  void SetUp() override {
    sweep_ = write_sweep(dir_);
    const auto r = run_lavender("run " + sweep_.string() + " -j 2 --out " + (dir_ / "whole").string());
    ASSERT_EQ(r.status, 0) << r.err;
  }
  ScratchDir dir_{"merge_cli"};
  fs::path sweep_;
};

TEST_F(MergeCli, ShardedThenMergedEqualsUnsharded) {
  for (int n : {1, 3, 4}) {
    const fs::path root = dir_ / std::to_string(n);
    std::string folders;
    for (int k = 1; k <= n; ++k) {
      const fs::path shard = root / "shards" / std::to_string(k);
      const auto r = run_lavender(shard_run(sweep_, k, n, shard));
      ASSERT_EQ(r.status, 0) << r.err;
      EXPECT_TRUE(fs::exists(shard / "shard.json"));
      EXPECT_FALSE(fs::exists(shard / "sweep.csv"));  // a shard's tables would be partial
      folders.append(" ").append(shard.string());
    }
    const auto merged = run_lavender("merge" + folders + " --out " + (root / "merged").string());
    ASSERT_EQ(merged.status, 0) << "N = " << n << "\n" << merged.err;
    SCOPED_TRACE("N = " + std::to_string(n));
    expect_same_results(dir_ / "whole", root / "merged");
  }
}

TEST_F(MergeCli, AShardKilledPartWayIsNamedAndItsCommandCompletesTheResult) {
  const fs::path shards = dir_ / "killed" / "shards";
  for (int k : {1, 3}) ASSERT_EQ(run_lavender(shard_run(sweep_, k, 3, shards / std::to_string(k))).status, 0);
  // Shard 2 owns two runs; it is killed (with its workers) once the first has finished.
  const fs::path two = shards / "2";
  const std::string script = "(" LAVENDER_BINARY " " + shard_run(sweep_, 2, 3, two, 1) +
                             " >/dev/null 2>&1 & pid=$!; for i in $(seq 600); do "
                             "ls " + two.string() + "/*/*/result.json >/dev/null 2>&1 && break; sleep 0.02; done; "
                             "kill -9 $pid; wait $pid) 2>/dev/null";
  ASSERT_NE(std::system(("bash -c '" + script + "'").c_str()), -1);

  std::string folders;
  for (const char* k : {"1", "2", "3"}) folders.append(" ").append((shards / k).string());
  const fs::path merged = dir_ / "killed" / "merged";
  const auto incomplete = run_lavender("merge" + folders + " --out " + merged.string());
  EXPECT_EQ(incomplete.status, 1) << incomplete.err;
  EXPECT_THAT(incomplete.err, HasSubstr("1 of 6 runs missing"));
  EXPECT_THAT(incomplete.err, HasSubstr("missing: variant_002/run_00_seed_1 (seed 1, shard 2)"));
  EXPECT_FALSE(fs::exists(merged));
  // The command the merge printed, run as printed (but for the program's path).
  const std::string marker = "  lavender run ";
  const std::size_t at = incomplete.err.find(marker);
  ASSERT_NE(at, std::string::npos) << incomplete.err;
  const std::string command = incomplete.err.substr(at + marker.size(), incomplete.err.find("   #", at) - at - marker.size());
  EXPECT_THAT(command, HasSubstr("--shard 2/3 --resume --out " + two.string()));
  const auto redo = run_lavender("run " + command);
  ASSERT_EQ(redo.status, 0) << redo.err;
  EXPECT_THAT(redo.err, HasSubstr("(resumed)"));  // the finished run is not redone

  const auto complete = run_lavender("merge" + folders + " --out " + merged.string());
  ASSERT_EQ(complete.status, 0) << complete.err;
  expect_same_results(dir_ / "whole", merged);
}

TEST_F(MergeCli, ShardsOfDifferentPlansOrSplitsAreRefused) {
  const fs::path a = dir_ / "a", b = dir_ / "b", c = dir_ / "c";
  ASSERT_EQ(run_lavender(shard_run(sweep_, 1, 2, a)).status, 0);
  ASSERT_EQ(run_lavender(shard_run(sweep_, 2, 2, b) + " --set controller.window=5").status, 0);
  ASSERT_EQ(run_lavender(shard_run(sweep_, 2, 3, c)).status, 0);
  const auto plans = run_lavender("merge " + a.string() + " " + b.string() + " --out " + (dir_ / "m").string());
  EXPECT_EQ(plans.status, 2);
  EXPECT_THAT(plans.err, HasSubstr(a.string() + " and " + b.string() + " are shards of different plans"));
  const auto splits = run_lavender("merge " + a.string() + " " + c.string() + " --out " + (dir_ / "m").string());
  EXPECT_EQ(splits.status, 2);
  EXPECT_THAT(splits.err, HasSubstr("different splits"));
  const auto not_a_shard = run_lavender("merge " + (dir_ / "whole").string() + " --out " + (dir_ / "m").string());
  EXPECT_EQ(not_a_shard.status, 2);
  EXPECT_THAT(not_a_shard.err, HasSubstr("holds no shard.json"));
  EXPECT_FALSE(fs::exists(dir_ / "m"));
}

TEST(ShardCli, BadSplitsExitTwoBeforeAnyRun) {
  ScratchDir dir("shard_cli");
  for (const char* bad : {"0/3", "4/3", "3", "a/b", "1/0", "-1/2"}) {
    const auto r = run_lavender("run smoke --out " + (dir / "out").string() + " --shard " + bad);
    EXPECT_EQ(r.status, 2) << bad;
    EXPECT_THAT(r.err, HasSubstr("--shard: must be K/N with 1 <= K <= N")) << bad;
  }
  EXPECT_FALSE(fs::exists(dir / "out"));
}

}  // namespace
}  // namespace lavender
