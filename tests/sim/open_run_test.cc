// The open-run API with a driver of the test's own: a few lines that return
// the paper controller's decision drive the same run, to the byte, as
// `lavender run` does with its own row follower; in a coverage run the
// hand-overs reset it.
#include "lavender/sim/open_run.h"

#include <gtest/gtest.h>

#include "cli.h"
#include "lavender/control/controller.h"
#include "lavender/perception/label_segmenters.h"
#include "lavender/campaign/plan.h"
#include "lavender/sim/report.h"

namespace lavender::sim {
namespace {

const std::string kRoot = LAVENDER_SOURCE_DIR;

class PaperDriver final : public Driver {
 public:
  PaperDriver(const control::ControllerParams& params, int& resets) : controller_(params), resets_(resets) {}
  control::Decision decide(const DriverInput& in) override { return controller_.step(in.mask, in.depth_m); }
  void reset() override {
    controller_.reset();
    ++resets_;
  }

 private:
  control::RowController controller_;
  int& resets_;
};

struct Driven {
  RunFileTexts files;
  RunResult result;
  int resets = 0;
};

// The scenario's first run opened from its text, driven by PaperDriver.
Driven drive_with_paper_driver(const std::string& scenario) {
  const std::string text = testing::read_text(kRoot + "/scenarios/" + scenario);
  const campaign::Plan plan = campaign::make_plan_from_text(text, scenario, kRoot + "/scenarios");
  const RunPlan& r = plan.variants.at(0).runs.at(0);
  Driven d;
  RunCache cache(perception::make_basic_segmenter);
  OpenRun run = cache.open(r, std::make_unique<PaperDriver>(r.params.controller, d.resets));
  while (run.step()) {
  }
  d.result = std::move(run).finish();
  d.files = run_file_texts(d.result, r.params.loop.trajectory_every_ticks);
  return d;
}

void expect_the_bytes_lavender_run_writes(const std::string& scenario, const Driven& d) {
  testing::ScratchDir dir("open_run_" + scenario);
  const auto cli = testing::run_lavender("run " + kRoot + "/scenarios/" + scenario + " --out " + (dir / "cli").string());
  ASSERT_EQ(cli.status, 0) << cli.err;
  const std::filesystem::path run_dir = dir / "cli" / d.result.id;
  EXPECT_EQ(d.files.trajectory_csv, testing::read_text(run_dir / "trajectory.csv"));
  EXPECT_EQ(d.files.events_jsonl, testing::read_text(run_dir / "events.jsonl"));
}

TEST(OpenRun, ATestsOwnPaperDriverGivesTheBytesLavenderRunWrites) {
  const Driven d = drive_with_paper_driver("smoke.yaml");
  EXPECT_EQ(d.result.outcome, Outcome::kSuccess);
  EXPECT_EQ(d.resets, 0);
  expect_the_bytes_lavender_run_writes("smoke.yaml", d);
}

TEST(OpenRun, ACoverageRunResetsTheTestsDriverAtEachHandOver) {
  const Driven d = drive_with_paper_driver("coverage_smoke.yaml");
  ASSERT_TRUE(d.result.coverage.has_value());
  EXPECT_EQ(d.result.coverage->turns, 2);
  EXPECT_EQ(d.resets, d.result.coverage->turns);
  expect_the_bytes_lavender_run_writes("coverage_smoke.yaml", d);
}

TEST(OpenRun, ACacheKeepsTheFieldForTheNextRun) {
  const campaign::Plan plan = campaign::make_plan(kRoot + "/scenarios/smoke.yaml", {"monitors.time_limit_s=0.5", "runs.count=2"});
  RunCache cache(perception::make_basic_segmenter);
  Recorders none;
  const RunResult first = cache.open(plan.variants[0].runs[0]).run_to_end(none);
  const RunResult second = cache.open(plan.variants[0].runs[1]).run_to_end(none);
  EXPECT_EQ(cache.fields_cached(), 1u);
  EXPECT_GT(first.timing.setup.field_s, 0);
  EXPECT_EQ(second.timing.setup.field_s, 0);
  EXPECT_EQ(second.timing.setup.upload_s, 0);
}

}  // namespace
}  // namespace lavender::sim
