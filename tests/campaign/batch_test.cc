// Batches on long-lived workers: N runs in flight across variants, a failed
// or killed run recorded with its reason while the others go on, a hung
// worker killed and replaced, and the same bytes whatever -j, the order
// runs finish in, or a resume after a kill.
#include "lavender/campaign/batch.h"

#include <algorithm>
#include <csignal>
#include <fstream>
#include <map>
#include <set>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cli.h"
#include "lavender/common/error.h"
#include "lavender/perception/label_segmenters.h"
#include "lavender/campaign/plan.h"

namespace lavender::campaign {

using sim::Outcome;
using sim::RunResult;
using sim::SegmenterFactory;
using sim::read_trajectory_csv;
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

const std::string kRoot = LAVENDER_SOURCE_DIR;

std::string read(const fs::path& p) { return testing::read_text(p); }

// Short oracle runs on the smoke world: `count` runs of `seconds` each.
Plan smoke_plan(int count, double seconds) {
  return make_plan(kRoot + "/scenarios/smoke.yaml",
                   {"monitors.time_limit_s=" + std::to_string(seconds), "runs.count=" + std::to_string(count)});
}

// A sweep of `variants` one-run variants (controller.v_max), each on its own field.
Plan sweep_plan(const testing::ScratchDir& dir, int variants) {
  const fs::path file = dir / "sweep.yaml";
  std::ofstream(file) << "name: sweep\n"
                         "world: {file: " << kRoot << "/worlds/smoke.yaml, seed_per_run: true, set: [rows.length_m=6]}\n"
                         "corridors: [0]\n"
                         "runs: {count: 1}\n"
                         "monitors: {time_limit_s: 1.5}\n"
                         "perception: {segmenter: oracle}\n"
                         "sweep: {mode: random, samples: " << variants << ", keys: [{key: controller.v_max, min: 0.3, max: 0.5}]}\n";
  return make_plan(file, {});
}

std::vector<BatchItem> all_items(const Plan& plan, const fs::path& out) {
  std::vector<BatchItem> items;
  for (const Variant& v : plan.variants) {
    const auto more = batch_items(v.runs, out / v.id, v.id + "/");
    items.insert(items.end(), more.begin(), more.end());
  }
  return items;
}

// Every run's trajectory.csv and events.jsonl under `out`, by item.
std::vector<std::string> run_files(const std::vector<BatchItem>& items) {
  std::vector<std::string> files;
  for (const BatchItem& item : items) files.push_back(read(item.dir / "trajectory.csv") + read(item.dir / "events.jsonl"));
  return files;
}

TEST(Batch, AFailingRunIsRecordedAndTheOthersGoOn) {
  testing::ScratchDir dir("batch_fail");
  Plan plan = smoke_plan(2, 2);
  auto& runs = plan.variants.at(0).runs;
  runs[0].corridor = 99;  // past plan validation: the run itself throws
  const auto items = batch_items(runs, dir.path());
  const auto results = run_batch(items, {.jobs = 2}, perception::make_basic_segmenter);
  ASSERT_EQ(results.size(), 2u);
  EXPECT_EQ(results[0].outcome, Outcome::kError);
  EXPECT_FALSE(results[0].success);
  EXPECT_THAT(results[0].reason, HasSubstr("error: "));
  EXPECT_FALSE(fs::exists(items[0].dir / "result.json"));
  EXPECT_TRUE(fs::exists(items[0].dir / "error.txt"));
  EXPECT_NE(results[1].outcome, Outcome::kError) << results[1].reason;
  EXPECT_GT(results[1].sim_seconds, 1.9);
  EXPECT_TRUE(fs::exists(items[1].dir / "result.json"));
  // The worker sent the trajectory as trajectory.csv holds it.
  EXPECT_EQ(results[1].trajectory.size(), read_trajectory_csv(items[1].dir / "trajectory.csv").size());
}

TEST(Batch, ResumeSkipsFinishedRunsWithTheSameConfiguration) {
  testing::ScratchDir dir("batch_resume");
  Plan plan = smoke_plan(2, 2);
  auto& runs = plan.variants.at(0).runs;
  const auto items = batch_items(runs, dir.path());
  const auto first = run_batch(items, {}, perception::make_basic_segmenter);
  const std::string trajectory = read(items[1].dir / "trajectory.csv");
  fs::remove(items[1].dir / "trajectory.csv");  // a redone run would write it again

  const auto resumed = run_batch(items, {.resume = true}, perception::make_basic_segmenter);
  EXPECT_FALSE(fs::exists(items[1].dir / "trajectory.csv"));
  EXPECT_EQ(resumed[1].metrics.rmse_m, first[1].metrics.rmse_m);
  EXPECT_EQ(resumed[1].reason, first[1].reason);

  // A changed configuration is run again.
  runs[1].config_used["controller"]["window"] = 4;
  run_batch(items, {.resume = true}, perception::make_basic_segmenter);
  EXPECT_EQ(read(items[1].dir / "trajectory.csv"), trajectory);
}

TEST(Batch, KeepsNRunsInFlightAcrossVariants) {
  testing::ScratchDir dir("batch_across");
  const Plan plan = sweep_plan(dir, 4);
  ASSERT_EQ(plan.variants.size(), 4u);
  const auto items = all_items(plan, dir / "out");
  int in_flight = 0, most = 0;
  std::vector<std::size_t> started;
  BatchOptions options{.jobs = 2};
  options.on_start = [&](std::size_t item) {
    started.push_back(item);
    most = std::max(most, ++in_flight);
  };
  Batch batch(items, options, perception::make_basic_segmenter);
  std::set<std::size_t> finished;
  batch.run([&](std::size_t item, RunResult&& r, bool) {
    --in_flight;
    finished.insert(item);
    EXPECT_NE(r.outcome, Outcome::kError) << r.reason;
  });
  EXPECT_EQ(most, 2);  // variants 0 and 1 at once: one run each, two workers
  EXPECT_EQ(started, (std::vector<std::size_t>{0, 1, 2, 3}));  // handed out in list order
  EXPECT_EQ(finished.size(), 4u);
}

TEST(Batch, AKilledWorkerIsRecordedAndReplacedAndTheRestFinish) {
  testing::ScratchDir dir("batch_kill");
  const Plan plan = sweep_plan(dir, 4);
  const auto items = all_items(plan, dir / "out");
  BatchOptions options{.jobs = 2};
  std::set<int> killed;
  options.on_progress = [&](std::size_t item, int pid, double sim_s) {
    if (item == 1 && sim_s >= 1.0 && killed.insert(pid).second) ::kill(pid, SIGKILL);
  };
  const auto results = run_batch(items, options, perception::make_basic_segmenter);
  ASSERT_EQ(killed.size(), 1u);
  EXPECT_EQ(results[1].outcome, Outcome::kError);
  EXPECT_THAT(results[1].reason, HasSubstr("crashed (signal 9"));
  EXPECT_FALSE(fs::exists(items[1].dir / "result.json"));
  for (std::size_t i : {0, 2, 3}) {
    EXPECT_NE(results[i].outcome, Outcome::kError) << i << ": " << results[i].reason;
    EXPECT_TRUE(fs::exists(items[i].dir / "result.json")) << i;
  }
}

TEST(Batch, AHungWorkerIsKilledAndReplaced) {
  testing::ScratchDir dir("batch_hang");
  const Plan plan = sweep_plan(dir, 3);
  const auto items = all_items(plan, dir / "out");
  // Long enough that a healthy run on a busy machine always reports in time.
  BatchOptions options{.jobs = 1, .stall_timeout_s = 6.0};
  std::set<int> stopped;
  options.on_progress = [&](std::size_t item, int pid, double) {
    if (item == 0 && stopped.insert(pid).second) ::kill(pid, SIGSTOP);  // alive, silent
  };
  const auto results = run_batch(items, options, perception::make_basic_segmenter);
  ASSERT_EQ(stopped.size(), 1u);
  EXPECT_EQ(results[0].outcome, Outcome::kError);
  EXPECT_THAT(results[0].reason, HasSubstr("hung"));
  EXPECT_NE(results[1].outcome, Outcome::kError) << results[1].reason;
  EXPECT_NE(results[2].outcome, Outcome::kError) << results[2].reason;
}

TEST(Batch, TheSameBytesAtOneAndTwoJobsAndAfterAKillAndResume) {
  testing::ScratchDir dir("batch_same");
  const Plan plan = sweep_plan(dir, 4);
  const auto one = all_items(plan, dir / "j1");
  run_batch(one, {.jobs = 1}, perception::make_basic_segmenter);
  const auto two = all_items(plan, dir / "j2");
  run_batch(two, {.jobs = 2}, perception::make_basic_segmenter);
  EXPECT_EQ(run_files(one), run_files(two));

  // A batch whose worker dies mid-run, then resumed: the killed run is redone.
  const auto again = all_items(plan, dir / "resumed");
  BatchOptions killing{.jobs = 2};
  bool killed = false;
  killing.on_progress = [&](std::size_t item, int pid, double sim_s) {
    if (item == 2 && sim_s >= 1.0 && !killed) killed = ::kill(pid, SIGKILL) == 0;
  };
  const auto first = run_batch(again, killing, perception::make_basic_segmenter);
  ASSERT_TRUE(killed);
  EXPECT_EQ(first[2].outcome, Outcome::kError);
  int redone = 0;
  Batch resume(again, {.jobs = 2, .resume = true}, perception::make_basic_segmenter);
  EXPECT_EQ(resume.to_run(), 1u);
  resume.run([&](std::size_t, RunResult&&, bool resumed) { redone += resumed ? 0 : 1; });
  EXPECT_EQ(redone, 1);
  EXPECT_EQ(run_files(one), run_files(again));
}

TEST(Batch, WeightsThatDoNotLoadStopTheBatchBeforeAnyRun) {
  testing::ScratchDir dir("batch_weights");
  const Plan plan = smoke_plan(2, 1);
  const auto items = batch_items(plan.variants.at(0).runs, dir / "out");
  const SegmenterFactory broken = [](const perception::PerceptionParams&) -> std::unique_ptr<perception::Segmenter> {
    throw InputError("perception.model: weights.pt: not a model file");
  };
  EXPECT_THAT([&] { Batch(items, {.jobs = 2}, broken); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("weights.pt: not a model file")));
  EXPECT_FALSE(fs::exists(dir / "out"));
}

}  // namespace
}  // namespace lavender::campaign
