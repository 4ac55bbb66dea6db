// report.html through the real program: `lavender run` writes it, `lavender
// report` makes the same page again and refuses a folder that is not a
// results folder, and a real browser (Debian's chromium-headless-shell)
// loads it from disk: its text, every picture decoded, a screenshot that is
// not blank. Without the browser the browser test is skipped, saying so
// (tools/install_deps.sh installs it).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>

#include <unistd.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "cli.h"

namespace lavender {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using testing::read_text;
using testing::run_lavender;
using testing::ScratchDir;

// The browser on PATH, or "".
std::string find_browser() {
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "";
  for (std::size_t start = 0; start <= dirs.size();) {
    std::size_t end = dirs.find(':', start);
    if (end == std::string::npos) end = dirs.size();
    const fs::path candidate = fs::path(dirs.substr(start, end - start)) / "chromium-headless-shell";
    if (::access(candidate.c_str(), X_OK) == 0) return candidate.string();
    start = end + 1;
  }
  return "";
}

// Runs the browser on a page; returns its exit status and prints how long it took.
int browse(const std::string& browser, const std::string& options, const fs::path& page, const fs::path& out,
           const fs::path& err) {
  // As root, Chromium runs only without its sandbox.
  const std::string sandbox = ::geteuid() == 0 ? " --no-sandbox" : "";
  const std::string command = "timeout 120 " + browser + sandbox + " --disable-gpu " + options + " 'file://" +
                              fs::absolute(page).string() + "' > '" + out.string() + "' 2> '" + err.string() + "'";
  const auto t0 = std::chrono::steady_clock::now();
  const int status = std::system(command.c_str());
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cout << "chromium-headless-shell " << options << ": " << s << " s\n";
  return status;
}

// The text of an HTML document: tags as spaces, runs of white space as one.
std::string text_of(const std::string& html) {
  std::string out;
  bool in_tag = false;
  for (const char c : html) {
    if (c == '<') in_tag = true;
    const char t = in_tag || c == '\n' || c == '\t' ? ' ' : c;
    if (c == '>') in_tag = false;
    if (t != ' ' || (!out.empty() && out.back() != ' ')) out += t;
  }
  return out;
}

TEST(ReportCli, RefusesAFolderThatIsNotAResultsFolder) {
  const ScratchDir dir("report_cli_not_results");
  std::ofstream(dir / "notes.txt") << "hello\n";
  const auto r = run_lavender("report " + dir.path().string());
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr(dir.path().string() + ": not a results folder: it holds no summary.json, sweep.csv or result.json"));
  EXPECT_FALSE(fs::exists(dir / "report.html"));
  const auto help = run_lavender("report --help");
  EXPECT_EQ(help.status, 0);
  EXPECT_THAT(help.out, HasSubstr("0  report.html is written"));
}

TEST(ReportBrowser, ARunsReportOpensFromDiskInARealBrowser) {
  const ScratchDir dir("report_browser");
  const fs::path out = dir / "smoke";
  const auto run = run_lavender("run smoke --set runs.count=2 --out " + out.string());
  ASSERT_EQ(run.status, 0) << run.err;
  const fs::path report = out / "report.html";
  const std::string html = read_text(report);
  ASSERT_FALSE(html.empty()) << "lavender run wrote no report.html";

  // lavender report makes the same page again from the files.
  const auto again = run_lavender("report " + out.string());
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_EQ(again.out, report.string() + "\n");
  EXPECT_EQ(read_text(report), html);

  // The runs as their files say.
  const nlohmann::json summary = nlohmann::json::parse(read_text(out / "summary.json"));
  ASSERT_EQ(summary.at("per_run").size(), 2u);
  std::vector<std::pair<std::string, std::string>> runs;  // id, outcome
  for (const auto& e : summary.at("per_run")) {
    const std::string id = e.at("id");
    runs.emplace_back(id, nlohmann::json::parse(read_text(out / id / "result.json")).at("outcome"));
  }

  const std::string browser = find_browser();
  if (browser.empty()) {
    GTEST_SKIP() << "chromium-headless-shell is not installed (apt-get install chromium-headless-shell; "
                    "tools/install_deps.sh installs it): the report was not opened in a browser";
  }

  // A test-only copy with a script that writes into the title how many
  // pictures decoded (the report itself has no script, and its policy
  // allows none: the copy's allows this one).
  std::string probe = html;
  const std::string policy = "default-src 'none';";
  ASSERT_NE(probe.find(policy), std::string::npos);
  probe.replace(probe.find(policy), policy.size(), policy + " script-src 'unsafe-inline';");
  const std::string script =
      "<script>addEventListener('load', () => { const all = [...document.images];"
      " const ok = all.filter(i => i.complete && i.naturalWidth > 0);"
      " document.title = 'decoded ' + ok.length + ' of ' + all.length; });</script>\n";
  probe.replace(probe.rfind("</body>"), 7, script + "</body>");
  const fs::path probe_page = out / "probe.html";
  std::ofstream(probe_page) << probe;

  ASSERT_EQ(browse(browser, "--virtual-time-budget=5000 --dump-dom", probe_page, dir / "dom.html", dir / "dom.err"), 0)
      << read_text(dir / "dom.err");
  const std::string dom = read_text(dir / "dom.html");
  // trajectories.png and each run's trajectory.png, all decoded.
  std::size_t images = 0;
  for (std::size_t at = dom.find("<img "); at != std::string::npos; at = dom.find("<img ", at + 1)) ++images;
  EXPECT_GE(images, 3u);
  EXPECT_THAT(dom, HasSubstr("<title>decoded " + std::to_string(images) + " of " + std::to_string(images) + "</title>"));
  const std::string text = text_of(dom);
  EXPECT_THAT(text, HasSubstr("Scenario smoke"));
  EXPECT_THAT(text, HasSubstr("Software lavender " + summary.at("software").at("version").get<std::string>()));
  EXPECT_THAT(text, HasSubstr("Command lavender run smoke --set runs.count=2 --out "));
  for (const auto& [id, outcome] : runs) {
    EXPECT_THAT(text, HasSubstr(id + " — ")) << id;
    EXPECT_THAT(text, HasSubstr("Run " + id + " Seed")) << id;
    EXPECT_THAT(text, HasSubstr("Outcome " + outcome)) << id;
  }

  // The page as people see it: not blank.
  const fs::path shot = dir / "shot.png";
  ASSERT_EQ(browse(browser, "--window-size=1280,2000 --hide-scrollbars --screenshot=" + shot.string(), report,
                   dir / "shot.out", dir / "shot.err"),
            0)
      << read_text(dir / "shot.err");
  const cv::Mat picture = cv::imread(shot.string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(picture.empty()) << "no screenshot";
  EXPECT_EQ(picture.cols, 1280);
  std::set<int> colours;
  int not_white = 0;
  for (int y = 0; y < picture.rows; ++y) {
    for (int x = 0; x < picture.cols; ++x) {
      const cv::Vec3b p = picture.at<cv::Vec3b>(y, x);
      colours.insert(p[0] << 16 | p[1] << 8 | p[2]);
      not_white += p != cv::Vec3b(255, 255, 255) ? 1 : 0;
    }
  }
  // Text, tables and plots: hundreds of colours and a good share of the page inked.
  EXPECT_GT(colours.size(), 200u);
  EXPECT_GT(not_white, picture.rows * picture.cols / 50);
  if (const char* keep = std::getenv("LAVENDER_KEEP_SCREENSHOT")) fs::copy_file(shot, keep, fs::copy_options::overwrite_existing);
}

}  // namespace
}  // namespace lavender
