// The closed loop as stages: a caller that calls them one by one, and reads
// the state between them, drives the same run as simulate().
#include <stdexcept>

#include <gtest/gtest.h>

#include "lavender/perception/label_segmenters.h"
#include "lavender/campaign/plan.h"
#include "lavender/render/renderer.h"
#include "lavender/sim/recorder.h"
#include "lavender/sim/open_run.h"
#include "lavender/sim/run.h"

namespace lavender::sim {
namespace {

const std::string kRoot = LAVENDER_SOURCE_DIR;

// The smoke scenario's run, one simulated second of it: 240 ticks, 15 frames.
struct Fixture {
  RunPlan plan = campaign::make_plan(kRoot + "/scenarios/smoke.yaml", {"monitors.time_limit_s=1"}).variants.at(0).runs.at(0);
  RunCache cache{perception::make_basic_segmenter};

  // The run stepped to its end.
  RunResult whole() {
    OpenRun run = cache.open(plan);
    while (run.step()) {
    }
    return std::move(run).finish();
  }
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

void expect_same_run(const RunResult& a, const RunResult& b) {
  EXPECT_EQ(a.outcome, b.outcome);
  EXPECT_EQ(a.metrics.rmse_m, b.metrics.rmse_m);
  EXPECT_EQ(a.metrics.path_m, b.metrics.path_m);
  EXPECT_EQ(a.metrics.brushes, b.metrics.brushes);
  EXPECT_EQ(a.timing.frames, b.timing.frames);
  ASSERT_EQ(a.trajectory.size(), b.trajectory.size());
  for (std::size_t i = 0; i < a.trajectory.size(); ++i) {
    const Sample &x = a.trajectory[i], &y = b.trajectory[i];
    ASSERT_EQ(x.tick, y.tick);
    ASSERT_EQ(x.t_s, y.t_s) << "tick " << x.tick;
    ASSERT_EQ(x.position, y.position) << "tick " << x.tick;
    ASSERT_EQ(x.orientation.coeffs(), y.orientation.coeffs()) << "tick " << x.tick;
    ASSERT_EQ(x.v_cmd, y.v_cmd) << "tick " << x.tick;
    ASSERT_EQ(x.omega_cmd, y.omega_cmd) << "tick " << x.tick;
    ASSERT_EQ(x.s_m, y.s_m) << "tick " << x.tick;
    ASSERT_EQ(x.lateral_m, y.lateral_m) << "tick " << x.tick;
    ASSERT_EQ(x.cluster_first, y.cluster_first) << "tick " << x.tick;
    ASSERT_EQ(x.cluster_last, y.cluster_last) << "tick " << x.tick;
    ASSERT_EQ(x.d_px, y.d_px) << "tick " << x.tick;
    ASSERT_EQ(x.end_of_row, y.end_of_row) << "tick " << x.tick;
  }
  ASSERT_EQ(a.events.size(), b.events.size());
  for (std::size_t i = 0; i < a.events.size(); ++i) {
    EXPECT_EQ(a.events[i].t_s, b.events[i].t_s);
    EXPECT_EQ(a.events[i].type, b.events[i].type);
    EXPECT_EQ(a.events[i].data, b.events[i].data) << a.events[i].type;
  }
}

TEST(Stages, CalledOneByOneTheyDriveTheRunSimulateDrives) {
  Fixture& f = fixture();
  const RunResult whole = f.whole();
  ASSERT_EQ(whole.outcome, Outcome::kTimeout);
  ASSERT_EQ(whole.trajectory.size(), 240u);

  OpenRun open = f.cache.open(f.plan);
  RunState& run = open.state();
  EXPECT_EQ(run.world().physics_scene.use_count(), 2);  // the world's scene, not one of its own
  int frames = 0, masks = 0, decisions = 0;
  while (!run.ended()) {
    const std::int64_t tick = run.tick();
    sense(run, open.view());
    if (run.camera_tick()) {
      // A video writer would take the frame here.
      EXPECT_EQ(tick % 16, 0);
      EXPECT_EQ(run.frame().depth_m.cols, run.params().camera.width);
      EXPECT_EQ(run.frame().label.rows, run.params().camera.height);
      ++frames;
    }
    perceive(run, open.segmenter());
    if (run.camera_tick()) {
      EXPECT_EQ(run.mask().cols, run.params().perception.width);
      EXPECT_EQ(run.mask().rows, run.params().perception.height);
      ++masks;
    }
    decide(run);
    if (run.camera_tick()) {
      EXPECT_EQ(run.decision().histogram.size(), static_cast<std::size_t>(run.params().perception.width));
      ++decisions;
    }
    actuate(run);
    EXPECT_EQ(run.tick(), tick + 1);
    record(run);
    EXPECT_EQ(run.result().trajectory.back().tick, run.tick());
    monitor(run);
  }
  EXPECT_EQ(frames, 15);
  EXPECT_EQ(masks, 15);
  EXPECT_EQ(decisions, 15);
  ASSERT_EQ(run.verdict()->check, Check::kTimeLimit);
  expect_same_run(std::move(open).finish(), whole);
}

// A recorder that counts what it hears and asks for colour, as the bag and
// video recorders do.
class CountingRecorder final : public RunRecorder {
 public:
  void begin(RunState& run) override {
    ++begun;
    run.render_all_outputs();
  }
  void after(Stage stage, const RunState& run) override {
    EXPECT_EQ(stage, expected) << "tick " << run.tick();
    expected = stage == Stage::kMonitor ? Stage::kSense : static_cast<Stage>(static_cast<int>(stage) + 1);
    if (stage == Stage::kSense && run.camera_tick()) {
      EXPECT_FALSE(run.frame().rgb.empty());
      ++frames;
    }
  }
  void end(const RunResult& r) override { ended_with = r.trajectory.size(); }
  int begun = 0, frames = 0;
  std::size_t ended_with = 0;
  Stage expected = Stage::kSense;
};

TEST(Stages, ARecordedRunIsThePlainRunWithColour) {
  Fixture& f = fixture();
  const RunResult plain = f.whole();
  Recorders recorders;
  recorders.push_back(std::make_unique<CountingRecorder>());
  const auto& counted = static_cast<const CountingRecorder&>(*recorders.front());
  const RunResult recorded = f.cache.open(f.plan).run_to_end(recorders);
  EXPECT_EQ(counted.begun, 1);
  EXPECT_EQ(counted.frames, 15);  // the oracle's run renders no colour unless a recorder asks
  EXPECT_EQ(counted.ended_with, 240u);
  expect_same_run(recorded, plain);
}

TEST(Stages, AStageOutOfOrderThrows) {
  Fixture& f = fixture();
  OpenRun open = f.cache.open(f.plan);
  RunState& run = open.state();
  EXPECT_THROW(decide(run), std::logic_error);  // sense is due
  sense(run, open.view());
  EXPECT_THROW(sense(run, open.view()), std::logic_error);
  EXPECT_THROW(actuate(run), std::logic_error);
  perceive(run, open.segmenter());
  decide(run);
  actuate(run);
  record(run);
  EXPECT_THROW(finish(std::move(run)), std::logic_error);  // not ended
  monitor(run);
  EXPECT_EQ(run.next(), Stage::kSense);
  while (step(run, open.view(), open.segmenter())) {
  }
  EXPECT_EQ(run.next(), Stage::kEnded);
  EXPECT_THROW(sense(run, open.view()), std::logic_error);  // the run has ended
}

}  // namespace
}  // namespace lavender::sim
