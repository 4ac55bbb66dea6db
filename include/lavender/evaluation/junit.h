// JUnit XML, the test report CI systems read (Jenkins' junit step, GitLab's
// artifacts:reports:junit): <testsuites> of <testsuite>s of <testcase>s,
// each passed, or with one <failure>, <error> or <skipped>. The schema the
// files follow is tests/evaluation/junit.xsd (docs/evaluation.md#junit-xml).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "lavender/evaluation/results.h"

namespace lavender::evaluation {

struct JunitCase {
  enum class Status { kPassed, kFailure, kError, kSkipped };
  std::string name;            // the run's id, the check's name
  std::string classname;       // "lavender.run.paper_sim", "lavender.regress.smoke"...
  double time_s = 0;           // seconds it took (0 for a check)
  Status status = Status::kPassed;
  std::string message;         // why it failed, erred or was skipped (the run's reason)
  std::string type;            // a short kind: the outcome ("collision"), "regression", "threshold"
  std::string system_out;      // figures, for people (RMSE, path, ...)
};

struct JunitSuite {
  std::string name;
  std::vector<JunitCase> cases;
};

// The document: tests, failures, errors, skipped and time (the sum of its
// cases') on every suite and on <testsuites>. Text is escaped for XML 1.0;
// what XML cannot hold (control characters, bytes that are not UTF-8)
// becomes U+FFFD.
std::string junit_xml(const std::vector<JunitSuite>& suites, const std::string& name);

// Written atomically to `file` (its folder made if missing).
void write_junit(const std::filesystem::path& file, const std::vector<JunitSuite>& suites, const std::string& name);

// A suite per batch (a sweep: per variant) of `command`'s results, a case per
// run: passed when it succeeded, <failure> with its reason when it failed,
// <error> when it could not be carried out (outcome error).
std::vector<JunitSuite> junit_runs(const Results& results, const std::string& command);

// The same for a folder of `lavender run`: its summary.json or sweep.csv, or,
// for a shard's folder (no reports of its own), each run's result.json (a
// run folder with only error.txt is an <error>).
std::vector<JunitSuite> junit_runs_in(const std::filesystem::path& folder, const std::string& command);

}  // namespace lavender::evaluation
