#include "lavender/sim/regress.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "csv.h"
#include "lavender/common/error.h"
#include "lavender/io/files.h"
#include "lavender/sim/report.h"

namespace lavender::sim {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// Tables round RMSE to decimals; this slack keeps "exactly at the tolerance"
// from failing on the last bit of a decimal-to-binary conversion.
constexpr double kSlack = 1e-9;

struct RunRow {
  int test = 0;
  std::string id;
  std::optional<double> rmse;
  bool success = false;
  std::string reason;
};

// One side of the comparison, whatever file it came from.
struct Results {
  fs::path file;
  std::vector<RunRow> runs;
  std::optional<double> rmse_mean;
  int successes = 0, count = 0;
  double success_rate = 0;
};

[[noreturn]] void bad(const fs::path& file, const std::string& what) { throw InputError(file.string() + ": " + what); }

Results from_summary(const fs::path& file) {
  json j;
  try {
    j = json::parse(io::read_file(file, "summary.json"));
  } catch (const json::exception& e) {  // parse_error, and out_of_range for a number beyond a double
    bad(file, std::string("not valid JSON: ") + e.what());
  }
  auto need = [&](const json& o, const char* key, const std::string& where) -> const json& {
    if (!o.is_object() || !o.contains(key)) bad(file, where + key + ": missing");
    return o.at(key);
  };
  auto optional_number = [&](const json& v, const std::string& where) -> std::optional<double> {
    if (v.is_null()) return std::nullopt;
    if (!v.is_number()) bad(file, where + ": must be a number or null, got " + v.dump());
    return v.get<double>();
  };
  Results res;
  res.file = file;
  const json& runs = need(j, "runs", ""), &successes = need(j, "successes", ""), &rate = need(j, "success_rate", "");
  if (!runs.is_number_integer() || !successes.is_number_integer() || !rate.is_number()) {
    bad(file, "runs, successes and success_rate must be numbers");
  }
  res.count = runs.get<int>(), res.successes = successes.get<int>(), res.success_rate = rate.get<double>();
  res.rmse_mean = optional_number(need(j, "rmse_mean_m", ""), "rmse_mean_m");
  const json& per_run = need(j, "per_run", "");
  if (!per_run.is_array()) bad(file, "per_run: must be a list");
  for (std::size_t i = 0; i < per_run.size(); ++i) {
    const std::string where = "per_run[" + std::to_string(i) + "].";
    const json& e = per_run[i];
    RunRow row;
    row.test = static_cast<int>(i) + 1;  // older summaries have no "test": position is the test number
    if (e.is_object() && e.contains("test")) {
      if (!e["test"].is_number_integer()) bad(file, where + "test: must be an integer");
      row.test = e["test"].get<int>();
    }
    if (e.is_object() && e.contains("id") && e["id"].is_string()) row.id = e["id"].get<std::string>();
    if (e.is_object() && e.contains("reason") && e["reason"].is_string()) row.reason = e["reason"].get<std::string>();
    row.rmse = optional_number(need(e, "rmse_m", where), where + "rmse_m");
    const json& ok = need(e, "success", where);
    if (!ok.is_boolean()) bad(file, where + "success: must be true or false, got " + ok.dump());
    row.success = ok.get<bool>();
    res.runs.push_back(row);
  }
  return res;
}

Results from_table(const fs::path& file) {
  std::istringstream in(io::read_file(file, "table.csv"));
  std::string line;
  std::vector<std::string> header, cells;
  if (!std::getline(in, line) || !csv::split(line, header)) bad(file, "empty or unreadable header");
  std::map<std::string, std::size_t> col;
  for (std::size_t i = 0; i < header.size(); ++i) col[header[i]] = i;
  for (const char* k : {"test", "rmse_m", "success", "successes", "runs"}) {
    if (!col.count(k)) bad(file, std::string("no column '") + k + "' (is this a lavender table.csv?)");
  }
  Results res;
  res.file = file;
  bool overall = false;
  for (int n = 2; std::getline(in, line); ++n) {
    if (line.empty() || line == "\r") continue;
    const std::string where = "line " + std::to_string(n) + ": ";
    if (!csv::split(line, cells) || cells.size() != header.size()) bad(file, where + "wrong number of cells");
    auto cell = [&](const char* k) { return cells[col[k]]; };
    auto number = [&](const char* k) -> std::optional<double> {
      const std::string s = cell(k);
      if (s.empty()) return std::nullopt;
      char* end = nullptr;
      const double v = std::strtod(s.c_str(), &end);
      if (end != s.c_str() + s.size()) bad(file, where + k + ": not a number: " + s);
      return v;
    };
    // A count as an int; a fraction, an infinity or one past int's range is refused (casting it is undefined).
    const auto whole = [&](double v, const char* k) {
      if (!(std::abs(v) <= 1e9) || v != std::floor(v)) bad(file, where + k + ": must be a whole number, got " + std::to_string(v));
      return static_cast<int>(v);
    };
    if (cell("test") == "overall") {
      overall = true;
      res.rmse_mean = number("rmse_m");
      const auto rate = number("success"), succ = number("successes"), runs = number("runs");
      if (!rate || !succ || !runs) bad(file, where + "overall: success, successes and runs must be filled");
      res.success_rate = *rate, res.successes = whole(*succ, "successes"), res.count = whole(*runs, "runs");
      continue;
    }
    RunRow row;
    const auto test = number("test");
    if (!test) bad(file, where + "test: must be a test number or 'overall'");
    row.test = whole(*test, "test");
    if (col.count("id")) row.id = cell("id");
    if (col.count("reason")) row.reason = cell("reason");
    row.rmse = number("rmse_m");
    const std::string ok = cell("success");
    if (ok != "0" && ok != "1") bad(file, where + "success: must be 0 or 1, got '" + ok + "'");
    row.success = ok == "1";
    res.runs.push_back(row);
  }
  if (!overall) bad(file, "no 'overall' row");
  return res;
}

Results load(const fs::path& path) {
  fs::path file = path;
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    file = path / "summary.json";
    if (!fs::exists(file, ec)) file = path / "table.csv";
    if (!fs::exists(file, ec)) bad(path, "holds neither summary.json nor table.csv");
  }
  if (file.extension() == ".csv") return from_table(file);
  if (file.extension() != ".json") {
    bad(file, "lavender regress takes a results folder, its summary.json or its table.csv, not a " +
                  (file.extension().empty() ? std::string("file without an extension") : file.extension().string() + " file"));
  }
  return from_summary(file);
}

std::string rmse_text(const std::optional<double>& v) {
  if (!v) return "-";
  char text[32];
  std::snprintf(text, sizeof text, "%.4f", *v);
  return text;
}

std::string delta_text(const std::optional<double>& b, const std::optional<double>& c, int decimals, double scale,
                       const char* unit) {
  if (!b || !c) return "";
  char text[32];
  std::snprintf(text, sizeof text, "%+.*f%s", decimals, (*c - *b) * scale, unit);
  return text;
}

std::string run_name(const RunRow& r) {
  return "test " + std::to_string(r.test) + (r.id.empty() ? "" : " (" + r.id + ")");
}

}  // namespace

RegressReport regress(const fs::path& baseline, const fs::path& current, const RegressOptions& options) {
  const Results b = load(baseline), c = load(current);
  const double tol = options.tol_rmse_m;

  // Ids identify runs across edits of a scenario; test numbers only where a side lacks them.
  auto all_ids = [](const Results& r) {
    return std::all_of(r.runs.begin(), r.runs.end(), [](const RunRow& x) { return !x.id.empty(); });
  };
  const bool by_id = all_ids(b) && all_ids(c);
  auto same = [by_id](const RunRow& x, const RunRow& y) { return by_id ? x.id == y.id : x.test == y.test; };

  RegressReport report;
  std::vector<std::array<std::string, 3>> shown;  // baseline, current, delta texts of each row
  auto add = [&](RegressRow row, std::string bt, std::string ct, std::string dt) {
    report.regressed = report.regressed || row.regressed;
    report.rows.push_back(std::move(row));
    shown.push_back({std::move(bt), std::move(ct), std::move(dt)});
  };

  for (const RunRow& br : b.runs) {
    const auto it = std::find_if(c.runs.begin(), c.runs.end(), [&](const RunRow& x) { return same(br, x); });
    RegressRow row{run_name(br), br.rmse, std::nullopt, "ok", false};
    if (it == c.runs.end()) {
      row.verdict = "REGRESSED: missing from the current results", row.regressed = true;
      add(row, rmse_text(br.rmse), "-", "");
      continue;
    }
    row.current = it->rmse;
    std::vector<std::string> why;
    if (br.success && !it->success) why.push_back("now fails (" + (it->reason.empty() ? "failed" : it->reason) + ")");
    if (br.rmse && !it->rmse) why.push_back("no RMSE now");
    if (br.rmse && it->rmse && *it->rmse > *br.rmse + tol + kSlack) why.push_back("RMSE rose by more than the tolerance");
    if (!why.empty()) {
      row.regressed = true;
      row.verdict = "REGRESSED:";
      for (std::size_t i = 0; i < why.size(); ++i) row.verdict += (i ? "; " : " ") + why[i];
    }
    add(row, rmse_text(br.rmse), rmse_text(it->rmse), delta_text(br.rmse, it->rmse, 4, 1, ""));
  }
  for (const RunRow& cr : c.runs) {
    if (std::none_of(b.runs.begin(), b.runs.end(), [&](const RunRow& x) { return same(x, cr); })) {
      add({run_name(cr), std::nullopt, cr.rmse, "new", false}, "-", rmse_text(cr.rmse), "");
    }
  }

  RegressRow mean{"overall RMSE", b.rmse_mean, c.rmse_mean, "ok", false};
  if (b.rmse_mean && !c.rmse_mean) mean.verdict = "REGRESSED: no RMSE now", mean.regressed = true;
  if (b.rmse_mean && c.rmse_mean && *c.rmse_mean > *b.rmse_mean + tol + kSlack) {
    mean.verdict = "REGRESSED: RMSE mean rose by more than the tolerance", mean.regressed = true;
  }
  add(mean, rmse_text(b.rmse_mean), rmse_text(c.rmse_mean), delta_text(b.rmse_mean, c.rmse_mean, 4, 1, ""));

  RegressRow rate{"success rate", b.success_rate, c.success_rate, "ok", false};
  if (c.success_rate < b.success_rate - options.tol_success - kSlack) {
    rate.verdict = "REGRESSED: success rate dropped by more than the tolerance", rate.regressed = true;
  }
  add(rate, success_rate_text(b.successes, b.count), success_rate_text(c.successes, c.count),
      delta_text(b.success_rate, c.success_rate, 1, 100, " %"));

  // The table, in columns as wide as their widest cell.
  std::size_t w[4] = {3, 8, 7, 5};
  for (std::size_t i = 0; i < report.rows.size(); ++i) {
    w[0] = std::max(w[0], report.rows[i].name.size());
    for (int k = 0; k < 3; ++k) w[k + 1] = std::max(w[k + 1], shown[i][k].size());
  }
  std::ostringstream out;
  auto pad = [](const std::string& s, std::size_t n, bool right) {
    const std::string fill(n > s.size() ? n - s.size() : 0, ' ');
    return right ? fill + s : s + fill;
  };
  char tols[160];
  std::snprintf(tols, sizeof tols, "tolerances: RMSE may rise by %.4f m; success rate may drop by %.1f %%\n", tol,
                100 * options.tol_success);
  out << "baseline: " << b.file.string() << "\ncurrent:  " << c.file.string() << "\n" << tols << "\n";
  out << pad("row", w[0], false) << "  " << pad("baseline", w[1], true) << "  " << pad("current", w[2], true) << "  "
      << pad("delta", w[3], true) << "  verdict\n";
  int bad_rows = 0;
  for (std::size_t i = 0; i < report.rows.size(); ++i) {
    const auto& row = report.rows[i];
    bad_rows += row.regressed ? 1 : 0;
    out << pad(row.name, w[0], false) << "  " << pad(shown[i][0], w[1], true) << "  " << pad(shown[i][1], w[2], true)
        << "  " << pad(shown[i][2], w[3], true) << "  " << row.verdict << "\n";
  }
  out << "\nresult: " << (report.regressed ? "REGRESSED (" + std::to_string(bad_rows) + " of " +
                                                 std::to_string(report.rows.size()) + " rows)"
                                           : "ok (" + std::to_string(report.rows.size()) + " rows)")
      << "\n";
  report.text = out.str();
  return report;
}

}  // namespace lavender::sim
