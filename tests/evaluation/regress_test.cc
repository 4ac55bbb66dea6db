// regress.h and `lavender regress`: RMSE rises beyond and within the
// tolerance, lost successes, every input form, bad files, test cases that
// differ (refused) and settings that differ (listed), sweeps variant by
// variant, coverage runs corridor by corridor, plants damaged.
#include "lavender/evaluation/regress.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cli.h"
#include "../sim/fake_runs.h"
#include "lavender/common/error.h"
#include "lavender/io/files.h"
#include "lavender/sim/report.h"

namespace lavender::evaluation {
namespace {

using sim::Outcome;
using sim::RunResult;
using sim::write_batch_files;

using ::testing::HasSubstr;
using lavender::testing::run_lavender;
using lavender::testing::ScratchDir;
using sim::testing::fake_run;

std::vector<RunResult> runs_with(double r1, double r2, double r3) {
  // No trajectories: the results files do not need them.
  std::vector<RunResult> runs = {fake_run(0, r1, 8.26, true, Outcome::kSuccess, 0.5),
                                 fake_run(1, r2, 8.36, true, Outcome::kSuccess, 0.5),
                                 fake_run(2, r3, 8.14, true, Outcome::kSuccess, 0.5)};
  return runs;
}

class Regress : public ::testing::Test {
 protected:
  void write(const std::string& name, const std::vector<RunResult>& runs) {
    write_batch_files(dir / name, runs, {}, {}, 1.0, name);
  }
  ScratchDir dir{"regress"};
};

TEST_F(Regress, WithinToleranceIsOk) {
  write("base", runs_with(0.077, 0.073, 0.082));
  write("cur", runs_with(0.080, 0.079, 0.070));  // +3 mm, +6 mm, -12 mm
  const auto rep = regress(dir / "base", dir / "cur", {});
  EXPECT_FALSE(rep.regressed) << rep.text;
  ASSERT_EQ(rep.rows.size(), 5u);  // three runs, overall RMSE, success rate
  EXPECT_EQ(rep.rows[1].name, "test 2 (run_1_seed_2)");
  EXPECT_NEAR(*rep.rows[1].current - *rep.rows[1].baseline, 0.006, 1e-12);
  EXPECT_THAT(rep.text, HasSubstr("result: ok (5 rows)"));
}

TEST_F(Regress, RmseBeyondToleranceRegressesThatRow) {
  write("base", runs_with(0.077, 0.073, 0.082));
  write("cur", runs_with(0.077, 0.095, 0.082));  // test 2: +22 mm
  const auto rep = regress(dir / "base", dir / "cur", {.tol_rmse_m = 0.01});
  EXPECT_TRUE(rep.regressed);
  EXPECT_FALSE(rep.rows[0].regressed);
  EXPECT_TRUE(rep.rows[1].regressed);
  EXPECT_THAT(rep.rows[1].verdict, HasSubstr("REGRESSED"));
  EXPECT_FALSE(rep.rows[3].regressed) << "the mean rose by 7.3 mm only";
  EXPECT_THAT(rep.text, HasSubstr("+0.0220"));
  EXPECT_THAT(rep.text, HasSubstr("result: REGRESSED (1 of 5 rows)"));
  // A looser tolerance lets the same change pass.
  EXPECT_FALSE(regress(dir / "base", dir / "cur", {.tol_rmse_m = 0.025}).regressed);
}

TEST_F(Regress, ExactlyAtToleranceIsOk) {
  write("base", runs_with(0.077, 0.073, 0.082));
  write("cur", runs_with(0.087, 0.083, 0.092));  // +10 mm each: rounding must not flip it
  EXPECT_FALSE(regress(dir / "base", dir / "cur", {.tol_rmse_m = 0.01}).regressed);
}

TEST_F(Regress, LostSuccessRegressesEvenWithBetterRmse) {
  write("base", runs_with(0.077, 0.073, 0.082));
  auto cur = runs_with(0.05, 0.05, 0.05);
  cur[2].success = false;
  cur[2].reason = "collision";
  write("cur", cur);
  const auto rep = regress(dir / "base" / "summary.json", dir / "cur" / "summary.json", {});
  EXPECT_TRUE(rep.rows[2].regressed);
  EXPECT_THAT(rep.rows[2].verdict, HasSubstr("now fails (collision)"));
  EXPECT_TRUE(rep.rows[4].regressed);  // success rate 1 -> 2/3
  EXPECT_THAT(rep.text, HasSubstr("2/3 (67 %)"));
  // --tol-success means what it says for the matched runs too: a drop of
  // 1/3 within 0.5 lets the run that now fails pass, listed as failing.
  const auto tolerant = regress(dir / "base", dir / "cur", {.tol_rmse_m = 0.01, .tol_success = 0.5});
  EXPECT_FALSE(tolerant.rows[4].regressed);
  EXPECT_FALSE(tolerant.rows[2].regressed);
  EXPECT_THAT(tolerant.rows[2].verdict, HasSubstr("now fails (collision), within --tol-success"));
  EXPECT_FALSE(tolerant.regressed);
  // A drop past the tolerance flags both the rate and the run.
  const auto strict = regress(dir / "base", dir / "cur", {.tol_rmse_m = 0.01, .tol_success = 0.2});
  EXPECT_TRUE(strict.rows[4].regressed);
  EXPECT_TRUE(strict.rows[2].regressed);
}

TEST_F(Regress, TableCsvAndSummaryJsonAgree) {
  write("base", runs_with(0.077, 0.073, 0.082));
  write("cur", runs_with(0.077, 0.095, 0.082));
  const auto from_json = regress(dir / "base" / "summary.json", dir / "cur" / "summary.json", {});
  const auto from_csv = regress(dir / "base" / "table.csv", dir / "cur" / "table.csv", {});
  const auto mixed = regress(dir / "base" / "table.csv", dir / "cur", {});
  ASSERT_EQ(from_json.rows.size(), from_csv.rows.size());
  for (std::size_t i = 0; i < from_json.rows.size(); ++i) {
    EXPECT_EQ(from_json.rows[i].regressed, from_csv.rows[i].regressed) << i;
    EXPECT_EQ(from_json.rows[i].baseline, from_csv.rows[i].baseline) << i;  // exact: CSV keeps full precision
    EXPECT_EQ(from_json.rows[i].current, mixed.rows[i].current) << i;
  }
}

TEST_F(Regress, RunsMatchedByIdAndMissingRunsRegress) {
  write("base", runs_with(0.077, 0.073, 0.082));
  auto cur = runs_with(0.077, 0.073, 0.082);
  cur.erase(cur.begin() + 1);  // run_1 gone
  cur.push_back(fake_run(7, 0.2, 8, true, Outcome::kSuccess, 0.5));
  write("cur", cur);
  // Other runs are other test cases: refused, naming the file and the rule, unless asked.
  try {
    regress(dir / "base", dir / "cur", {});
    ADD_FAILURE() << "different runs compared";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr((dir / "cur" / "summary.json").string()));
    EXPECT_THAT(e.what(), HasSubstr("not the same test cases"));
    EXPECT_THAT(e.what(), HasSubstr("runs (ids and seeds)"));
    EXPECT_THAT(e.what(), HasSubstr("--allow-different-cases"));
  }
  const auto rep = regress(dir / "base", dir / "cur", {.allow_different_cases = true});
  EXPECT_THAT(rep.text, HasSubstr("test cases: DIFFERENT, compared anyway"));
  EXPECT_TRUE(rep.rows[1].regressed);
  EXPECT_THAT(rep.rows[1].verdict, HasSubstr("missing"));
  EXPECT_EQ(rep.rows[3].verdict, "new");
  EXPECT_FALSE(rep.rows[3].regressed);
}

TEST_F(Regress, BadFilesNameTheFile) {
  write("base", runs_with(0.077, 0.073, 0.082));
  auto expect_error = [&](const std::filesystem::path& p, const std::string& message) {
    try {
      regress(dir / "base", p, {});
      ADD_FAILURE() << "no error for " << p;
    } catch (const InputError& e) {
      EXPECT_THAT(e.what(), HasSubstr(p.string()));
      EXPECT_THAT(e.what(), HasSubstr(message));
    }
  };
  expect_error(dir / "absent.json", "no such file");
  io::write_file_atomic(dir / "zero.csv", "");
  expect_error(dir / "zero.csv", "the file is empty");
  std::filesystem::create_directories(dir / "empty");
  expect_error(dir / "empty", "holds neither summary.json, sweep.csv nor table.csv");
  io::write_file_atomic(dir / "bad.json", "{\"runs\": 3");
  expect_error(dir / "bad.json", "not valid JSON");
  io::write_file_atomic(dir / "huge.json", "{\"runs\": 1e999999}");  // beyond a double (found by tests/fuzz/)
  expect_error(dir / "huge.json", "not valid JSON");
  io::write_file_atomic(dir / "keys.json", "{\"runs\": 3, \"successes\": 3, \"success_rate\": 1}");
  expect_error(dir / "keys.json", "rmse_mean_m: missing");
  io::write_file_atomic(dir / "bad.csv", "a,b\n1,2\n");
  expect_error(dir / "bad.csv", "no column 'test'");
  io::write_file_atomic(dir / "cells.csv", "test,rmse_m,success,successes,runs\n1,abc,1,,\n");
  expect_error(dir / "cells.csv", "line 2: rmse_m: not a number");
}

TEST_F(Regress, CliExitsOneOnRegressionZeroWhenFineTwoOnBadInput) {
  write("base", runs_with(0.077, 0.073, 0.082));
  write("same", runs_with(0.077, 0.073, 0.082));
  write("worse", runs_with(0.077, 0.095, 0.082));
  const std::string base = (dir / "base").string();

  const auto fine = run_lavender("regress " + base + " " + (dir / "same").string());
  EXPECT_EQ(fine.status, 0) << fine.out << fine.err;
  EXPECT_THAT(fine.out, HasSubstr("result: ok"));

  const auto worse = run_lavender("regress " + base + " " + (dir / "worse" / "table.csv").string());
  EXPECT_EQ(worse.status, 1) << worse.err;
  EXPECT_THAT(worse.out, HasSubstr("REGRESSED"));
  EXPECT_THAT(worse.out, HasSubstr("test 2 (run_1_seed_2)"));

  const auto loose = run_lavender("regress " + base + " " + (dir / "worse").string() + " --tol-rmse 0.03");
  EXPECT_EQ(loose.status, 0) << loose.out << loose.err;

  const auto missing = run_lavender("regress " + base + " " + (dir / "nope.json").string());
  EXPECT_EQ(missing.status, 2);
  EXPECT_THAT(missing.err, HasSubstr((dir / "nope.json").string()));

  EXPECT_EQ(run_lavender("regress " + base + " " + base + " --tol-rmse -1").status, 2);
  EXPECT_EQ(run_lavender("regress " + base + " " + base + " --tol-success x").status, 2);
  EXPECT_EQ(run_lavender("regress " + base).status, 2);
}

}  // namespace
}  // namespace lavender::evaluation
