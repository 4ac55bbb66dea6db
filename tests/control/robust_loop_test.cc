// The robust follower in the closed loop, through the `lavender run` program
// (real rendering, real Bullet, the oracle's labels): rows of other pitches
// than the default field's, and starts heading towards a row. One 8 m row
// a run, a few seconds each.
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli.h"

namespace lavender {
namespace {

using testing::run_lavender;
using testing::ScratchDir;

const std::string kRoot = LAVENDER_SOURCE_DIR;

// One run of paper_sim's field on corridor 1, oracle labels, from a fixed
// start, with `settings` (--set ...) on top; its summary's only run.
nlohmann::json run_once(const std::string& name, const std::string& settings) {
  ScratchDir out(name);
  const auto r = run_lavender("run " + kRoot + "/scenarios/paper_sim.yaml --out " + out.path().string() +
                              " --set runs.count=1 --set corridors=[1] --set perception.segmenter=oracle"
                              " --set monitors.time_limit_s=40"
                              " --set start.lateral_m.kind=fixed --set start.heading_deg.kind=fixed " + settings);
  EXPECT_EQ(r.status, 0) << r.err;
  const auto s = nlohmann::json::parse(testing::read_text(out / "summary.json"));
  return s["per_run"].at(0);
}

bool succeeded(const nlohmann::json& run) { return run["success"].get<bool>(); }

// Wide rows enter the view far ahead and one side alone says nothing of the
// width; narrow ones leave little room: both must hold the centre.
void expect_centre_held_at_pitch(double pitch_m, int world_seed) {
  const auto run = run_once("robust_pitch", "--set controller.mode=robust --set world.rows.length_m=8 --set world.rows.pitch_m=" +
                                                std::to_string(pitch_m) + " --set world.seed=" +
                                                std::to_string(world_seed) + " --set start.lateral_m.value=0.05");
  EXPECT_TRUE(succeeded(run)) << run.dump();
  EXPECT_LE(run["rmse_m"].get<double>(), 0.035) << run.dump();
}

TEST(RobustLoop, WideRowsOfPitch2p6HoldTheCentre) { expect_centre_held_at_pitch(2.6, 11); }

TEST(RobustLoop, NarrowRowsOfPitch1p2HoldTheCentre) { expect_centre_held_at_pitch(1.2, 12); }

// The corners of the start grid (lateral +-0.25 m, heading +-15 degrees):
// wherever the paper's controller gets through, so does the robust one. A
// field of the controllers' kind (pitch 1.48 m, 0.445 m spacing, weeds)
// where paper gets through at every corner; before the start-up search and
// the slowing, robust collided at two of them (0.25 m off heading 15° towards
// the nearer row).
TEST(RobustLoop, StartGridCornersSucceedWherePaperSucceeds) {
  const std::string field = " --set runs.seed=2027 --set world.seed=587576 --set world.rows.length_m=9.54694"
                            " --set world.rows.pitch_m=1.47726"
                            " --set world.rows.plant_spacing_m=0.445037 --set world.rows.jitter_m=0.0106237"
                            " --set world.weeds.density_per_m2=0.385224";
  int paper_successes = 0;
  for (const double lateral : {-0.25, 0.25}) {
    for (const double heading : {-15.0, 15.0}) {
      const std::string start = field + " --set start.lateral_m.value=" + std::to_string(lateral) +
                                " --set start.heading_deg.value=" + std::to_string(heading);
      const auto paper = run_once("robust_start_paper", "--set controller.mode=paper" + start);
      const auto robust = run_once("robust_start_robust", "--set controller.mode=robust" + start);
      if (!succeeded(paper)) continue;
      ++paper_successes;
      EXPECT_TRUE(succeeded(robust)) << start << "\n" << robust.dump();
    }
  }
  EXPECT_EQ(paper_successes, 4) << "the field no longer tests what paper gets through";
}

}  // namespace
}  // namespace lavender
