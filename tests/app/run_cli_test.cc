// `lavender run` as a user calls it: weights that do not load stop it with
// exit 2 before any run, with nothing written; a sweep's variants share the
// workers and --resume redoes nothing that finished.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "cli.h"

namespace lavender {
namespace {

namespace fs = std::filesystem;
using testing::run_lavender;
using testing::ScratchDir;

const std::string kSmoke = std::string(LAVENDER_SOURCE_DIR) + "/scenarios/smoke.yaml";

TEST(RunCli, WeightsThatDoNotLoadExitTwoBeforeAnyRun) {
  ScratchDir dir("run_cli_weights");
  std::ofstream(dir / "garbage.pt") << "this is not a model";
  const std::string out = (dir / "out").string();
  const auto r = run_lavender("run " + kSmoke + " -j 2 --out " + out + " --set perception.segmenter=nn --set perception.model=" +
                              (dir / "garbage.pt").string());
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find((dir / "garbage.pt").string() + ": not a readable model file"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(RunCli, ASweepRunsOnSharedWorkersAndResumesWithoutRedoing) {
  ScratchDir dir("run_cli_sweep");
  const std::string out = (dir / "out").string();
  const std::string args = "run " + kSmoke + " -j 2 --out " + out +
                           " --set monitors.time_limit_s=1 --set sweep.mode=grid"
                           " --set 'sweep.keys=[{key: controller.v_max, values: [0.3, 0.4, 0.5]}]'";
  const auto first = run_lavender(args);
  ASSERT_EQ(first.status, 0) << first.err;
  for (const char* v : {"variant_000", "variant_001", "variant_002"}) {
    EXPECT_TRUE(fs::exists(dir / "out" / v / "summary.json")) << v;
    EXPECT_TRUE(fs::exists(dir / "out" / v / "trajectories.png")) << v;
  }
  EXPECT_TRUE(fs::exists(dir / "out" / "sweep.csv"));
  const std::string sweep = testing::read_text(dir / "out" / "sweep.csv");
  const std::string plot = testing::read_text(dir / "out" / "variant_001" / "trajectories.png");

  const auto resumed = run_lavender(args + " --resume");
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_NE(resumed.err.find("(resumed)"), std::string::npos) << resumed.err;
  EXPECT_EQ(resumed.err.find("set-up"), std::string::npos) << "a run was redone:\n" << resumed.err;
  // Re-made from the runs' files: the same sweep table and pictures.
  EXPECT_EQ(testing::read_text(dir / "out" / "sweep.csv"), sweep);
  EXPECT_EQ(testing::read_text(dir / "out" / "variant_001" / "trajectories.png"), plot);
}

}  // namespace
}  // namespace lavender
