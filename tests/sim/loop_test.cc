// The closed loop end to end, through the `lavender run` program: real EGL
// rendering (llvmpipe without a GPU), real Bullet, the paper's controller.
#include <fstream>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli.h"

namespace lavender {
namespace {

using ::testing::HasSubstr;
using testing::run_lavender;
using testing::ScratchDir;

const std::string kRoot = LAVENDER_SOURCE_DIR;

std::string read(const std::filesystem::path& p) { return testing::read_text(p); }

nlohmann::json summary(const std::filesystem::path& dir) { return nlohmann::json::parse(read(dir / "summary.json")); }

TEST(Loop, SmokeScenarioSucceedsAndWritesEveryOutput) {
  ScratchDir out("loop_smoke");
  const auto r = run_lavender("run " + kRoot + "/scenarios/smoke.yaml --out " + out.path().string());
  ASSERT_EQ(r.status, 0) << r.err;
  const auto s = summary(out.path());
  for (const char* key : {"runs", "successes", "success_rate", "rmse_mean_m", "rmse_std_m", "total_path_m",
                          "sim_seconds", "wall_seconds", "real_time_factor", "per_run"}) {
    EXPECT_TRUE(s.contains(key)) << key;
  }
  EXPECT_EQ(s["runs"], 1);
  EXPECT_EQ(s["successes"], 1) << s["per_run"].dump();
  EXPECT_LT(s["rmse_mean_m"].get<double>(), 0.077);
  const auto run = out.path() / s["per_run"][0]["id"].get<std::string>();
  for (const char* file : {"trajectory.csv", "trajectory.tum", "events.jsonl", "result.json", "trajectory.png"}) {
    EXPECT_TRUE(std::filesystem::exists(run / file)) << file;
  }
  for (const char* file : {"table.md", "table.csv", "trajectories.png"}) {
    EXPECT_TRUE(std::filesystem::exists(out / file)) << file;
  }
  EXPECT_THAT(read(out / "table.md"), HasSubstr("overall"));
}

TEST(Loop, SameScenarioTwiceGivesIdenticalTrajectoriesAndMetrics) {
  ScratchDir a("loop_det_a"), b("loop_det_b");
  const std::string scenario = kRoot + "/scenarios/smoke.yaml --set monitors.time_limit_s=6";
  ASSERT_EQ(run_lavender("run " + scenario + " --out " + a.path().string()).status, 0);
  ASSERT_EQ(run_lavender("run " + scenario + " --out " + b.path().string()).status, 0);
  const auto sa = summary(a.path()), sb = summary(b.path());
  EXPECT_EQ(sa["per_run"][0]["rmse_m"], sb["per_run"][0]["rmse_m"]);
  EXPECT_EQ(sa["per_run"][0]["path_m"], sb["per_run"][0]["path_m"]);
  EXPECT_EQ(sa["rmse_mean_m"], sb["rmse_mean_m"]);
  const std::string id = sa["per_run"][0]["id"];
  EXPECT_EQ(read(a / (id + "/trajectory.csv")), read(b / (id + "/trajectory.csv")));
  EXPECT_EQ(read(a / (id + "/events.jsonl")), read(b / (id + "/events.jsonl")));
}

TEST(Loop, ConvergesFromTwentyCentimetresAndTenDegreesOff) {
  ScratchDir out("loop_converge");
  const auto r = run_lavender("run " + kRoot + "/scenarios/smoke.yaml --out " + out.path().string() +
                              " --set start.lateral_m.value=0.2 --set start.heading_deg.value=10"
                              " --set world.set=[rows.length_m=8]");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto s = summary(out.path());
  ASSERT_EQ(s["successes"], 1) << s["per_run"].dump();
  // The lateral error over the last metres of the row must be small.
  std::ifstream csv(out / (s["per_run"][0]["id"].get<std::string>() + "/trajectory.csv"));
  std::string line;
  std::getline(csv, line);  // header
  std::vector<std::string> header;
  {
    std::stringstream h(line);
    for (std::string c; std::getline(h, c, ',');) header.push_back(c);
  }
  const auto col = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  const std::size_t s_col = col("s_m"), lat_col = col("lateral_m");
  ASSERT_LT(lat_col, header.size());
  double first_lateral = 0, worst_late = 0, crossed_at_s = -1;
  bool first = true;
  while (std::getline(csv, line)) {
    std::vector<double> v;
    std::stringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) v.push_back(std::atof(c.c_str()));
    if (first) first_lateral = v[lat_col], first = false;
    if (v[s_col] > 5.0) worst_late = std::max(worst_late, std::abs(v[lat_col]));
    if (crossed_at_s < 0 && v[lat_col] <= 0) crossed_at_s = v[s_col];
  }
  EXPECT_NEAR(first_lateral, 0.2, 0.02);
  // The paper's controller steers towards the gap it sees, not the
  // centerline, so it closes the offset gradually and may overshoot a little:
  // it must reach the centre within 6 m and then stay within 8 cm, the band
  // of its ordinary runs (with omega_max = 1 it is still 0.1 m off at 6 m).
  EXPECT_GT(crossed_at_s, 0.0);
  EXPECT_LT(crossed_at_s, 6.0);
  EXPECT_LT(worst_late, 0.08);
}

TEST(Loop, BadScenariosExitWithStatusTwoBeforeAnyRun) {
  ScratchDir dir("loop_bad");
  const auto expect_bad = [&](const std::string& yaml, const std::string& sets, const std::string& message) {
    std::ofstream(dir / "s.yaml") << yaml;
    const auto out = dir / "out";
    const auto r = run_lavender("run " + (dir / "s.yaml").string() + " --out " + out.string() + " " + sets);
    EXPECT_EQ(r.status, 2) << yaml << sets << "\n" << r.err;
    EXPECT_THAT(r.err, HasSubstr(message)) << yaml;
    EXPECT_FALSE(std::filesystem::exists(out));  // checked before the folder is made
  };
  const std::string base = "world: {file: " + kRoot + "/worlds/smoke.yaml}\n";
  expect_bad(base + "controler: {window: 3}\n", "", "s.yaml: controler: unknown key");
  expect_bad("world: {file: worlds/none.yaml}\n", "", "s.yaml: world.file: no such world file");
  expect_bad(base + "loop: {camera_rate_hz: -15}\n", "", "s.yaml: loop.camera_rate_hz: must be > 0, got -15");
  expect_bad(base + "perception: {segmenter: magic}\n", "", "s.yaml: perception.segmenter: must be one of");
  expect_bad(base + "corridors: [7]\n", "", "corridors:");
  expect_bad(base, "--set physics.rate_hz=-240", "--set: physics.rate_hz: must be in [10, 10000], got -240");
  expect_bad(base, "--set render.lod_coarse_m=0.5", "--set: render.lod_coarse_m: must be >= lod_medium_m (1), got 0.5");
  expect_bad(base + "runs: {list: [{seed: 1, set: [controller.window=0]}]}\n", "",
             "runs.list[0].set: controller.window: must be an integer >= 1, got 0");
  expect_bad(base + "perception: {segmenter: mask}\n", "",
             "s.yaml: perception.segmenter: must be one of oracle, colour, nn, torchscript, external for lavender run, got mask");
  expect_bad("", "", "s.yaml: the file is empty");
  expect_bad("# only a comment\n", "", "s.yaml: the file is empty");
  expect_bad("- a list\n", "", "s.yaml: the top level must be a map of keys");
}

// The shipped Husky with one change, written beside the test's files; its
// meshes are named by absolute path so that they are still found.
std::filesystem::path husky_with(const std::filesystem::path& dir, const std::string& from, const std::string& to) {
  std::string urdf = read(kRoot + "/assets/husky/husky.urdf");
  const std::string relative = "filename=\"meshes/", absolute = "filename=\"" + kRoot + "/assets/husky/meshes/";
  for (auto at = urdf.find(relative); at != std::string::npos; at = urdf.find(relative, at + absolute.size())) {
    urdf.replace(at, relative.size(), absolute);
  }
  const auto at = urdf.find(from);
  if (at == std::string::npos) ADD_FAILURE() << from << " is not in husky.urdf";
  else urdf.replace(at, from.size(), to);
  const auto file = dir / "husky.urdf";
  std::ofstream(file) << urdf;
  return file;
}

TEST(Loop, BrokenUrdfExitsTwoBeforeAnyRunWritingNothing) {
  ScratchDir dir("loop_bad_urdf");
  const auto out = dir / "out";
  const auto run_with = [&](const std::filesystem::path& urdf) {
    return run_lavender("run " + kRoot + "/scenarios/smoke.yaml --out " + out.string() + " --set robot.urdf=" + urdf.string());
  };
  // The first mass of a wheel is front_left_wheel_link's.
  const auto negative = husky_with(dir.path(), "<mass value=\"2.6\"/>", "<mass value=\"-1\"/>");
  auto r = run_with(negative);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("--set: robot.urdf: " + negative.string() +
                               ": link \"front_left_wheel_link\": inertial.mass: must be > 0, got -1"));
  EXPECT_FALSE(std::filesystem::exists(out));

  const auto no_mesh = husky_with(dir.path(), "meshes/wheel.ply", "meshes/no_wheel.ply");
  r = run_with(no_mesh);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr(no_mesh.string() + ": link \"front_left_wheel_link\" <visual> 1: mesh"));
  EXPECT_THAT(r.err, HasSubstr("no_wheel.ply\" not found"));
  EXPECT_FALSE(std::filesystem::exists(out));

  const auto malformed = husky_with(dir.path(), "</robot>", "");
  r = run_with(malformed);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr(malformed.string() + ": <robot>: not a valid URDF"));
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(Loop, OutThatCannotBeCreatedIsBadInputNotAnInternalError) {
  const auto r = run_lavender("run " + kRoot + "/scenarios/smoke.yaml --out /proc/x");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("--out /proc/x: cannot create the folder (No such file or directory)"));
  EXPECT_THAT(r.err, ::testing::Not(HasSubstr("internal error")));
}

TEST(Loop, SmokeDoesNotRegressAgainstItsBaseline) {
  ScratchDir out("loop_regress");
  ASSERT_EQ(run_lavender("run " + kRoot + "/scenarios/smoke.yaml --out " + out.path().string()).status, 0);
  const auto r = run_lavender("regress " + kRoot + "/results/baseline/smoke " + out.path().string());
  EXPECT_EQ(r.status, 0) << r.out << r.err;
}

}  // namespace
}  // namespace lavender
