// Batches: a run that fails is recorded with its reason while the others go
// on; finished runs are resumed, not redone.
#include "lavender/sim/batch.h"

#include <fstream>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cli.h"
#include "lavender/perception/label_segmenters.h"
#include "lavender/sim/plan.h"

namespace lavender::sim {
namespace {

using ::testing::HasSubstr;

const std::string kRoot = LAVENDER_SOURCE_DIR;

std::string read(const std::filesystem::path& p) { return testing::read_text(p); }

std::vector<RunPlan> two_short_runs() {
  Plan plan = make_plan(kRoot + "/scenarios/smoke.yaml", {"monitors.time_limit_s=2", "runs.count=2"});
  return plan.variants.at(0).runs;
}

TEST(Batch, AFailingRunIsRecordedAndTheOthersGoOn) {
  testing::ScratchDir dir("batch_fail");
  auto runs = two_short_runs();
  runs[0].corridor = 99;  // past plan validation: the run itself throws
  const auto results = run_batch(runs, dir.path(), {.jobs = 2}, perception::make_basic_segmenter);
  ASSERT_EQ(results.size(), 2u);
  EXPECT_EQ(results[0].outcome, Outcome::kError);
  EXPECT_FALSE(results[0].success);
  EXPECT_THAT(results[0].reason, HasSubstr("error: "));
  EXPECT_FALSE(std::filesystem::exists(dir / (runs[0].id + "/result.json")));
  EXPECT_NE(results[1].outcome, Outcome::kError) << results[1].reason;
  EXPECT_GT(results[1].sim_seconds, 1.9);
  EXPECT_TRUE(std::filesystem::exists(dir / (runs[1].id + "/result.json")));
}

TEST(Batch, ResumeSkipsFinishedRunsWithTheSameConfiguration) {
  testing::ScratchDir dir("batch_resume");
  auto runs = two_short_runs();
  const auto first = run_batch(runs, dir.path(), {}, perception::make_basic_segmenter);
  const std::string trajectory = read(dir / (runs[1].id + "/trajectory.csv"));
  std::filesystem::remove(dir / (runs[1].id + "/trajectory.csv"));  // a redone run would write it again

  const auto resumed = run_batch(runs, dir.path(), {.resume = true}, perception::make_basic_segmenter);
  EXPECT_FALSE(std::filesystem::exists(dir / (runs[1].id + "/trajectory.csv")));
  EXPECT_EQ(resumed[1].metrics.rmse_m, first[1].metrics.rmse_m);
  EXPECT_EQ(resumed[1].reason, first[1].reason);

  // A changed configuration is run again.
  runs[1].config_used["controller"]["window"] = 4;
  run_batch(runs, dir.path(), {.resume = true}, perception::make_basic_segmenter);
  EXPECT_EQ(read(dir / (runs[1].id + "/trajectory.csv")), trajectory);
}

}  // namespace
}  // namespace lavender::sim
