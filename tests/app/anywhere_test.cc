// `lavender run` from a folder outside the repository: paths in a scenario
// resolve against its own folder, then the search path (config/search_path.h).
#include <cstdlib>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli.h"

namespace lavender {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using testing::read_text;
using testing::run_lavender_in;
using testing::ScratchDir;

// A short oracle run on the shipped smoke world.
constexpr const char* kScenario =
    "world: {file: worlds/smoke.yaml, set: [rows.length_m=4]}\n"
    "runs: {count: 1}\n"
    "perception: {segmenter: oracle}\n"
    "monitors: {time_limit_s: 4}\n";

TEST(RunAnywhere, AScenarioInAnotherFolderFindsTheShippedWorld) {
  ScratchDir dir("anywhere");
  std::ofstream(dir / "my.yaml") << kScenario;
  const auto r = run_lavender_in(dir.path(), "run my.yaml");
  ASSERT_EQ(r.status, 0) << r.err;
  // Results go under the working folder by default.
  const auto summary = nlohmann::json::parse(read_text(dir / "results/my/summary.json"));
  EXPECT_EQ(summary.at("runs").get<int>(), 1);
  EXPECT_TRUE(fs::exists(dir / "results/my/run_00_seed_1/trajectory.csv"));
}

TEST(RunAnywhere, AWorldBesideTheScenarioWinsOverTheShippedOne) {
  ScratchDir dir("beside");
  fs::create_directories(dir / "worlds");
  // Not a world spec: reading it must fail, which shows it was the one found.
  std::ofstream(dir / "worlds/smoke.yaml") << "rows: {count: -3}\n";
  std::ofstream(dir / "my.yaml") << kScenario;
  const auto r = run_lavender_in(dir.path(), "run my.yaml");
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.err, HasSubstr("worlds/smoke.yaml: rows.count"));
}

TEST(RunAnywhere, ABareNameIsAShippedScenario) {
  ScratchDir dir("bare");
  const auto r = run_lavender_in(dir.path(), "run smoke --out out");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir / "out/table.md"));
}

TEST(RunAnywhere, AMissingWorldListsThePlacesSearched) {
  ScratchDir dir("missing");
  std::ofstream(dir / "my.yaml") << "world: {file: worlds/nope.yaml}\n";
  const auto r = run_lavender_in(dir.path(), "run my.yaml --out out");
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.err, HasSubstr("my.yaml: world.file: no such world file, got worlds/nope.yaml (searched: worlds/nope.yaml, "));
  EXPECT_THAT(r.err, HasSubstr(std::string(LAVENDER_SOURCE_DIR) + "/worlds/nope.yaml"));
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(RunAnywhere, LavenderPathComesBeforeTheSourceTree) {
  ScratchDir dir("path");
  fs::create_directories(dir / "data/worlds");
  fs::create_directories(dir / "work");
  std::ofstream(dir / "data/worlds/smoke.yaml") << "rows: {count: -3}\n";
  std::ofstream(dir / "work/my.yaml") << kScenario;
  ::setenv("LAVENDER_PATH", (dir / "data").c_str(), 1);
  const auto r = run_lavender_in(dir / "work", "run my.yaml");
  ::unsetenv("LAVENDER_PATH");
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.err, HasSubstr((dir / "data/worlds/smoke.yaml").string() + ": rows.count"));
}

}  // namespace
}  // namespace lavender
