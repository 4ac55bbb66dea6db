// Features together, not only alone: every cell of {one row, coverage} x
// {plain, --bag, --video, --bag --video} x {paper, robust} x {oracle, nn}
// runs to an outcome that is not an error and leaves files that read back
// (a coverage run with a video once failed on the headland's missing masks).
// Each world is one sweep over the 16 cells on shared workers; then sharding,
// merging and --resume over the one-row cells. The one-row cells run a
// second time with a supervisor and a start aimed into the row, so that the
// recorders see the robot put back mid-run.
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
using testing::run_lavender;
using testing::ScratchDir;

const std::string kSource = LAVENDER_SOURCE_DIR;

// The matrix's four keys, crossed: 16 variants.
const char* kMatrix =
    "sweep:\n"
    "  mode: grid\n"
    "  keys:\n"
    "    - {key: loop.record_bag, values: [false, true]}\n"
    "    - {key: loop.record_video, values: [false, true]}\n"
    "    - {key: controller.mode, values: [paper, robust]}\n"
    "    - {key: perception.segmenter, values: [oracle, nn]}\n";

fs::path write_one_row(const ScratchDir& dir) {
  const fs::path file = dir / "one_row.yaml";
  std::ofstream(file) << "name: one_row\n"
                         "world: {file: " + kSource + "/worlds/smoke.yaml, set: [rows.length_m=2.5]}\n"
                         "corridors: [0]\n"
                         "runs: {list: [{seed: 1}, {seed: 2, set: [supervisor.enabled=true, start.heading_deg.kind=fixed,"
                         " start.heading_deg.value=70]}]}\n"
                         "monitors: {time_limit_s: 12}\n"
                      << kMatrix;
  return file;
}

fs::path write_coverage(const ScratchDir& dir) {
  const fs::path file = dir / "coverage.yaml";
  std::ofstream(file) << "name: coverage\n"
                         "world: {file: " + kSource + "/worlds/smoke.yaml, set: [rows.count=3, rows.length_m=3, rows.headland_m=5]}\n"
                         "runs: {count: 1, seed: 1, type: coverage}\n"
                         "monitors: {time_limit_s: 120}\n"
                         "coverage: {pattern: serpentine, count: 2}\n"
                      << kMatrix;
  return file;
}

bool starts_with(const fs::path& file, const std::string& magic, std::size_t at = 0) {
  const std::string text = testing::read_text(file);
  return text.size() >= at + magic.size() && text.compare(at, magic.size(), magic) == 0;
}

// One run of a cell: an outcome that is not an error, its files, a bag or a
// video exactly where its cell asks for one, and a supervisor's report
// exactly where the run had one. Returns its interventions.
int check_run(const fs::path& run, bool coverage, bool supervised) {
  SCOPED_TRACE(run.string());
  const nlohmann::json result = nlohmann::json::parse(testing::read_text(run / "result.json"));
  const nlohmann::json& config = result.at("config_used");
  EXPECT_NE(result.at("outcome"), "error") << result.at("reason");
  EXPECT_TRUE(fs::file_size(run / "trajectory.csv") > 0);
  EXPECT_TRUE(fs::exists(run / "events.jsonl"));
  EXPECT_TRUE(fs::exists(run / "trajectory.png"));
  EXPECT_EQ(result.contains("coverage"), coverage);
  const bool bag = config.at("loop").at("record_bag"), video = config.at("loop").at("record_video");
  EXPECT_EQ(fs::exists(run / "run.bag"), bag);
  EXPECT_EQ(fs::exists(run / "run.mp4"), video);
  if (bag) {
    EXPECT_TRUE(starts_with(run / "run.bag", "#ROSBAG V2.0"));
  }
  if (video) {
    EXPECT_TRUE(starts_with(run / "run.mp4", "ftyp", 4)) << "an MP4 file";
  }
  EXPECT_FALSE(fs::exists(run / "run.part.mp4"));
  EXPECT_FALSE(fs::exists(run / "run.bag.part"));
  EXPECT_EQ(result.contains("supervisor"), supervised);
  return supervised && result.contains("supervisor") ? result.at("supervisor").at("interventions").get<int>() : 0;
}

// Every variant's runs (check_run); the one-row cells' second run is supervised.
void check_cells(const fs::path& out, bool coverage) {
  const nlohmann::json sweep_values = nlohmann::json::parse(testing::read_text(out / "variant_000" / "summary.json"));
  ASSERT_TRUE(sweep_values.contains("runs"));
  int interventions = 0;
  for (int v = 0; v < 16; ++v) {
    char id[32];
    std::snprintf(id, sizeof id, "variant_%03d", v);
    check_run(out / id / "run_00_seed_1", coverage, false);
    if (!coverage) interventions += check_run(out / id / "run_01_seed_2", coverage, true);
  }
  if (!coverage) {
    EXPECT_GE(interventions, 8) << "most supervised cells' robots are put back at least once";
  }
}

TEST(FeatureMatrix, OneRowCellsRunShardMergeAndResume) {
  ScratchDir dir("matrix_row");
  const fs::path scenario = write_one_row(dir);
  const std::string whole = (dir / "whole").string();
  const auto r = run_lavender("run " + scenario.string() + " -j 2 --out " + whole);
  ASSERT_EQ(r.status, 0) << r.err;
  check_cells(dir / "whole", false);

  // Two shards at -j 2 and -j 1, merged: the same sweep table.
  for (const char* k : {"1", "2"}) {
    const std::string part = (dir / (std::string("shard") + k)).string();
    const auto s = run_lavender("run " + scenario.string() + " --shard " + k + "/2 -j " + k + " --out " + part);
    ASSERT_EQ(s.status, 0) << s.err;
  }
  const auto m = run_lavender("merge " + (dir / "shard1").string() + " " + (dir / "shard2").string() + " --out " +
                              (dir / "merged").string());
  ASSERT_EQ(m.status, 0) << m.err;
  EXPECT_EQ(testing::read_text(dir / "merged" / "sweep.csv"), testing::read_text(dir / "whole" / "sweep.csv"));
  check_cells(dir / "merged", false);

  // --resume redoes nothing and leaves the same files.
  const auto resumed = run_lavender("run " + scenario.string() + " -j 2 --resume --out " + whole);
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_THAT(resumed.err, HasSubstr("(resumed)"));
  EXPECT_THAT(resumed.err, ::testing::Not(HasSubstr("redone")));
  EXPECT_THAT(resumed.err, ::testing::Not(HasSubstr("set-up")));
  check_cells(dir / "whole", false);
}

TEST(FeatureMatrix, CoverageCellsRunWithBagsAndVideos) {
  ScratchDir dir("matrix_coverage");
  const fs::path scenario = write_coverage(dir);
  const auto r = run_lavender("run " + scenario.string() + " -j 2 --out " + (dir / "out").string());
  ASSERT_EQ(r.status, 0) << r.err;
  check_cells(dir / "out", true);
}

}  // namespace
}  // namespace lavender
