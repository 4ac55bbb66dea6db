#include "lavender/evaluation/junit.h"

#include <algorithm>
#include <cstdio>
#include <sstream>

#include "lavender/common/error.h"
#include "lavender/html/text.h"
#include "lavender/io/files.h"
#include "lavender/sim/report.h"

namespace lavender::evaluation {
namespace {

namespace fs = std::filesystem;

// XML 1.0 text and attribute values: html::escape's entities are XML's
// too (&#39; included), and it replaces what XML cannot hold (control
// characters, bytes that are not UTF-8) with U+FFFD.
std::string escape(const std::string& s) { return html::escape(s); }

std::string seconds(double s) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3f", s > 0 ? s : 0.0);
  return text;
}

struct Counts {
  int tests = 0, failures = 0, errors = 0, skipped = 0;
  double time = 0;
  void add(const JunitCase& c) {
    ++tests;
    failures += c.status == JunitCase::Status::kFailure;
    errors += c.status == JunitCase::Status::kError;
    skipped += c.status == JunitCase::Status::kSkipped;
    time += c.time_s > 0 ? c.time_s : 0;
  }
  void add(const Counts& o) {
    tests += o.tests, failures += o.failures, errors += o.errors, skipped += o.skipped, time += o.time;
  }
  std::string attributes() const {
    return "tests=\"" + std::to_string(tests) + "\" failures=\"" + std::to_string(failures) + "\" errors=\"" +
           std::to_string(errors) + "\" skipped=\"" + std::to_string(skipped) + "\" time=\"" + seconds(time) + "\"";
  }
};

std::string classname_part(std::string s) {
  for (char& c : s) {
    if (c == ' ' || c == '/') c = '_';
  }
  return s;
}

JunitCase run_case(const RunRow& r, const std::string& classname) {
  JunitCase c;
  c.name = r.id.empty() ? "test " + std::to_string(r.test) : r.id;
  c.classname = classname;
  c.time_s = r.wall_seconds;
  if (r.error()) {
    c.status = JunitCase::Status::kError, c.type = "error", c.message = r.reason;
  } else if (!r.success) {
    c.status = JunitCase::Status::kFailure, c.type = r.reason.empty() ? "failed" : r.reason, c.message = c.type;
  }
  std::ostringstream out;
  out << "reason: " << (r.reason.empty() ? (r.success ? "success" : "failed") : r.reason);
  char text[64];
  if (r.rmse_m) std::snprintf(text, sizeof text, "; RMSE %.4f m", *r.rmse_m), out << text;
  if (r.path_m) std::snprintf(text, sizeof text, "; path %.2f m", *r.path_m), out << text;
  if (r.plants_damaged) out << "; plants damaged " << *r.plants_damaged;
  if (r.interventions) out << "; interventions " << *r.interventions;
  c.system_out = out.str();
  return c;
}

}  // namespace

std::string junit_xml(const std::vector<JunitSuite>& suites, const std::string& name) {
  std::ostringstream body;
  Counts all;
  for (const JunitSuite& s : suites) {
    Counts counts;
    for (const JunitCase& c : s.cases) counts.add(c);
    all.add(counts);
    body << "  <testsuite name=\"" << escape(s.name) << "\" " << counts.attributes() << ">\n";
    for (const JunitCase& c : s.cases) {
      body << "    <testcase name=\"" << escape(c.name) << "\" classname=\"" << escape(c.classname) << "\" time=\""
           << seconds(c.time_s) << "\">\n";
      const char* tag = c.status == JunitCase::Status::kFailure ? "failure"
                        : c.status == JunitCase::Status::kError ? "error"
                        : c.status == JunitCase::Status::kSkipped ? "skipped"
                                                                  : nullptr;
      if (tag) {
        body << "      <" << tag << " message=\"" << escape(c.message) << "\" type=\"" << escape(c.type) << "\">"
             << escape(c.message) << "</" << tag << ">\n";
      }
      if (!c.system_out.empty()) body << "      <system-out>" << escape(c.system_out) << "</system-out>\n";
      body << "    </testcase>\n";
    }
    body << "  </testsuite>\n";
  }
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites name=\"" + escape(name) + "\" " + all.attributes() +
         ">\n" + body.str() + "</testsuites>\n";
}

void write_junit(const fs::path& file, const std::vector<JunitSuite>& suites, const std::string& name) {
  if (file.has_parent_path()) fs::create_directories(file.parent_path());
  io::write_file_atomic(file, junit_xml(suites, name));
}

std::vector<JunitSuite> junit_runs(const Results& results, const std::string& command) {
  std::vector<JunitSuite> suites;
  for (const Batch& b : results.variants) {
    const std::string scenario = b.name.empty() ? results.path.filename().string() : b.name;
    JunitSuite s;
    // Appended part by part: GCC 12 warns falsely (-Wrestrict) on `" " + string`.
    s.name = scenario;
    std::string classname = "lavender." + command + "." + classname_part(scenario);
    if (!b.variant.empty()) {
      s.name += ' ';
      s.name += b.label();
      classname += '.';
      classname += b.variant;
    }
    for (const RunRow& r : b.runs) s.cases.push_back(run_case(r, classname));
    suites.push_back(std::move(s));
  }
  return suites;
}

std::vector<JunitSuite> junit_runs_in(const fs::path& folder, const std::string& command) {
  std::error_code ec;
  if (fs::exists(folder / "summary.json", ec) || fs::exists(folder / "sweep.csv", ec)) {
    return junit_runs(load_results(folder), command);
  }
  // A shard: its runs' own files, one or two folders down (a sweep's variants).
  JunitSuite suite;
  suite.name = folder.filename().string();
  const std::string classname = "lavender." + command + "." + classname_part(suite.name);
  std::vector<fs::path> run_dirs;
  for (const auto& e : fs::recursive_directory_iterator(folder, ec)) {
    if (e.is_regular_file() && (e.path().filename() == "result.json" || e.path().filename() == "error.txt")) {
      if (std::find(run_dirs.begin(), run_dirs.end(), e.path().parent_path()) == run_dirs.end()) run_dirs.push_back(e.path().parent_path());
    }
  }
  std::sort(run_dirs.begin(), run_dirs.end());
  for (const fs::path& dir : run_dirs) {
    RunRow row;
    row.id = fs::relative(dir, folder, ec).generic_string();
    if (fs::exists(dir / "result.json", ec)) {
      const sim::RunResult r = sim::read_result_json(dir / "result.json");
      row.test = r.index + 1;
      row.success = r.success;
      row.reason = r.reason;
      row.wall_seconds = r.wall_seconds;
      if (r.metrics.rmse_samples > 0) row.rmse_m = r.metrics.rmse_m;
      row.path_m = r.metrics.path_m;
    } else {
      const std::string text = io::read_file(dir / "error.txt", "error.txt");
      row.reason = "error: " + text.substr(0, text.find('\n'));
    }
    suite.cases.push_back(run_case(row, classname));
  }
  return {suite};
}

}  // namespace lavender::evaluation
