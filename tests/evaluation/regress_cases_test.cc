// regress.h on what makes results comparable: test cases that differ are
// refused (or compared when asked), other settings listed, timing and
// provenance never; sweeps variant by variant; coverage runs corridor by
// corridor; plants damaged. Synthetic results written by the program's own
// writers (sim::write_batch_files, write_run_files, sweep_csv).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "../sim/fake_runs.h"
#include "cli.h"
#include "fake_results.h"
#include "lavender/common/error.h"
#include "lavender/evaluation/regress.h"
#include "lavender/io/files.h"
#include "lavender/sim/report.h"
#include "lavender/sim/sweep_report.h"

namespace lavender::evaluation {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using lavender::testing::run_lavender;
using lavender::testing::ScratchDir;
using sim::RunResult;
using sim::testing::fake_run;
using nlohmann::json;

const std::string kSource = LAVENDER_SOURCE_DIR;

// A configuration as used, with the keys that define test cases and some that do not.
json config(const std::string& mode = "paper", const std::string& world_set = "rows.length_m=6") {
  return {{"name", "smoke"},
          {"world", {{"file", "worlds/smoke.yaml"}, {"seed", 1}, {"set", {world_set}}}},
          {"corridors", {0}},
          {"runs", {{"count", 2}, {"seed", 1}, {"type", "smoke"}}},
          {"start", {{"s_m", 0.3}}},
          {"controller", {{"mode", mode}, {"v_max", 0.5}}},
          {"perception", {{"segmenter", "oracle"}}}};
}

std::vector<RunResult> two_runs(double r1, double r2) {
  std::vector<RunResult> runs = {fake_run(0, r1, 5.5), fake_run(1, r2, 5.5)};
  for (RunResult& r : runs) r.trajectory.clear();
  return runs;
}

class RegressCases : public ::testing::Test {
 protected:
  std::filesystem::path write(const std::string& name, const std::vector<RunResult>& runs, const json& used,
                              double wall = 1.0) {
    sim::write_batch_files(dir / name, runs, {{"name", "smoke"}}, used, wall, name);
    return dir / name;
  }
  ScratchDir dir{"regress_cases"};
};

TEST_F(RegressCases, OtherWorldIsAnotherTestCaseRefusedUnlessAsked) {
  const auto base = write("base", two_runs(0.02, 0.03), config());
  const auto cur = write("cur", two_runs(0.02, 0.03), config("paper", "rows.length_m=9"));
  try {
    regress(base, cur, {});
    ADD_FAILURE() << "other world compared";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr((cur / "summary.json").string()));
    EXPECT_THAT(e.what(), HasSubstr("world.set: [\"rows.length_m=6\"] vs [\"rows.length_m=9\"]"));
    EXPECT_THAT(e.what(), HasSubstr("rule: regress compares results of the same scenario name, world"));
  }
  const auto cli = run_lavender("regress " + base.string() + " " + cur.string());
  EXPECT_EQ(cli.status, 2) << cli.out;
  EXPECT_THAT(cli.err, HasSubstr("not the same test cases"));
  const auto anyway = run_lavender("regress " + base.string() + " " + cur.string() + " --allow-different-cases");
  EXPECT_EQ(anyway.status, 0) << anyway.out << anyway.err;
  EXPECT_THAT(anyway.out, HasSubstr("test cases: DIFFERENT, compared anyway (--allow-different-cases):\n  world.set"));
}

TEST_F(RegressCases, CommittedBaselinesOfOtherScenariosAreRefused) {
  // A smoke result against the coverage_smoke baseline; paper_sim's against smoke's.
  const std::string b = kSource + "/results/baseline/";
  for (const auto& [base, cur] : {std::pair{"coverage_smoke", "smoke"}, std::pair{"paper_sim", "smoke"}}) {
    const auto r = run_lavender("regress " + b + base + " " + b + cur);
    EXPECT_EQ(r.status, 2) << base << " vs " << cur << ":\n" << r.out;
    EXPECT_THAT(r.err, HasSubstr("not the same test cases"));
    EXPECT_THAT(r.err, HasSubstr("name: \"" + std::string(base) + "\" vs \"smoke\""));
  }
  // A baseline against itself: the same test cases, the same settings.
  const auto self = run_lavender("regress " + b + "paper_sim " + b + "paper_sim");
  EXPECT_EQ(self.status, 0) << self.err;
  EXPECT_THAT(self.out, HasSubstr("test cases: the same\nsettings: the same\n"));
  EXPECT_THAT(self.out, HasSubstr("result: ok"));
}

TEST_F(RegressCases, OtherSettingsAreListedTimingAndProvenanceNever) {
  const auto base = write("base", two_runs(0.02, 0.03), config());
  auto faster = two_runs(0.02, 0.03);
  for (RunResult& r : faster) r.wall_seconds *= 3, r.timing.render_s *= 2;
  const auto timing_only = write("timing", faster, config(), 42.0);  // other wall and timing, same settings
  const auto same = regress(base, timing_only, {});
  EXPECT_FALSE(same.regressed) << same.text;
  EXPECT_TRUE(same.setting_differences.empty());
  EXPECT_THAT(same.text, HasSubstr("settings: the same"));
  EXPECT_THAT(same.text, Not(HasSubstr("differ")));

  const auto robust = write("robust", two_runs(0.01, 0.01), config("robust"));
  const auto rep = regress(base, robust, {});
  EXPECT_FALSE(rep.regressed) << rep.text;
  ASSERT_EQ(rep.setting_differences.size(), 1u);
  EXPECT_EQ(rep.setting_differences[0].key, "controller.mode");
  EXPECT_THAT(rep.text, HasSubstr("settings that differ (what is compared):\n  controller.mode: \"paper\" -> \"robust\"\n"));
  EXPECT_EQ(rep.json["setting_differences"][0]["current"], "\"robust\"");
}

TEST_F(RegressCases, PlantsDamagedRiseIsARegressionAbsenceIsNot) {
  auto runs = two_runs(0.02, 0.03);
  const auto base = write("base", runs, config());
  runs[1].metrics.plants_damaged = 2;
  const auto cur = write("cur", runs, config());
  const auto rep = regress(base, cur, {});
  EXPECT_TRUE(rep.rows[1].regressed);
  EXPECT_THAT(rep.rows[1].verdict, HasSubstr("plants damaged 0 -> 2"));
  EXPECT_FALSE(regress(base, cur, {.tol_damage = 2}).regressed);
  // An older summary without the field: not compared.
  json old = json::parse(io::read_file(base / "summary.json", "summary.json"));
  for (json& e : old["per_run"]) e.erase("plants_damaged");
  std::filesystem::create_directories(dir / "old");
  io::write_file_atomic(dir / "old" / "summary.json", old.dump());
  EXPECT_FALSE(regress(dir / "old", cur, {}).regressed);
}

TEST_F(RegressCases, SweepsAreComparedVariantByVariant) {
  auto sweep = [&](const std::string& name, double rmse_b) {
    std::vector<sim::VariantResult> variants = {{{{"controller.v_max", "0.4"}}, two_runs(0.02, 0.03)},
                                                {{{"controller.v_max", "0.6"}}, two_runs(0.04, rmse_b)}};
    return testing::write_sweep(dir / name, variants, config());
  };
  const auto base = sweep("base", 0.05), cur = sweep("cur", 0.08);
  const auto rep = regress(base, cur, {});
  EXPECT_TRUE(rep.regressed);
  for (const RegressRow& row : rep.rows) {
    const bool second = row.variant == "variant_001 (controller.v_max=0.6)";
    EXPECT_TRUE(second || row.variant == "variant_000 (controller.v_max=0.4)") << row.variant;
    EXPECT_EQ(row.regressed, second && (row.name == "test 2 (run_1_seed_2)" || row.name == "overall RMSE")) << row.name;
  }
  EXPECT_THAT(rep.text, HasSubstr("[variant_001 (controller.v_max=0.6)]"));
  // A sweep against a batch is refused.
  EXPECT_THROW(regress(base, base / "variant_000", {}), InputError);
  EXPECT_FALSE(regress(base, base, {}).regressed);
}

// A coverage run with three corridors.
RunResult coverage_run(double rmse1, double heading1, bool completed2) {
  RunResult r = fake_run(0, 0.05, 14);
  r.type = "coverage";
  sim::CoverageResult c;
  c.corridors_planned = 3;
  c.corridors_completed = completed2 ? 3 : 2;
  c.turns = 2;
  for (int leg = 0; leg < 3; ++leg) {
    sim::CorridorResult k;
    k.leg = leg, k.corridor = leg, k.direction = leg % 2 ? -1 : 1;
    k.success = leg < 2 || completed2;
    k.outcome = k.success ? sim::Outcome::kSuccess : sim::Outcome::kRowLost;
    k.reason = sim::outcome_name(k.outcome);
    k.phase = "row";
    k.metrics.rmse_m = leg == 1 ? rmse1 : 0.04;
    k.metrics.rmse_samples = 90;
    k.entry_lateral_m = leg == 0 ? std::nan("") : -0.001;
    k.entry_heading_deg = leg == 0 ? std::nan("") : (leg == 1 ? heading1 : -0.4);
    c.corridors.push_back(k);
  }
  r.coverage = c;
  return r;
}

TEST_F(RegressCases, CoverageRunsCorridorByCorridor) {
  // The baseline as committed ones are: summary and tables only (corridors
  // from table.md); the current one with its run folder (from result.json).
  const auto base = write("base", {coverage_run(0.013, -1.2, true)}, config());
  const RunResult now = coverage_run(0.031, -12.0, false);
  const auto cur = write("cur", {now}, config());
  sim::write_run_files(cur / now.id, now, 8);
  const auto rep = regress(base, cur, {});
  EXPECT_TRUE(rep.regressed);
  std::vector<std::string> flagged;
  for (const RegressRow& row : rep.rows) {
    if (row.regressed) flagged.push_back(row.name + ": " + row.verdict);
  }
  EXPECT_THAT(flagged, ::testing::ElementsAre(
                           "test 1 (run_0_seed_1) corridor 1 (leg 1): REGRESSED: RMSE rose by more than the tolerance; "
                           "entry heading error 1.2 -> 12.0 deg",
                           "test 1 (run_0_seed_1) corridor 2 (leg 2): REGRESSED: no longer completed (row_lost)"));
  const auto loose = regress(base, cur, {.tol_rmse_m = 0.02, .tol_entry_heading_deg = 11});
  for (const RegressRow& row : loose.rows) {
    if (row.name.find("corridor 1") != std::string::npos) {
      EXPECT_FALSE(row.regressed) << row.verdict;
    }
  }
  EXPECT_FALSE(regress(base, base, {}).regressed);
}

}  // namespace
}  // namespace lavender::evaluation
