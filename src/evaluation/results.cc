#include "lavender/evaluation/results.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <sstream>

#include "lavender/io/csv.h"
#include "lavender/common/error.h"
#include "lavender/io/files.h"

namespace lavender::evaluation {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

[[noreturn]] void bad(const fs::path& file, const std::string& what) { throw InputError(file.string() + ": " + what); }

// Reads a JSON file; InputError naming it when it is not JSON.
json read_json(const fs::path& file, const char* what) {
  try {
    return json::parse(io::read_file(file, what));
  } catch (const json::exception& e) {  // parse_error, and out_of_range for a number beyond a double
    bad(file, std::string("not valid JSON: ") + e.what());
  }
}

// Typed optional fields of one JSON object, errors naming the file and key.
struct Fields {
  const fs::path& file;
  const json& o;
  std::string where;
  bool has(const char* key) const { return o.is_object() && o.contains(key) && !o.at(key).is_null(); }
  const json& need(const char* key) const {
    if (!o.is_object() || !o.contains(key)) bad(file, where + key + ": missing");
    return o.at(key);
  }
  std::optional<double> number(const char* key) const {
    if (!has(key)) return std::nullopt;
    if (!o.at(key).is_number()) bad(file, where + key + ": must be a number or null, got " + o.at(key).dump());
    return o.at(key).get<double>();
  }
  std::optional<int> integer(const char* key) const {
    if (!has(key)) return std::nullopt;
    const json& v = o.at(key);
    if (!v.is_number_integer() || std::abs(v.get<double>()) > 1e9) bad(file, where + key + ": must be an integer, got " + v.dump());
    return v.get<int>();
  }
  std::string text(const char* key) const { return has(key) && o.at(key).is_string() ? o.at(key).get<std::string>() : ""; }
  bool boolean(const char* key) const {
    const json& v = need(key);
    if (!v.is_boolean()) bad(file, where + key + ": must be true or false, got " + v.dump());
    return v.get<bool>();
  }
};

// A coverage run's corridors from its result.json; nullopt when it has none.
std::optional<std::vector<CorridorRow>> corridors_from_result(const fs::path& file) {
  const json j = read_json(file, "result.json");
  if (!j.is_object() || !j.contains("coverage") || !j["coverage"].is_object()) return std::nullopt;
  const json& list = j["coverage"].value("corridors", json::array());
  if (!list.is_array()) bad(file, "coverage.corridors: must be a list");
  std::vector<CorridorRow> rows;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const Fields e{file, list[i], "coverage.corridors[" + std::to_string(i) + "]."};
    CorridorRow c;
    c.leg = e.integer("leg").value_or(static_cast<int>(i));
    c.corridor = e.integer("corridor").value_or(0);
    c.success = e.boolean("success");
    c.reason = e.text("reason");
    c.entry_lateral_m = e.number("entry_lateral_m");
    c.entry_heading_deg = e.number("entry_heading_deg");
    if (e.has("metrics")) {
      const Fields m{file, e.o.at("metrics"), e.where + "metrics."};
      if (m.integer("rmse_samples").value_or(1) > 0) c.rmse_m = m.number("rmse_m");
      c.plants_damaged = m.integer("plants_damaged");
    }
    rows.push_back(c);
  }
  return rows;
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t"), e = s.find_last_not_of(" \t\r");
  return b == std::string::npos ? "" : s.substr(b, e - b + 1);
}

// The cells of a Markdown table row "| a | b |".
std::vector<std::string> md_cells(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(trim(line));
  while (std::getline(in, cell, '|')) cells.push_back(trim(cell));
  if (!cells.empty() && cells.front().empty()) cells.erase(cells.begin());
  return cells;
}

// The corridor tables of table.md (report.h's corridor_table_markdown), by
// run id: for results whose run folders are not kept (the baselines).
std::map<std::string, std::vector<CorridorRow>> corridors_from_table_md(const fs::path& file) {
  std::map<std::string, std::vector<CorridorRow>> out;
  std::error_code ec;
  if (!fs::exists(file, ec)) return out;
  std::istringstream in(io::read_file(file, "table.md"));
  std::string line, id;
  std::map<std::string, std::size_t> col;
  auto number = [](const std::string& s) -> std::optional<double> {
    if (s.empty() || s == "–" || s == "-") return std::nullopt;
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    if (end != s.c_str() + s.size()) return std::nullopt;
    return v;
  };
  while (std::getline(in, line)) {
    if (line.rfind("#### test ", 0) == 0) {
      const auto open = line.find('('), close = line.find(')');
      id = open != std::string::npos && close > open ? line.substr(open + 1, close - open - 1) : "";
      col.clear();
      continue;
    }
    if (id.empty() || line.rfind("|", 0) != 0) continue;
    const auto cells = md_cells(line);
    if (col.empty()) {
      for (std::size_t i = 0; i < cells.size(); ++i) col[cells[i]] = i;
      if (!col.count("Corridor") || !col.count("RMSE [m]") || !col.count("Result")) id.clear();
      continue;
    }
    if (cells.empty() || cells[0].find("---") != std::string::npos || cells.size() < col.size()) continue;
    auto at = [&](const char* k) { return col.count(k) ? cells[col[k]] : std::string(); };
    CorridorRow c;
    c.leg = static_cast<int>(out[id].size());
    c.corridor = static_cast<int>(number(at("Corridor")).value_or(0));
    const std::string result = at("Result");
    c.reason = result.substr(0, result.find(' '));
    c.success = c.reason == "success";
    c.rmse_m = number(at("RMSE [m]"));
    c.entry_lateral_m = number(at("Entry lateral [m]"));
    c.entry_heading_deg = number(at("Entry heading [deg]"));
    if (const auto d = number(at("Plants damaged"))) c.plants_damaged = static_cast<int>(*d);
    out[id].push_back(c);
  }
  return out;
}

Batch from_summary(const fs::path& file) {
  const json j = read_json(file, "summary.json");
  const Fields top{file, j, ""};
  Batch res;
  res.file = file;
  const json &runs = top.need("runs"), &successes = top.need("successes"), &rate = top.need("success_rate");
  if (!runs.is_number_integer() || !successes.is_number_integer() || !rate.is_number()) {
    bad(file, "runs, successes and success_rate must be numbers");
  }
  res.count = runs.get<int>(), res.successes = successes.get<int>(), res.success_rate = rate.get<double>();
  top.need("rmse_mean_m");
  res.rmse_mean_m = top.number("rmse_mean_m");
  if (top.has("config_used") && j["config_used"].is_object() && !j["config_used"].empty()) {
    res.config_used = j["config_used"];
    if (j["config_used"].contains("name") && j["config_used"]["name"].is_string()) res.name = j["config_used"]["name"];
  }
  const json& per_run = top.need("per_run");
  if (!per_run.is_array()) bad(file, "per_run: must be a list");
  const fs::path dir = file.parent_path();
  std::optional<std::map<std::string, std::vector<CorridorRow>>> from_md;  // read once, when needed
  for (std::size_t i = 0; i < per_run.size(); ++i) {
    const Fields e{file, per_run[i], "per_run[" + std::to_string(i) + "]."};
    RunRow row;
    row.test = e.integer("test").value_or(static_cast<int>(i) + 1);  // older summaries: position is the test number
    row.id = e.text("id");
    row.reason = e.text("reason");
    if (e.has("seed")) {
      if (!e.o["seed"].is_number_unsigned()) bad(file, e.where + "seed: must be a whole number >= 0, got " + e.o["seed"].dump());
      row.seed = e.o["seed"].get<std::uint64_t>();
    }
    row.corridor = e.integer("corridor");
    e.need("rmse_m");
    row.rmse_m = e.number("rmse_m");
    row.path_m = e.number("path_m");
    row.wall_seconds = e.number("wall_seconds").value_or(0);
    row.success = e.boolean("success");
    row.plants_damaged = e.integer("plants_damaged");
    row.interventions = e.integer("interventions");
    row.autonomous_distance_m = e.number("autonomous_distance_m");
    row.metres_per_intervention = e.number("metres_per_intervention");
    row.time_lost_s = e.number("time_lost_s");
    if (e.has("coverage")) {
      std::error_code ec;
      const fs::path result = dir / row.id / "result.json";
      // A run folder's own name only: an id that is a path reaches nothing outside.
      const bool plain = !row.id.empty() && row.id.find('/') == std::string::npos && row.id != "." && row.id != "..";
      if (plain && fs::exists(result, ec)) row.corridors = corridors_from_result(result);
      if (!row.corridors) {
        if (!from_md) from_md = corridors_from_table_md(dir / "table.md");
        if (from_md->count(row.id)) row.corridors = from_md->at(row.id);
      }
    }
    res.runs.push_back(std::move(row));
  }
  return res;
}

Batch from_table(const fs::path& file) {
  std::istringstream in(io::read_file(file, "table.csv"));
  std::string line;
  std::vector<std::string> header, cells;
  if (!std::getline(in, line) || !io::csv::split(line, header)) bad(file, "empty or unreadable header");
  std::map<std::string, std::size_t> col;
  for (std::size_t i = 0; i < header.size(); ++i) col[header[i]] = i;
  for (const char* k : {"test", "rmse_m", "success", "successes", "runs"}) {
    if (!col.count(k)) bad(file, std::string("no column '") + k + "' (is this a lavender table.csv?)");
  }
  Batch res;
  res.file = file;
  bool overall = false;
  for (int n = 2; std::getline(in, line); ++n) {
    if (line.empty() || line == "\r") continue;
    const std::string where = "line " + std::to_string(n) + ": ";
    if (!io::csv::split(line, cells) || cells.size() != header.size()) bad(file, where + "wrong number of cells");
    auto cell = [&](const char* k) { return col.count(k) ? cells[col[k]] : std::string(); };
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
    const auto whole_or_none = [&](const char* k) -> std::optional<int> {
      const auto v = number(k);
      return v ? std::optional<int>(whole(*v, k)) : std::nullopt;
    };
    if (cell("test") == "overall") {
      overall = true;
      res.rmse_mean_m = number("rmse_m");
      const auto rate = number("success"), succ = number("successes"), runs = number("runs");
      if (!rate || !succ || !runs) bad(file, where + "overall: success, successes and runs must be filled");
      res.success_rate = *rate, res.successes = whole(*succ, "successes"), res.count = whole(*runs, "runs");
      continue;
    }
    RunRow row;
    const auto test = number("test");
    if (!test) bad(file, where + "test: must be a test number or 'overall'");
    row.test = whole(*test, "test");
    row.id = cell("id");
    row.reason = cell("reason");
    if (const auto seed = number("seed"); seed && *seed >= 0 && *seed == std::floor(*seed)) {
      row.seed = static_cast<std::uint64_t>(*seed);
    }
    row.rmse_m = number("rmse_m");
    row.path_m = number("path_m");
    row.plants_damaged = whole_or_none("plants_damaged");
    row.interventions = whole_or_none("interventions");
    const std::string ok = cell("success");
    if (ok != "0" && ok != "1") bad(file, where + "success: must be 0 or 1, got '" + ok + "'");
    row.success = ok == "1";
    res.runs.push_back(std::move(row));
  }
  if (!overall) bad(file, "no 'overall' row");
  return res;
}

Batch load_batch_file(const fs::path& file) {
  if (file.extension() == ".csv") return from_table(file);
  if (file.extension() != ".json") {
    bad(file, "lavender regress and compare take a results folder, its summary.json or its table.csv, not a " +
                  (file.extension().empty() ? std::string("file without an extension") : file.extension().string() + " file"));
  }
  return from_summary(file);
}

// sweep.csv's rows: each variant's folder (variant_<index, 3 digits>, as
// plans name them) and its swept values.
std::vector<Batch> load_sweep(const fs::path& dir) {
  const fs::path file = dir / "sweep.csv";
  std::istringstream in(io::read_file(file, "sweep.csv"));
  std::string line;
  std::vector<std::string> header, cells;
  if (!std::getline(in, line) || !io::csv::split(line, header) || header.empty() || header[0] != "variant") {
    bad(file, "no 'variant' column first (is this a lavender sweep.csv?)");
  }
  const auto runs_col = std::find(header.begin(), header.end(), "runs");
  if (runs_col == header.end()) bad(file, "no column 'runs'");
  const std::size_t n_keys = static_cast<std::size_t>(runs_col - header.begin()) - 1;
  std::vector<Batch> variants;
  for (int n = 2; std::getline(in, line); ++n) {
    if (line.empty() || line == "\r") continue;
    if (!io::csv::split(line, cells) || cells.size() != header.size()) bad(file, "line " + std::to_string(n) + ": wrong number of cells");
    char* end = nullptr;
    const long index = std::strtol(cells[0].c_str(), &end, 10);
    if (cells[0].empty() || end != cells[0].c_str() + cells[0].size() || index < 0 || index > 999999) {
      bad(file, "line " + std::to_string(n) + ": variant: must be a whole number >= 0, got '" + cells[0] + "'");
    }
    char id[32];
    std::snprintf(id, sizeof id, "variant_%03ld", index);
    std::error_code ec;
    if (!fs::exists(dir / id / "summary.json", ec)) bad(file, "line " + std::to_string(n) + ": variant " + cells[0] + ": " + (dir / id / "summary.json").string() + " is missing");
    Batch b = from_summary(dir / id / "summary.json");
    b.variant = id;
    for (std::size_t k = 0; k < n_keys; ++k) {
      if (!cells[k + 1].empty()) b.values.emplace_back(header[k + 1], cells[k + 1]);
    }
    variants.push_back(std::move(b));
  }
  if (variants.empty()) bad(file, "no variants");
  return variants;
}

// Flattened leaves of a configuration: "controller.mode" -> "\"paper\"";
// lists are one leaf. A sweep variant's values replace what they set.
std::map<std::string, std::string> flatten(const Batch& b) {
  std::map<std::string, std::string> out;
  const auto walk = [&out](const auto& self, const json& j, const std::string& path) -> void {
    if (j.is_object() && !j.empty()) {
      for (const auto& [k, v] : j.items()) self(self, v, path.empty() ? k : path + "." + k);
    } else {
      out[path] = j.dump();
    }
  };
  if (b.config_used) walk(walk, *b.config_used, "");
  for (const auto& [key, value] : b.values) {
    // A swept value as written (2027, paper): as JSON when it reads as JSON, else as a string.
    const json v = json::parse(value, nullptr, false);
    out[key] = v.is_discarded() ? json(value).dump() : v.dump();
  }
  return out;
}

bool test_case_key(const std::string& key) {
  for (const char* prefix : {"name", "world", "corridors", "runs", "start", "coverage.count", "coverage.first",
                             "coverage.pattern", "coverage.corridors"}) {
    const std::string p = prefix;
    if (key == p || key.rfind(p + ".", 0) == 0) return true;
  }
  return false;
}

std::vector<Difference> differences(const Batch& a, const Batch& b, bool test_cases) {
  const auto fa = flatten(a), fb = flatten(b);
  std::vector<Difference> out;
  std::map<std::string, std::pair<std::string, std::string>> all;
  for (const auto& [k, v] : fa) all[k].first = v;
  for (const auto& [k, v] : fb) all[k].second = v;
  for (const auto& [k, v] : all) {
    // A key one side lacks is a newer program's setting (its default then
    // unstated), not another test case: listed with the settings.
    const bool both = !v.first.empty() && !v.second.empty();
    if (v.first == v.second || (both && test_case_key(k)) != test_cases) continue;
    out.push_back({k, v.first.empty() ? "(absent)" : v.first, v.second.empty() ? "(absent)" : v.second, !both});
  }
  return out;
}

std::string runs_text(const Batch& b) {
  std::string s;
  for (const RunRow& r : b.runs) {
    s += (s.empty() ? "" : ", ") + (r.id.empty() ? "test " + std::to_string(r.test) : r.id);
    if (r.seed) s += " seed " + std::to_string(*r.seed);
  }
  return "[" + s + "]";
}

}  // namespace

std::string RunRow::name() const { return "test " + std::to_string(test) + (id.empty() ? "" : " (" + id + ")"); }

std::string Batch::label() const {
  if (variant.empty()) return "";
  std::string s = variant;
  for (std::size_t i = 0; i < values.size(); ++i) s += (i ? " " : " (") + values[i].first + "=" + values[i].second;
  if (!values.empty()) s += ")";
  return s.size() > 60 ? variant : s;
}

Results load_results(const fs::path& path) {
  Results res;
  res.path = path;
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    if (fs::exists(path / "summary.json", ec)) {
      res.variants.push_back(from_summary(path / "summary.json"));
    } else if (fs::exists(path / "sweep.csv", ec)) {
      res.sweep = true;
      res.variants = load_sweep(path);
    } else if (fs::exists(path / "table.csv", ec)) {
      res.variants.push_back(from_table(path / "table.csv"));
    } else {
      bad(path, "holds neither summary.json, sweep.csv nor table.csv");
    }
    return res;
  }
  if (path.filename() == "sweep.csv") return load_results(path.parent_path().empty() ? fs::path(".") : path.parent_path());
  res.variants.push_back(load_batch_file(path));
  return res;
}

std::string differences_text(const std::vector<Difference>& differences, const std::string& indent) {
  std::string out;
  std::map<std::string, int> one_sided;  // top-level key -> count
  for (const Difference& d : differences) {
    if (d.one_side) {
      ++one_sided[d.key.substr(0, d.key.find('.'))];
    } else {
      out += indent + d.key + ": " + d.baseline + " -> " + d.current + "\n";
    }
  }
  if (!one_sided.empty()) {
    std::string list;
    for (const auto& [key, n] : one_sided) list += (list.empty() ? "" : ", ") + key + " (" + std::to_string(n) + (n == 1 ? " key)" : " keys)");
    out += indent + "recorded by one side only (settings added to the program in between): " + list + "\n";
  }
  return out;
}

std::string settings_text(const std::vector<Difference>& differences, const std::string& what) {
  if (differences.empty()) return "settings: the same\n";
  const bool real = std::any_of(differences.begin(), differences.end(), [](const Difference& d) { return !d.one_side; });
  return (real ? "settings that differ (" + what + "):\n" : std::string("settings: the same where both record them\n")) +
         differences_text(differences, "  ");
}

std::vector<Difference> test_case_differences(const Batch& baseline, const Batch& current) {
  std::vector<Difference> out;
  if (baseline.config_used && current.config_used) out = differences(baseline, current, true);
  // The runs themselves: the same ids and seeds in the same order.
  const std::string rb = runs_text(baseline), rc = runs_text(current);
  if (rb != rc) out.push_back({"runs (ids and seeds)", rb, rc});
  return out;
}

std::vector<Difference> setting_differences(const Batch& baseline, const Batch& current) {
  if (!baseline.config_used || !current.config_used) return {};
  return differences(baseline, current, false);
}

}  // namespace lavender::evaluation
