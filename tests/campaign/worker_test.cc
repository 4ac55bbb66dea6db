// A long-lived worker: a run gives the same bytes whether its worker is
// fresh or has run nine others before it, on other fields and on the same
// one; what the worker keeps is reused, and the second run on a cached field
// starts without building anything.
#include "lavender/campaign/worker.h"

#include <gtest/gtest.h>

#include "cli.h"
#include "lavender/perception/label_segmenters.h"
#include "lavender/campaign/plan.h"

namespace lavender::campaign {

using sim::RunPlan;
using sim::SetupTiming;
namespace {

namespace fs = std::filesystem;

const std::string kRoot = LAVENDER_SOURCE_DIR;

std::vector<RunPlan> runs(const std::vector<std::string>& sets) {
  std::vector<std::string> all = {"monitors.time_limit_s=1.5", "runs.count=5"};
  all.insert(all.end(), sets.begin(), sets.end());
  return make_plan(kRoot + "/scenarios/smoke.yaml", all).variants.at(0).runs;
}

std::string files_of(const Worker::Finished& done) { return done.files.trajectory_csv + done.files.events_jsonl; }

TEST(Worker, TheTenthRunOfABusyWorkerIsTheSameAsInAFreshOne) {
  testing::ScratchDir dir("worker_tenth");
  // Five runs on one field, five on a field per run seed: the target is the
  // last, on the shared field the worker has driven four times already.
  const auto shared = runs({});
  const auto own = runs({"world.seed_per_run=true", "controller.v_max=0.4"});
  Worker busy(perception::make_basic_segmenter);
  for (int k = 0; k < 5; ++k) busy.run(own[k], dir / ("own_" + std::to_string(k)));
  for (int k = 0; k < 4; ++k) busy.run(shared[k], dir / ("shared_" + std::to_string(k)));
  const Worker::Finished tenth = busy.run(shared[4], dir / "tenth");

  Worker fresh(perception::make_basic_segmenter);
  const Worker::Finished first = fresh.run(shared[4], dir / "fresh");
  EXPECT_EQ(files_of(tenth), files_of(first));
  EXPECT_EQ(tenth.result.metrics.rmse_m, first.result.metrics.rmse_m);
  EXPECT_EQ(testing::read_text(dir / "tenth/trajectory.csv"), testing::read_text(dir / "fresh/trajectory.csv"));
}

TEST(Worker, KeepsWhatItBuiltAndReusesIt) {
  testing::ScratchDir dir("worker_cache");
  const auto shared = runs({});
  Worker worker(perception::make_basic_segmenter, 1);
  const SetupTiming first = worker.run(shared[0], dir / "a").result.timing.setup;
  EXPECT_GT(first.context_s, 0);
  EXPECT_GT(first.field_s, 0);
  EXPECT_GT(first.upload_s, 0);
  const SetupTiming second = worker.run(shared[1], dir / "b").result.timing.setup;
  EXPECT_EQ(second.context_s, 0);
  EXPECT_EQ(second.field_s, 0);
  EXPECT_EQ(second.meshes_s, 0);
  EXPECT_EQ(second.upload_s, 0);
  EXPECT_EQ(second.segmenter_s, 0);
  EXPECT_GT(second.start_s, 0);  // the run's own physics is always built

  // Another field pushes the only cached one out; the meshes stay.
  const auto other = runs({"world.seed=7"});
  const SetupTiming third = worker.run(other[0], dir / "c").result.timing.setup;
  EXPECT_GT(third.field_s, 0);
  EXPECT_EQ(third.meshes_s, 0);
  EXPECT_EQ(worker.fields_cached(), 1u);
}

}  // namespace
}  // namespace lavender::campaign
