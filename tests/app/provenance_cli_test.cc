// Results name what they were made from (every file a run read, by path and
// SHA-256, and the command line), and --resume keeps a run only when its own
// settings, its inputs and the program are the same, saying why it redid
// the others; merge refuses a run made by another program.
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli.h"

namespace lavender {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;
using testing::run_lavender;
using testing::ScratchDir;

const std::string kSource = LAVENDER_SOURCE_DIR;

// A scenario beside its own copy of the smoke world, which a test may edit.
fs::path write_scenario(const ScratchDir& dir) {
  fs::copy_file(kSource + "/worlds/smoke.yaml", dir / "world.yaml");
  const fs::path file = dir / "scenario.yaml";
  std::ofstream(file) << "name: provenance\n"
                         "world: {file: world.yaml, set: [rows.length_m=2.5]}\n"
                         "runs: {count: 2}\n"
                         "monitors: {time_limit_s: 12}\n"
                         "perception: {segmenter: oracle}\n";
  return file;
}

nlohmann::json read_json(const fs::path& file) { return nlohmann::json::parse(testing::read_text(file)); }

TEST(ProvenanceCli, AResultNamesEveryFileItReadAndTheCommand) {
  ScratchDir dir("provenance_inputs");
  const fs::path scenario = write_scenario(dir);
  const std::string out = (dir / "out").string();
  ASSERT_EQ(run_lavender("run " + scenario.string() + " --out " + out).status, 0);
  const nlohmann::json result = read_json(dir / "out" / "run_00_seed_1" / "result.json");
  std::set<std::string> roles;
  for (const auto& e : result.at("inputs")) {
    roles.insert(e.at("role"));
    EXPECT_EQ(e.at("sha256").get<std::string>().size(), 64u) << e;
    EXPECT_TRUE(fs::path(e.at("path").get<std::string>()).is_absolute()) << e;
  }
  for (const char* role : {"scenario", "world", "urdf", "plant catalogue", "plant mesh"}) EXPECT_EQ(roles.count(role), 1u) << role;
  EXPECT_EQ(result.at("command").at(1), "run");
  const nlohmann::json summary = read_json(dir / "out" / "summary.json");
  EXPECT_EQ(summary.at("commands").size(), 1u);
  bool world_named = false;
  for (const auto& e : summary.at("inputs")) world_named |= e.at("path") == fs::absolute(dir / "world.yaml").string();
  EXPECT_TRUE(world_named) << summary.at("inputs");
}

TEST(ProvenanceCli, ResumeKeepsRunsWhoseOwnSettingsDidNotChange) {
  ScratchDir dir("provenance_count");
  const fs::path scenario = write_scenario(dir);
  const std::string run = "run " + scenario.string() + " --out " + (dir / "out").string();
  ASSERT_EQ(run_lavender(run).status, 0);
  const auto more = run_lavender(run + " --set runs.count=3 --resume");
  ASSERT_EQ(more.status, 0) << more.err;
  EXPECT_THAT(more.err, HasSubstr("run_00_seed_1: success (resumed)"));
  EXPECT_THAT(more.err, HasSubstr("run_01_seed_2: success (resumed)"));
  EXPECT_THAT(more.err, Not(HasSubstr("redone")));
  EXPECT_EQ(read_json(dir / "out" / "summary.json").at("runs"), 3);
  // Fewer runs: the one the plan no longer has goes.
  const auto fewer = run_lavender(run + " --set runs.count=1 --resume");
  ASSERT_EQ(fewer.status, 0) << fewer.err;
  EXPECT_FALSE(fs::exists(dir / "out" / "run_02_seed_3"));
  EXPECT_FALSE(fs::exists(dir / "out" / "run_01_seed_2"));
  // A setting of the run itself: redone, and said why.
  const auto faster = run_lavender(run + " --set runs.count=1 --set controller.v_max=0.4 --resume");
  ASSERT_EQ(faster.status, 0) << faster.err;
  EXPECT_THAT(faster.err, HasSubstr("run_00_seed_1: redone: its settings changed (controller.v_max)"));
}

TEST(ProvenanceCli, ResumeRedoesARunWhoseWorldFileChanged) {
  ScratchDir dir("provenance_world");
  const fs::path scenario = write_scenario(dir);
  const std::string run = "run " + scenario.string() + " --set runs.count=1 --out " + (dir / "out").string();
  ASSERT_EQ(run_lavender(run).status, 0);
  std::ofstream(dir / "world.yaml", std::ios::app) << "# edited: the same settings, another file\n";
  const auto r = run_lavender(run + " --resume");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("run_00_seed_1: redone: world (" + fs::absolute(dir / "world.yaml").string() + ") changed"));
}

TEST(ProvenanceCli, ResumeRedoesAndMergeRefusesARunOfAnotherProgram) {
  ScratchDir dir("provenance_software");
  const fs::path scenario = write_scenario(dir);
  const std::string run = "run " + scenario.string() + " --set runs.count=1 --out " + (dir / "out").string();
  ASSERT_EQ(run_lavender(run).status, 0);
  const fs::path result = dir / "out" / "run_00_seed_1" / "result.json";
  nlohmann::json j = read_json(result);
  j["software"]["version"] = "0.0.1";
  std::ofstream(result) << j.dump(2);
  const auto r = run_lavender(run + " --resume");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("run_00_seed_1: redone: made by"));
  EXPECT_EQ(read_json(result).at("software").at("version"), read_json(dir / "out" / "summary.json").at("software").at("version"));

  const std::string shard = (dir / "shard").string();
  ASSERT_EQ(run_lavender("run " + scenario.string() + " --set runs.count=1 --shard 1/1 --out " + shard).status, 0);
  const fs::path shard_result = dir / "shard" / "run_00_seed_1" / "result.json";
  j = read_json(shard_result);
  j["software"]["commit"] = "another";
  std::ofstream(shard_result) << j.dump(2);
  const auto m = run_lavender("merge " + shard + " --out " + (dir / "merged").string());
  EXPECT_EQ(m.status, 2) << m.err;
  EXPECT_THAT(m.err, HasSubstr("result.json: software: made by"));
}

}  // namespace
}  // namespace lavender
