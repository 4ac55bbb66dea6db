// Plant damage and the supervisor's interventions (docs/metrics.md), through
// the real program: a start aimed into the left row hits a plant; with a
// supervisor the run goes on to the row's end and says how often it was
// helped, how far it drove alone and what it damaged.
#include <cmath>
#include <filesystem>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli.h"

namespace lavender {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using ::testing::HasSubstr;
using testing::read_text;
using testing::run_lavender;
using testing::ScratchDir;

const std::string kSmoke = std::string(LAVENDER_SOURCE_DIR) + "/scenarios/smoke.yaml";
// From the centerline, aimed at the left row: the robot drives into a core within a second.
const std::string kIntoTheRow = " --set start.lateral_m.value=0 --set start.heading_deg.value=70";

json read_json(const fs::path& file) { return json::parse(read_text(file)); }

std::vector<json> events_of(const fs::path& file, const std::string& type) {
  std::vector<json> out;
  std::istringstream in(read_text(file));
  for (std::string line; std::getline(in, line);) {
    if (line.empty()) continue;
    json e = json::parse(line);
    if (e["type"] == type) out.push_back(e);
  }
  return out;
}

TEST(PlantDamage, ACleanRunDamagesNothing) {
  ScratchDir dir("damage_clean");
  const auto r = run_lavender("run " + kSmoke + " --out " + (dir / "out").string());
  ASSERT_EQ(r.status, 0) << r.err;
  const json result = read_json(dir / "out" / "run_00_seed_1" / "result.json");
  EXPECT_EQ(result["outcome"], "success");
  EXPECT_EQ(result["metrics"]["plants_damaged"], 0);
  EXPECT_FALSE(result.contains("supervisor")) << "off by default";
  EXPECT_TRUE(events_of(dir / "out" / "run_00_seed_1" / "events.jsonl", "damage").empty());
  const json summary = read_json(dir / "out" / "summary.json");
  EXPECT_EQ(summary["plants_damaged"], 0);
  EXPECT_FALSE(summary.contains("interventions"));
  EXPECT_THAT(read_text(dir / "out" / "table.md"), HasSubstr("| RMSE [m] | Plants damaged | Result |"));
}

TEST(PlantDamage, ARunThatHitsAPlantCountsItOnceAndEndsInACollision) {
  ScratchDir dir("damage_hit");
  const auto r = run_lavender("run " + kSmoke + kIntoTheRow + " --out " + (dir / "out").string());
  ASSERT_EQ(r.status, 0) << r.err;
  const fs::path run = dir / "out" / "run_00_seed_1";
  const json result = read_json(run / "result.json");
  EXPECT_EQ(result["outcome"], "collision");
  const int damaged = result["metrics"]["plants_damaged"];
  EXPECT_GE(damaged, 1);
  const auto damage = events_of(run / "events.jsonl", "damage");
  ASSERT_EQ(static_cast<int>(damage.size()), damaged);
  EXPECT_TRUE(damage[0]["index"].is_number_integer());
  const json summary = read_json(dir / "out" / "summary.json");
  EXPECT_EQ(summary["per_run"][0]["plants_damaged"], damaged);
  EXPECT_EQ(summary["plants_damaged"], damaged);
  EXPECT_THAT(read_text(dir / "out" / "table.md"), HasSubstr(" | " + std::to_string(damaged) + " | collision |"));
}

TEST(Supervisor, PutsTheRobotBackAndTheRunGoesOnToTheRowsEnd) {
  ScratchDir dir("supervisor_on");
  const auto r = run_lavender("run " + kSmoke + kIntoTheRow +
                              " --set supervisor.enabled=true --set supervisor.skip_m=0.8 --out " + (dir / "out").string());
  ASSERT_EQ(r.status, 0) << r.err;
  const fs::path run = dir / "out" / "run_00_seed_1";
  const json result = read_json(run / "result.json");
  EXPECT_EQ(result["outcome"], "success") << result["reason"];
  const json& s = result["supervisor"];
  const int n = s["interventions"];
  ASSERT_GE(n, 1);
  ASSERT_EQ(s["log"].size(), static_cast<std::size_t>(n));
  EXPECT_EQ(s["log"][0]["reason"], "collision");
  double skipped = 0, lost = 0;
  for (const json& i : s["log"]) {
    EXPECT_NEAR(i["resumed_s_m"].get<double>(),
                std::min(i["reached_s_m"].get<double>() + 0.8, result["row_length_m"].get<double>()), 1e-9);
    EXPECT_GE(i["time_lost_s"].get<double>(), 0.0);
    skipped += i["resumed_s_m"].get<double>() - i["reached_s_m"].get<double>();
    lost += i["time_lost_s"].get<double>();
  }
  const json& m = result["metrics"];
  const double autonomous = m["s_end_m"].get<double>() - m["s_start_m"].get<double>() - skipped;
  EXPECT_NEAR(s["autonomous_distance_m"].get<double>(), autonomous, 1e-9);
  EXPECT_NEAR(s["metres_per_intervention"].get<double>(), autonomous / n, 1e-9);
  EXPECT_NEAR(s["time_lost_s"].get<double>(), lost, 1e-9);
  // The carried stretch is neither sampled nor counted as driven.
  EXPECT_LT(m["rmse_samples"].get<int>(), std::floor((m["s_end_m"].get<double>() - m["s_start_m"].get<double>()) / 0.05));
  EXPECT_LT(m["path_m"].get<double>(), autonomous + 0.2);
  EXPECT_GE(m["plants_damaged"].get<int>(), 1);
  EXPECT_EQ(static_cast<int>(events_of(run / "events.jsonl", "intervention").size()), n);

  const json entry = read_json(dir / "out" / "summary.json")["per_run"][0];
  EXPECT_EQ(entry["interventions"], n);
  EXPECT_EQ(entry["autonomous_distance_m"], s["autonomous_distance_m"]);
  const std::string table = read_text(dir / "out" / "table.md");
  EXPECT_THAT(table, HasSubstr("| Plants damaged | Interventions | Result |"));
  EXPECT_THAT(table, HasSubstr(" | " + std::to_string(n) + " | success |"));
}

TEST(Supervisor, InACoverageRunTheMissionGoesOnThroughEveryCorridor) {
  ScratchDir dir("supervisor_coverage");
  const std::string coverage = std::string(LAVENDER_SOURCE_DIR) + "/scenarios/coverage_smoke.yaml";
  const auto r = run_lavender("run " + coverage + kIntoTheRow + " --set supervisor.enabled=true --out " +
                              (dir / "out").string());
  ASSERT_EQ(r.status, 0) << r.err;
  const json result = read_json(dir / "out" / "run_00_seed_1" / "result.json");
  EXPECT_EQ(result["outcome"], "success") << result["reason"];
  const json& c = result["coverage"];
  EXPECT_EQ(c["corridors_completed"], c["corridors_planned"]);
  const json& s = result["supervisor"];
  ASSERT_GE(s["interventions"].get<int>(), 1);
  EXPECT_EQ(s["log"][0]["leg"], 0) << "taken back in the first corridor";
  // The first corridor's driven part less the carried stretch, then the others whole.
  double driven = 0, skipped = 0;
  for (const json& leg : c["corridors"]) {
    driven += leg["metrics"]["s_end_m"].get<double>() - leg["metrics"]["s_start_m"].get<double>();
    EXPECT_GT(leg["metrics"]["rmse_samples"].get<int>(), 0);
  }
  for (const json& i : s["log"]) skipped += i["resumed_s_m"].get<double>() - i["reached_s_m"].get<double>();
  EXPECT_NEAR(s["autonomous_distance_m"].get<double>(), driven - skipped, 1e-9);
}

TEST(Supervisor, WithNoInterventionLeftTheFailureEndsTheRun) {
  ScratchDir dir("supervisor_none_left");
  const auto r = run_lavender("run " + kSmoke + kIntoTheRow +
                              " --set supervisor.enabled=true --set supervisor.max_interventions=0 --out " +
                              (dir / "out").string());
  ASSERT_EQ(r.status, 0) << r.err;
  const json result = read_json(dir / "out" / "run_00_seed_1" / "result.json");
  EXPECT_EQ(result["outcome"], "collision");
  EXPECT_EQ(result["supervisor"]["interventions"], 0);
  EXPECT_TRUE(result["supervisor"]["metres_per_intervention"].is_null());
}

TEST(Supervisor, BadSettingsAreRefusedBeforeAnyRun) {
  ScratchDir dir("supervisor_bad");
  for (const std::string& set : {std::string("supervisor.skip_m=0"), std::string("supervisor.max_interventions=-1"),
                                 std::string("supervisor.enabled=maybe")}) {
    const auto r = run_lavender("run " + kSmoke + " --set " + set + " --out " + (dir / "out").string());
    EXPECT_EQ(r.status, 2) << set << "\n" << r.err;
    EXPECT_THAT(r.err, HasSubstr("supervisor.")) << set;
    EXPECT_FALSE(fs::exists(dir / "out")) << set;
  }
}

}  // namespace
}  // namespace lavender
