// compare.h and `lavender compare`: success changes with the exact McNemar
// test, the paired RMSE difference and its seeded bootstrap interval,
// thresholds and exit statuses, plants damaged and interventions, sweeps,
// refusals of other plans, the picture and the JSON.
#include "lavender/evaluation/compare.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "../sim/fake_runs.h"
#include "cli.h"
#include "fake_results.h"
#include "lavender/common/error.h"
#include "lavender/io/files.h"
#include "lavender/sim/report.h"
#include "lavender/sim/sweep_report.h"

namespace lavender::evaluation {
namespace {

using ::testing::HasSubstr;
using lavender::testing::run_lavender;
using lavender::testing::ScratchDir;
using nlohmann::json;
using sim::RunResult;
using sim::testing::fake_run;

json config(const std::string& mode) {
  return {{"name", "rows"},
          {"world", {{"file", "worlds/paper_sim.yaml"}, {"seed", 1}}},
          {"corridors", {1}},
          {"runs", {{"count", 8}, {"seed", 1}}},
          {"controller", {{"mode", mode}}}};
}

// Eight runs; `fails` lists the indices that fail, rmse(i) their RMSE.
template <class Rmse>
std::vector<RunResult> runs(const std::vector<int>& fails, Rmse rmse, int damaged = 0, int interventions = -1) {
  std::vector<RunResult> out;
  for (int i = 0; i < 8; ++i) {
    const bool ok = std::find(fails.begin(), fails.end(), i) == fails.end();
    RunResult r = fake_run(i, rmse(i), 8, ok, ok ? sim::Outcome::kSuccess : sim::Outcome::kCollision);
    r.trajectory.clear();
    r.metrics.plants_damaged = i == 0 ? damaged : 0;
    if (interventions >= 0) {
      r.supervisor = sim::SupervisorResult{};
      r.supervisor->interventions.resize(i == 0 ? static_cast<std::size_t>(interventions) : 0);
      r.supervisor->autonomous_distance_m = 7.5;
    }
    out.push_back(std::move(r));
  }
  return out;
}

class Compare : public ::testing::Test {
 protected:
  std::filesystem::path write(const std::string& name, const std::vector<RunResult>& rs, const std::string& mode) {
    sim::write_batch_files(dir / name, rs, {}, config(mode), 1.0, name);
    return dir / name;
  }
  ScratchDir dir{"compare"};
};

TEST_F(Compare, McNemarAndPairedRmseByHand) {
  // Base: runs 1..6 fail; candidate: only run 0 fails. Lost 1 (run 0), gained 6: p = 0.125.
  const auto base = write("base", runs({1, 2, 3, 4, 5, 6}, [](int i) { return 0.04 + 0.001 * i; }, 1), "paper");
  const auto cand = write("cand", runs({0}, [](int i) { return 0.02 + 0.001 * i; }, 3), "robust");
  const CompareReport rep = compare(base, cand, {.max_success_drop = 0, .max_rmse_rise_m = 0.005});
  ASSERT_EQ(rep.groups.size(), 1u);
  const PairedGroup& g = rep.groups[0];
  EXPECT_EQ(g.lost, 1);
  EXPECT_EQ(g.gained, 6);
  EXPECT_EQ(g.both_succeeded, 1);
  EXPECT_NEAR(g.mcnemar_p, 0.125, 1e-12);
  ASSERT_TRUE(g.rmse_difference);
  // Every pair differs by -0.02 m: the mean and both bounds are -0.02 (to rounding of the sums).
  EXPECT_NEAR(g.rmse_difference->mean, -0.02, 1e-12);
  EXPECT_NEAR(g.rmse_difference->lo, -0.02, 1e-12);
  EXPECT_NEAR(g.rmse_difference->hi, -0.02, 1e-12);
  ASSERT_TRUE(g.plants_damaged);
  EXPECT_DOUBLE_EQ(g.plants_damaged->difference_mean, 2.0 / 8);  // run 0: 1 -> 3
  EXPECT_FALSE(g.interventions) << "no supervisor on either side";
  EXPECT_FALSE(rep.failed);
  ASSERT_EQ(rep.setting_differences.size(), 1u);
  EXPECT_EQ(rep.setting_differences[0].key, "controller.mode");
  EXPECT_THAT(rep.text, HasSubstr("lost 1, gained 6 (both succeeded 1, both failed 0); exact McNemar p = 0.1250"));
  EXPECT_THAT(rep.text, HasSubstr("collision (LOST)"));
  EXPECT_THAT(rep.text, HasSubstr("plants damaged per run (8 runs counted on both sides): 0.12 -> 0.38, paired difference +0.25"));
  EXPECT_THAT(rep.text, HasSubstr("result: pass (2 thresholds)"));
}

TEST_F(Compare, BootstrapIntervalIsSeededAndThresholdsFail) {
  const auto base = write("base", runs({}, [](int i) { return 0.04 + 0.002 * i; }), "paper");
  // Worse by 0 .. 14 mm: mean +7 mm, the interval's upper bound above 5 mm.
  const auto cand = write("cand", runs({3}, [](int i) { return 0.04 + 0.004 * i; }), "robust");
  const CompareOptions o{.max_success_drop = 0, .max_rmse_rise_m = 0.005};
  const CompareReport a = compare(base, cand, o), b = compare(base, cand, o);
  EXPECT_EQ(a.json.dump(), b.json.dump()) << "the same inputs, the same report";
  const Interval& d = *a.groups[0].rmse_difference;
  EXPECT_NEAR(d.mean, 0.007, 1e-12);
  EXPECT_LT(d.lo, 0.007);
  EXPECT_GT(d.hi, 0.007);
  EXPECT_GE(d.lo, 0.0);    // a resample's mean lies within the differences' range [0, 0.014]
  EXPECT_LE(d.hi, 0.014);
  EXPECT_TRUE(a.failed);
  ASSERT_EQ(a.thresholds.size(), 2u);
  EXPECT_FALSE(a.thresholds[0].passed);  // one success lost: 12.5 % > 0
  EXPECT_FALSE(a.thresholds[1].passed);
  EXPECT_THAT(a.text, HasSubstr("result: FAIL (2 of 2 thresholds)"));
  // Fewer resamples: another interval from the same seed, still about the mean.
  CompareOptions fewer;
  fewer.resamples = 50;
  const CompareReport few = compare(base, cand, fewer);
  EXPECT_NE(few.groups[0].rmse_difference->hi, d.hi);
  EXPECT_FALSE(few.failed) << "no thresholds given";
}

TEST_F(Compare, CliExitStatusesPictureJsonAndRefusals) {
  const auto base = write("base", runs({}, [](int i) { return 0.04 + 0.002 * i; }), "paper");
  const auto same = write("same", runs({}, [](int i) { return 0.04 + 0.002 * i; }), "robust");
  const auto worse = write("worse", runs({2}, [](int i) { return 0.05 + 0.002 * i; }), "robust");
  const std::string b = base.string();
  const auto ok = run_lavender("compare " + b + " " + same.string() + " --max-success-drop 0 --max-rmse-rise 0.005 --out " +
                               (dir / "pic").string() + " --json " + (dir / "c.json").string());
  EXPECT_EQ(ok.status, 0) << ok.out << ok.err;
  EXPECT_THAT(ok.out, HasSubstr("result: pass (2 thresholds)"));
  const cv::Mat pic = cv::imread((dir / "pic" / "compare.png").string());
  ASSERT_FALSE(pic.empty());
  cv::Scalar mean, sd;
  cv::meanStdDev(pic, mean, sd);
  EXPECT_GT(sd[0], 5) << "not a blank picture";
  const json j = json::parse(io::read_file(dir / "c.json", "c.json"));
  EXPECT_EQ(j["result"], "pass");
  EXPECT_EQ(j["runs"].size(), 8u);
  EXPECT_EQ(j["groups"][0]["rmse"]["difference_mean_m"], 0.0);

  const auto bad = run_lavender("compare " + b + " " + worse.string() + " --max-success-drop 0");
  EXPECT_EQ(bad.status, 1) << bad.out << bad.err;
  EXPECT_THAT(bad.out, HasSubstr("-> FAIL"));
  // A drop of 1 of 8 runs is within 0.2.
  EXPECT_EQ(run_lavender("compare " + b + " " + worse.string() + " --max-success-drop 0.2").status, 0);

  // Another plan: other runs, another world.
  auto fewer = runs({}, [](int) { return 0.04; });
  fewer.pop_back();
  sim::write_batch_files(dir / "fewer", fewer, {}, config("paper"), 1.0, "fewer");
  const auto refused = run_lavender("compare " + b + " " + (dir / "fewer").string());
  EXPECT_EQ(refused.status, 2);
  EXPECT_THAT(refused.err, HasSubstr((dir / "fewer" / "summary.json").string()));
  EXPECT_THAT(refused.err, HasSubstr("rule: compare takes two results of the same plan"));
  json other = config("paper");
  other["world"]["seed"] = 2;
  sim::write_batch_files(dir / "other", runs({}, [](int) { return 0.04; }), {}, other, 1.0, "other");
  const auto world = run_lavender("compare " + b + " " + (dir / "other").string());
  EXPECT_EQ(world.status, 2);
  EXPECT_THAT(world.err, HasSubstr("world.seed: 1 vs 2"));
  EXPECT_EQ(run_lavender("compare " + b + " " + b + " --confidence 1").status, 2);
  EXPECT_EQ(run_lavender("compare " + b + " " + b + " --max-success-drop 2").status, 2);
  const auto help = run_lavender("compare --help");
  EXPECT_THAT(help.out, HasSubstr("exit status:\n  0  every threshold given passed"));
}

TEST_F(Compare, HtmlPagesHighlightWhatChanged) {
  const auto base = write("base", runs({}, [](int i) { return 0.04 + 0.002 * i; }), "paper");
  const auto worse = write("worse", runs({2}, [](int i) { return 0.05 + 0.002 * i; }), "robust");
  const auto c = run_lavender("compare " + base.string() + " " + worse.string() + " --max-success-drop 0 --html " +
                              (dir / "pages" / "compare.html").string());
  EXPECT_EQ(c.status, 1) << c.err;
  const std::string page = io::read_file(dir / "pages" / "compare.html", "compare.html");
  EXPECT_THAT(page, HasSubstr("lavender compare: rows"));
  EXPECT_THAT(page, HasSubstr("FAIL: a threshold failed"));
  EXPECT_THAT(page, HasSubstr("data:image/png;base64,")) << "the picture, inlined";
  EXPECT_THAT(page, HasSubstr("<tr class=\"mark-bad\"><td>run_2_seed_3</td><td>success</td><td>collision</td>"))
      << "the run that now fails, in red";
  EXPECT_THAT(page, HasSubstr("<td>controller.mode</td>")) << "what differs";
  EXPECT_EQ(page.find("<script"), std::string::npos);

  const auto r = run_lavender("regress " + base.string() + " " + worse.string() + " --html " +
                              (dir / "pages" / "regress.html").string());
  EXPECT_EQ(r.status, 1) << r.err;
  const std::string regress_page = io::read_file(dir / "pages" / "regress.html", "regress.html");
  EXPECT_THAT(regress_page, HasSubstr("REGRESSED: "));
  EXPECT_THAT(regress_page, HasSubstr("now fails (collision)"));
  EXPECT_THAT(regress_page, HasSubstr("class=\"mark-bad\""));
  EXPECT_THAT(regress_page, HasSubstr("Settings that differ"));
}

TEST_F(Compare, InterventionsAndSweepsPerVariant) {
  auto sweep = [&](const std::string& name, const std::string& mode, double shift, int interventions) {
    std::vector<sim::VariantResult> variants = {
        {{{"world.seed", "5"}}, runs({}, [&](int i) { return 0.03 + shift + 0.001 * i; }, 0, interventions)},
        {{{"world.seed", "6"}}, runs({}, [&](int i) { return 0.05 + 0.001 * i; }, 0, interventions)}};
    return testing::write_sweep(dir / name, variants, config(mode));
  };
  const auto base = sweep("base", "paper", 0.0, 2), cand = sweep("cand", "robust", -0.01, 1);
  const CompareReport rep = compare(base, cand, {});
  ASSERT_EQ(rep.groups.size(), 3u);
  EXPECT_EQ(rep.groups[0].name, "variant_000 (world.seed=5)");
  EXPECT_NEAR(rep.groups[0].rmse_difference->mean, -0.01, 1e-12);
  EXPECT_NEAR(rep.groups[1].rmse_difference->mean, 0.0, 1e-12);
  EXPECT_EQ(rep.groups[2].name, "all variants");
  EXPECT_EQ(rep.groups[2].runs, 16);
  EXPECT_NEAR(rep.groups[2].rmse_difference->mean, -0.005, 1e-12);
  ASSERT_TRUE(rep.groups[2].interventions);
  EXPECT_DOUBLE_EQ(rep.groups[2].interventions->difference_mean, -2.0 / 16);
  // A sweep against one of its variants: not the same plan.
  EXPECT_THROW(compare(base, cand / "variant_000", {}), InputError);
}

}  // namespace
}  // namespace lavender::evaluation
