// What a new user met, each through the program: values that should be
// refused are (exit 2 before any work, naming the key and the rule), numbers
// that are not there read as not there, and messages blame what the user
// changed.
#include <filesystem>
#include <fstream>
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
const std::string kSmoke = kSource + "/scenarios/smoke.yaml";
const std::string kWorld = kSource + "/worlds/smoke.yaml";

testing::CommandResult expect_bad(const std::string& args, const std::string& message) {
  const auto r = run_lavender(args);
  EXPECT_EQ(r.status, 2) << args << "\n" << r.err;
  EXPECT_THAT(r.err, HasSubstr(message)) << args;
  EXPECT_THAT(r.err, Not(HasSubstr("internal error"))) << args;
  return r;
}

TEST(InputChecksCli, DatasetLightingListsMustNameKinds) {
  ScratchDir dir("checks_lighting");
  const std::string out = (dir / "ds").string();
  expect_bad("dataset --worlds " + kWorld + " --frames 1 --lighting '' --out " + out, "--lighting: needs a value");
  expect_bad("dataset --worlds " + kWorld + " --frames 1 --lighting , --out " + out, "got an empty name in \",\"");
  expect_bad("dataset --worlds " + kWorld + " --frames 1 --lighting nominal, --out " + out, "an empty name");
  EXPECT_FALSE(fs::exists(dir / "ds"));
}

TEST(InputChecksCli, EmptyValuesAreRefusedNotTakenAsDefaults) {
  expect_bad("run " + kSmoke + " --set perception.segmenter= --out /tmp/never", "perception.segmenter: needs a value after '='");
  expect_bad("run " + kSmoke + " --set runs.count= --out /tmp/never", "runs.count: needs a value");
  expect_bad("train --data /tmp/none --out /tmp/never.pt --arch ''", "--arch: needs a value");
  // One prefix, not two.
  const auto r = expect_bad("run " + kSmoke + " -j", "lavender: run: -j needs a value N");
  EXPECT_THAT(r.err, Not(HasSubstr("lavender: lavender")));
}

TEST(InputChecksCli, AStartAtOrPastTheRowsEndIsRefused) {
  expect_bad("run " + kSmoke + " --set world.rows.length_m=4 --set start.s_m=5 --out /tmp/never",
             "--set: start.s_m: must be before the end of corridor 0 (4.000 m along it)");
  EXPECT_FALSE(fs::exists("/tmp/never"));
}

TEST(InputChecksCli, AScenarioNameMustBeAPlainFolderName) {
  expect_bad("run " + kSmoke + " --set name=../escape", "name: must be a plain folder name");
}

TEST(InputChecksCli, RenderRefusesAPoseOffTheTerrain) {
  ScratchDir dir("checks_pose");
  expect_bad("render " + kWorld + " --pose 100,100,0 --out " + (dir / "r").string(), "--pose: must be on the field's terrain");
  EXPECT_FALSE(fs::exists(dir / "r"));
}

TEST(InputChecksCli, ARunThatDrivesNoPartOfTheRowHasNoRmse) {
  ScratchDir dir("checks_norow");
  const auto r = run_lavender("run " + kSmoke + " --set world.rows.length_m=4 --set start.s_m=3.9 --out " +
                              (dir / "out").string());
  ASSERT_NE(r.status, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("no rmse (no part of the row driven)"));
  const auto result = nlohmann::json::parse(testing::read_text(dir / "out" / "run_00_seed_1" / "result.json"));
  EXPECT_TRUE(result.at("metrics").at("rmse_m").is_null()) << result.at("metrics");
  EXPECT_EQ(result.at("metrics").at("rmse_samples"), 0);
  const auto summary = nlohmann::json::parse(testing::read_text(dir / "out" / "summary.json"));
  EXPECT_TRUE(summary.at("per_run").at(0).at("rmse_m").is_null());
  EXPECT_THAT(testing::read_text(dir / "out" / "table.md"), HasSubstr("sampled every 0.050 m"));
}

TEST(InputChecksCli, AnEmptyShardSaysSoInWords) {
  ScratchDir dir("checks_empty_shard");
  const auto r = run_lavender("run " + kSmoke + " --shard 2/3 --out " + (dir / "s").string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("No runs."));
  EXPECT_THAT(r.out, Not(HasSubstr("0.000 m")));
  EXPECT_THAT(r.err, ::testing::ContainsRegex("done in [0-9]+\\.[0-9] s\n"));
  EXPECT_THAT(r.err, HasSubstr("0 of 1 run,"));
}

TEST(InputChecksCli, CountsAreWordedForOneAndMany) {
  ScratchDir dir("checks_counts");
  const auto r = run_lavender("run " + kSmoke + " -j 2 --set world.rows.length_m=2 --out " + (dir / "o").string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("1 run, 1 at a time"));
  const auto render = run_lavender("render " + kWorld + " --pose 0.5,0.7,0 --repeat 2 --out " + (dir / "r").string());
  ASSERT_EQ(render.status, 0) << render.err;
  EXPECT_THAT(render.out, HasSubstr("median of 2 frames after the first"));
}

TEST(InputChecksCli, MessagesBlameWhatTheUserChanged) {
  // A --set that breaks a rule of the world is named, not only the file.
  expect_bad("run " + kSmoke + " --set world.rows.length_m=0.3",
             "rows.length_m (0.3 m, set by --set world.rows.length_m=0.3)");
  // And one written in a run list's entry.
  ScratchDir dir("checks_blame");
  const fs::path listed = dir / "listed.yaml";
  std::ofstream(listed) << "world: {file: " << kWorld << "}\n"
                        << "runs: {list: [{seed: 1}, {seed: 2, set: [world.rows.length_m=0.3]}]}\n";
  expect_bad("run " + listed.string(), "set by " + listed.string() + ": runs.list[1].set world.rows.length_m=0.3");
  expect_bad("field " + kWorld + " --set world.rows.count=3 --out " + (dir / "f").string(),
             "without 'world.' (scenarios name them so): --set rows.count=3");
  expect_bad("run coverage_smoke --set world.rows.headland_m=3 --out " + (dir / "c").string(),
             "entry_offset_m + min_approach_m");
  expect_bad("regress " + kSource + "/results/baseline/smoke/table.md " + kSource + "/results/baseline/smoke",
             "lavender regress and compare take a results folder, its summary.json or its table.csv, not a .md file");
  expect_bad("run " + kSmoke + " --set robot.urdf=" + kSmoke, "not a URDF: no XML element in the file");
  expect_bad("run " + kSmoke + " --set perception.segmenter=nn --set perception.model=" + kSmoke,
             "not a readable model file (not a zip archive, as lavender train writes: it is a text file)");
}

}  // namespace
}  // namespace lavender
