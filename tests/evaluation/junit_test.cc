// JUnit XML (junit.h): counts and escaping by hand, and files written by the
// real program (`run`, `run --shard`, `merge`, `regress`, `compare`) valid
// against tests/evaluation/junit.xsd by xmllint, with failures and errors
// where the results have them.
#include "lavender/evaluation/junit.h"

#include <cstdlib>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "../sim/fake_runs.h"
#include "cli.h"
#include "lavender/io/files.h"
#include "lavender/sim/report.h"

namespace lavender::evaluation {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using lavender::testing::read_text;
using lavender::testing::run_lavender;
using lavender::testing::ScratchDir;

// xmllint's verdict on `file` against the schema: "" when valid, else what it printed.
std::string schema_errors(const std::filesystem::path& file) {
  const std::string log = file.string() + ".xmllint";
  const std::string cmd = "xmllint --noout --schema '" LAVENDER_JUNIT_XSD "' '" + file.string() + "' > '" + log + "' 2>&1";
  const int status = std::system(cmd.c_str());
  return status == 0 ? "" : "xmllint exit " + std::to_string(status) + ":\n" + read_text(log);
}

TEST(Junit, CountsAndEscaping) {
  JunitSuite s{"a <suite> & \"more\"", {}};
  s.cases.push_back({"ok", "lavender.x", 1.25, JunitCase::Status::kPassed, "", "", "RMSE 0.04 m"});
  s.cases.push_back({"bad", "lavender.x", 0.5, JunitCase::Status::kFailure, "collision at x < 3 & y > 1", "collision", ""});
  s.cases.push_back({"broken", "lavender.x", 0, JunitCase::Status::kError, "error: no such file\x01 \xff", "error", ""});
  const std::string xml = junit_xml({s}, "lavender test");
  EXPECT_THAT(xml, HasSubstr("<testsuites name=\"lavender test\" tests=\"3\" failures=\"1\" errors=\"1\" skipped=\"0\" time=\"1.750\">"));
  EXPECT_THAT(xml, HasSubstr("<testsuite name=\"a &lt;suite&gt; &amp; &quot;more&quot;\""));
  EXPECT_THAT(xml, HasSubstr("<failure message=\"collision at x &lt; 3 &amp; y &gt; 1\" type=\"collision\">"));
  // A control character and a byte that is not UTF-8: neither can stand in XML.
  EXPECT_THAT(xml, HasSubstr("error: no such file\xEF\xBF\xBD \xEF\xBF\xBD"));
  EXPECT_THAT(xml, HasSubstr("<system-out>RMSE 0.04 m</system-out>"));
  ScratchDir dir("junit_unit");
  io::write_file_atomic(dir / "j.xml", xml);
  EXPECT_EQ(schema_errors(dir / "j.xml"), "");
}

TEST(Junit, FailedRunsAreFailuresErrorsAreErrors) {
  ScratchDir dir("junit_runs");
  std::vector<sim::RunResult> runs = {sim::testing::fake_run(0, 0.03, 8),
                                      sim::testing::fake_run(1, 0.05, 3, false, sim::Outcome::kCollision),
                                      sim::testing::fake_run(2, 0.0, 0, false, sim::Outcome::kError)};
  runs[2].reason = "error: worker killed by signal 9";
  runs[2].metrics.rmse_samples = 0;
  sim::write_batch_files(dir / "res", runs, {}, {{"name", "fake"}}, 1.0, "fake");
  const auto suites = junit_runs_in(dir / "res", "run");
  ASSERT_EQ(suites.size(), 1u);
  ASSERT_EQ(suites[0].cases.size(), 3u);
  EXPECT_EQ(suites[0].cases[0].status, JunitCase::Status::kPassed);
  EXPECT_EQ(suites[0].cases[1].status, JunitCase::Status::kFailure);
  EXPECT_EQ(suites[0].cases[1].message, "collision");
  EXPECT_EQ(suites[0].cases[2].status, JunitCase::Status::kError);
  EXPECT_EQ(suites[0].cases[2].message, "error: worker killed by signal 9");
  EXPECT_EQ(suites[0].cases[0].classname, "lavender.run.fake");
  write_junit(dir / "out" / "j.xml", suites, "lavender run");
  EXPECT_EQ(schema_errors(dir / "out" / "j.xml"), "");

  // regress and compare through the program, one check failing each.
  auto worse = runs;
  worse[0].metrics.rmse_m = 0.09;
  sim::write_batch_files(dir / "worse", worse, {}, {{"name", "fake"}}, 1.0, "fake");
  const auto reg = run_lavender("regress " + (dir / "res").string() + " " + (dir / "worse").string() + " --junit " +
                                (dir / "regress.xml").string());
  EXPECT_EQ(reg.status, 1) << reg.out << reg.err;
  EXPECT_EQ(schema_errors(dir / "regress.xml"), "");
  const std::string rx = read_text(dir / "regress.xml");
  EXPECT_THAT(rx, HasSubstr("<testcase name=\"test 1 (run_0_seed_1)\" classname=\"lavender.regress\""));
  EXPECT_THAT(rx, HasSubstr("failures=\"2\""));  // the run and the overall RMSE
  const auto cmp = run_lavender("compare " + (dir / "res").string() + " " + (dir / "worse").string() +
                                " --max-success-drop 0 --max-rmse-rise 0.005 --junit " + (dir / "compare.xml").string());
  EXPECT_EQ(cmp.status, 1) << cmp.out << cmp.err;
  EXPECT_EQ(schema_errors(dir / "compare.xml"), "");
  const std::string cx = read_text(dir / "compare.xml");
  EXPECT_THAT(cx, HasSubstr("tests=\"2\" failures=\"1\""));
  EXPECT_THAT(cx, HasSubstr("<testcase name=\"success rate may drop by at most 0.0 % of the runs\""));
}

// Real runs of the smoke scenario, two shards of two runs, and their merge.
TEST(Junit, RunShardsAndMergeWriteValidFiles) {
  ScratchDir dir("junit_cli");
  for (int k = 1; k <= 2; ++k) {
    const std::string shard = (dir / ("shard" + std::to_string(k))).string();
    const auto r = run_lavender("run smoke --set runs.count=2 --out " + shard + " --shard " + std::to_string(k) +
                                "/2 --junit " + shard + ".xml");
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(schema_errors(shard + ".xml"), "");
    EXPECT_THAT(read_text(shard + ".xml"), HasSubstr("tests=\"1\""));
  }
  const auto m = run_lavender("merge " + (dir / "shard1").string() + " " + (dir / "shard2").string() + " --out " +
                              (dir / "merged").string() + " --junit " + (dir / "merged.xml").string());
  ASSERT_EQ(m.status, 0) << m.err;
  EXPECT_EQ(schema_errors(dir / "merged.xml"), "");
  const std::string x = read_text(dir / "merged.xml");
  EXPECT_THAT(x, HasSubstr("<testsuite name=\"smoke\" tests=\"2\""));
  EXPECT_THAT(x, HasSubstr("<testcase name=\"run_00_seed_1\" classname=\"lavender.merge.smoke\""));
  EXPECT_THAT(x, HasSubstr("<system-out>reason: "));
  // Every command documents its exit statuses.
  const auto usage = run_lavender("--help");
  for (const char* command : {"run", "field", "replay", "export-bag", "merge", "regress", "compare", "render", "train",
                              "eval-seg", "dataset"}) {
    const auto help = run_lavender(std::string(command) + " --help");
    EXPECT_THAT(help.out, HasSubstr("exit status:\n  0  ")) << command;
    EXPECT_THAT(help.out, HasSubstr("\n  2  bad input")) << command;
  }
  EXPECT_THAT(usage.out, Not(HasSubstr("unknown")));
}

}  // namespace
}  // namespace lavender::evaluation
