// report.html of results folders made by hand: a batch (with and without
// plant damage and a supervisor's fields), a sweep, one run's folder, and
// folders that are not results.
#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "lavender/common/error.h"
#include "lavender/html/results_report.h"

namespace lavender::html {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using ::testing::HasSubstr;
using ::testing::Not;

class ResultsReport : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("lavender_results_report_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  static void write(const fs::path& file, const std::string& text) {
    fs::create_directories(file.parent_path());
    std::ofstream(file, std::ios::binary) << text;
  }
  static void picture(const fs::path& file, cv::Scalar colour) {
    fs::create_directories(file.parent_path());
    cv::imwrite(file.string(), cv::Mat(12, 16, CV_8UC3, colour));
  }
  static std::string page_of(const fs::path& folder) { return results_page(folder).render(); }

  // A batch of two runs as summary.json, table.md and run folders hold it;
  // `extra` fields go into the first run's entry.
  void write_batch(const fs::path& dir, const json& extra) const {
    json first = {{"test", 1}, {"id", "run_00_seed_1"}, {"type", "smoke"}, {"seed", 1}, {"corridor", 0},
                  {"path_m", 5.4321}, {"rmse_m", 0.04213}, {"rmse_samples", 108}, {"success", true},
                  {"reason", "success"}, {"brushes", 2}, {"sim_seconds", 12.5}, {"wall_seconds", 1.25}};
    first.update(extra);
    const json second = {{"test", 2}, {"id", "run_01_seed_2"}, {"type", "smoke"}, {"seed", 2}, {"corridor", 0},
                         {"path_m", 1.0}, {"rmse_m", nullptr}, {"rmse_samples", 0}, {"success", false},
                         {"reason", "collision <with> \"plant\" & weed"}, {"brushes", 0}};
    const json summary = {{"runs", 2}, {"successes", 1}, {"rmse_mean_m", 0.04213}, {"rmse_std_m", 0.0},
                          {"total_path_m", 6.4321}, {"sim_seconds", 20.0}, {"wall_seconds", 3.0},
                          {"per_run", {first, second}},
                          {"config_given", {{"name", "hand<made>"}, {"description", "two runs"}}},
                          {"commands", {{"lavender", "run", "smoke", "--set", "runs.count=2", "--out", "/tmp/a b"}}},
                          {"software", {{"name", "lavender"}, {"version", "0.1.0"}, {"commit", "abc123"}}}};
    write(dir / "summary.json", summary.dump(2));
    write(dir / "table.md",
          "### hand<made>\n\n| Test number | Result |\n| --- | --- |\n| test 1 | success |\n| test 2 | collision \\| x |\n");
    picture(dir / "trajectories.png", {200, 0, 0});
    picture(dir / "run_00_seed_1" / "trajectory.png", {0, 200, 0});
    picture(dir / "run_00_seed_1" / "zz_extra.png", {0, 0, 200});
    write(dir / "run_00_seed_1" / "run.mp4", "not really a video");
    write(dir / "run_00_seed_1" / "result.json",
          json{{"outcome", "success"},
               {"supervisor", {{"interventions", 1}, {"log", {{{"t_s", 3.25}, {"reason", "row_lost"}, {"x", 1.5}, {"y", -0.25}}}}}}}
              .dump());
    write(dir / "run_00_seed_1" / "events.jsonl", "{}\n");
    write(dir / "run_01_seed_2" / "result.json", json{{"outcome", "collision"}}.dump());
    write(dir / "run_01_seed_2" / "error.txt", "it broke <here>");
  }

  fs::path dir_;
};

TEST_F(ResultsReport, ABatchShowsWhatWasRunTheTablesAndEveryRun) {
  write_batch(dir_, {{"plants_damaged", 3}, {"interventions", 1}, {"autonomous_distance_m", 4.5},
                     {"metres_per_intervention", 4.5}, {"time_lost_s", 2.25}});
  EXPECT_EQ(results_kind(dir_), ResultsKind::kBatch);
  const std::string html = page_of(dir_);
  // What was run.
  EXPECT_THAT(html, HasSubstr("<title>lavender run: hand&lt;made&gt;</title>"));
  EXPECT_THAT(html, HasSubstr("<dt>Scenario</dt><dd>hand&lt;made&gt;</dd>"));
  EXPECT_THAT(html, HasSubstr("<dt>Command</dt><dd>lavender run smoke --set runs.count=2 --out &#39;/tmp/a b&#39;</dd>"));
  EXPECT_THAT(html, HasSubstr("<dt>Software</dt><dd>lavender 0.1.0, commit abc123</dd>"));
  EXPECT_THAT(html, HasSubstr("<dt>Runs</dt><dd>2 runs, 1 succeeded (50 %)</dd>"));
  EXPECT_THAT(html, HasSubstr("<dt>RMSE [m]</dt><dd>0.042 ± 0.000</dd>"));
  EXPECT_THAT(html, HasSubstr("<dt>Plants damaged</dt><dd>3</dd>"));
  // table.md, escaped.
  EXPECT_THAT(html, HasSubstr("<td>test 2</td><td>collision | x</td>"));
  // The runs' table: the new fields as columns, the failed run marked.
  EXPECT_THAT(html, HasSubstr("<th class=\"num\">Plants damaged</th><th class=\"num\">Interventions</th>"
                              "<th class=\"num\">Autonomous distance [m]</th><th class=\"num\">Metres per intervention</th>"
                              "<th class=\"num\">Time lost [s]</th>"));
  EXPECT_THAT(html, HasSubstr("<td><a href=\"#run-run_00_seed_1\">run_00_seed_1</a></td>"));
  EXPECT_THAT(html, HasSubstr("<td class=\"num\">0.042</td>"));
  EXPECT_THAT(html, HasSubstr("<tr class=\"mark-bad\"><td class=\"num\">2</td>"));
  EXPECT_THAT(html, HasSubstr("</span>failed</p>"));
  // Each run: its section, outcome, interventions, pictures, video, error.
  EXPECT_THAT(html, HasSubstr("<section id=\"run-run_00_seed_1\">\n<h3>test 1: run_00_seed_1 — success</h3>"));
  EXPECT_THAT(html, HasSubstr("<section id=\"run-run_01_seed_2\" class=\"mark-bad\">\n"
                              "<h3>test 2: run_01_seed_2 — collision &lt;with&gt; &quot;plant&quot; &amp; weed</h3>"));
  EXPECT_THAT(html, HasSubstr("<dt>Outcome</dt><dd>collision</dd>"));
  EXPECT_THAT(html, HasSubstr("<dt>RMSE [m]</dt><dd>–</dd>"));
  EXPECT_THAT(html, HasSubstr("<dt>Time lost [s]</dt><dd>2.2</dd>"));  // %.1f of 2.25: round half to even
  EXPECT_THAT(html, HasSubstr("<h4>Interventions</h4>"));
  EXPECT_THAT(html, HasSubstr("<th>#</th><th>t_s</th><th>reason</th><th>x</th><th>y</th>"));
  EXPECT_THAT(html, HasSubstr("<td>1</td><td>3.2</td><td>row_lost</td><td>1.500</td><td>-0.250</td>"));
  EXPECT_THAT(html, HasSubstr("<video controls preload=\"metadata\" src=\"run_00_seed_1/run.mp4\">"));
  EXPECT_THAT(html, HasSubstr("<pre>it broke &lt;here&gt;</pre>"));
  EXPECT_THAT(html, HasSubstr("<a href=\"run_00_seed_1/events.jsonl\">events.jsonl</a>"));
  EXPECT_THAT(html, Not(HasSubstr("<with>")));
  // trajectories.png and both pictures of the first run, trajectory.png first.
  std::size_t images = 0;
  for (std::size_t at = html.find("<img src=\"data:image/png;base64,"); at != std::string::npos;
       at = html.find("<img src=\"data:image/png;base64,", at + 1)) {
    ++images;
  }
  EXPECT_EQ(images, 3u);
  EXPECT_LT(html.find("alt=\"run_00_seed_1/trajectory.png\""), html.find("alt=\"run_00_seed_1/zz_extra.png\""));
}

TEST_F(ResultsReport, FieldsAResultLacksAreLeftOut) {
  write_batch(dir_, json::object());
  const std::string html = page_of(dir_);
  for (const char* absent : {"Plants damaged", "Interventions", "Autonomous distance", "Time lost"}) {
    EXPECT_THAT(html, Not(HasSubstr("<th class=\"num\">" + std::string(absent))));
    EXPECT_THAT(html, Not(HasSubstr("<dt>" + std::string(absent))));
  }
  EXPECT_THAT(html, HasSubstr("<h4>Interventions</h4>"));  // result.json lists them nonetheless
}

TEST_F(ResultsReport, WritesReportHtmlInTheFolder) {
  write_batch(dir_, json::object());
  EXPECT_EQ(write_results_report(dir_), dir_ / kReportFile);
  std::ifstream in(dir_ / kReportFile);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, page_of(dir_));  // the same files, the same page
}

TEST_F(ResultsReport, ASweepLinksItsVariantsAndShowsItsPictures) {
  write(dir_ / "sweep.csv",
        "variant,controller.v_max,runs,successes,success_rate,rmse_mean_m,rmse_std_m\n"
        "0,0.3,2,1,0.5,0.0421349,0.00123\n"
        "1,0.5,2,2,1,,\n");
  picture(dir_ / "sweep_controller.v_max.png", {90, 90, 90});
  write_batch(dir_ / "variant_000", {{"plants_damaged", 0}});
  write_batch(dir_ / "variant_001", json::object());
  EXPECT_EQ(results_kind(dir_), ResultsKind::kSweep);
  const std::vector<fs::path> written = write_results_reports(dir_);
  ASSERT_EQ(written.size(), 3u);
  EXPECT_EQ(written[0], dir_ / "variant_000" / kReportFile);
  EXPECT_EQ(written[2], dir_ / kReportFile);
  const std::string html = page_of(dir_);
  EXPECT_THAT(html, HasSubstr("<title>lavender sweep: hand&lt;made&gt;</title>"));
  EXPECT_THAT(html, HasSubstr("<dt>Swept</dt><dd>controller.v_max</dd>"));
  EXPECT_THAT(html, HasSubstr("<dt>Variants</dt><dd>2</dd>"));
  EXPECT_THAT(html, HasSubstr("<td><a href=\"variant_000/report.html\">0 (variant_000)</a></td><td>0.3</td>"
                              "<td class=\"num\">2</td><td class=\"num\">1</td><td class=\"num\">50</td>"
                              "<td class=\"num\">0.042</td><td class=\"num\">0.001</td>"));
  EXPECT_THAT(html, HasSubstr("<td class=\"num\">100</td><td class=\"num\"></td><td class=\"num\"></td>"));
  EXPECT_THAT(html, HasSubstr("alt=\"sweep_controller.v_max.png\""));
  EXPECT_THAT(html, HasSubstr("<h3>variant_001: controller.v_max=0.5</h3>"));
  EXPECT_THAT(html, HasSubstr("alt=\"variant_001/trajectories.png\""));
  // A variant's page links back to the sweep's.
  EXPECT_THAT(page_of(dir_ / "variant_000"), HasSubstr("<a href=\"../report.html\">the whole sweep</a>"));
}

TEST_F(ResultsReport, ARunFolderHasAPageOfItsOwn) {
  write(dir_ / "result.json", json{{"index", 0}, {"id", "run_00_seed_1"}, {"seed", 1}, {"success", true},
                                   {"reason", "success"}, {"outcome", "success"},
                                   {"metrics", {{"rmse_m", 0.031}, {"path_m", 5.0}, {"plants_damaged", 0}}},
                                   {"config_used", {{"name", "smoke"}}}, {"command", {"lavender", "run", "smoke"}}}
                                  .dump());
  picture(dir_ / "trajectory.png", {0, 128, 255});
  EXPECT_EQ(results_kind(dir_), ResultsKind::kRun);
  const std::string html = page_of(dir_);
  EXPECT_THAT(html, HasSubstr("<title>lavender run: run_00_seed_1</title>"));
  EXPECT_THAT(html, HasSubstr("<dt>Command</dt><dd>lavender run smoke</dd>"));
  EXPECT_THAT(html, HasSubstr("<h3>test 1: run_00_seed_1 — success</h3>"));
  EXPECT_THAT(html, HasSubstr("<dt>RMSE [m]</dt><dd>0.031</dd>"));
  EXPECT_THAT(html, HasSubstr("<dt>Plants damaged</dt><dd>0</dd>"));
  EXPECT_THAT(html, HasSubstr("alt=\"trajectory.png\""));
}

std::string error_of(const fs::path& folder) {
  try {
    results_page(folder);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST_F(ResultsReport, RefusesAFolderThatIsNotAResultsFolder) {
  write(dir_ / "notes.txt", "hello");
  EXPECT_EQ(error_of(dir_), dir_.string() + ": not a results folder: it holds no summary.json, sweep.csv or result.json");
  write(dir_ / "shard.json", "{}");
  EXPECT_THAT(error_of(dir_), HasSubstr("(it is a shard: lavender merge joins the shards into a results folder)"));
  EXPECT_THAT(error_of(dir_ / "missing"), HasSubstr("missing: no such folder"));
  write(dir_ / "summary.json", "{not json");
  EXPECT_THAT(error_of(dir_), HasSubstr((dir_ / "summary.json").string() + ": not valid JSON"));
}

}  // namespace
}  // namespace lavender::html
