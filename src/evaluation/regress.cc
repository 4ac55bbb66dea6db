#include "lavender/evaluation/regress.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "lavender/common/error.h"
#include "lavender/sim/report.h"
#include "text.h"

namespace lavender::evaluation {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// Tables round RMSE to decimals; this slack keeps "exactly at the tolerance"
// from failing on the last bit of a decimal-to-binary conversion.
constexpr double kSlack = 1e-9;

// Rows with the texts the table shows for them.
struct Rows {
  RegressReport& report;
  std::vector<std::vector<std::string>> shown;  // baseline, current, delta texts of each row
  void add(RegressRow row, std::string bt, std::string ct, std::string dt) {
    report.regressed = report.regressed || row.regressed;
    report.rows.push_back(std::move(row));
    shown.push_back({std::move(bt), std::move(ct), std::move(dt)});
  }
};

// "REGRESSED: a; b", or "ok" with no reasons.
void judge(RegressRow& row, const std::vector<std::string>& why) {
  if (why.empty()) return;
  row.regressed = true;
  row.verdict = "REGRESSED:";
  for (std::size_t i = 0; i < why.size(); ++i) row.verdict += (i ? "; " : " ") + why[i];
}

std::optional<double> magnitude(const std::optional<double>& v) {
  return v ? std::optional<double>(std::abs(*v)) : std::nullopt;
}

void compare_corridors(const RunRow& b, const RunRow& c, const std::string& variant, const RegressOptions& o, Rows& rows) {
  if (!b.corridors) return;
  for (const CorridorRow& bc : *b.corridors) {
    RegressRow row{variant, b.name() + " corridor " + std::to_string(bc.corridor) + " (leg " + std::to_string(bc.leg) + ")",
                   bc.rmse_m, std::nullopt, "ok", false};
    const CorridorRow* cc = nullptr;
    if (c.corridors) {
      for (const CorridorRow& x : *c.corridors) {
        if (x.leg == bc.leg && x.corridor == bc.corridor) cc = &x;
      }
    }
    if (!cc) {
      // Not driven now: a failure earlier in the route, or corridors not readable on this side.
      std::vector<std::string> why;
      if (bc.success) why.push_back(c.corridors ? "not driven now" : "no corridors in the current results");
      judge(row, why);
      rows.add(row, text::fixed(bc.rmse_m), "-", "");
      continue;
    }
    row.current = cc->rmse_m;
    std::vector<std::string> why;
    if (bc.success && !cc->success) why.push_back("no longer completed (" + cc->reason + ")");
    if (bc.rmse_m && !cc->rmse_m) why.push_back("no RMSE now");
    if (bc.rmse_m && cc->rmse_m && *cc->rmse_m > *bc.rmse_m + o.tol_rmse_m + kSlack) why.push_back("RMSE rose by more than the tolerance");
    const auto bl = magnitude(bc.entry_lateral_m), cl = magnitude(cc->entry_lateral_m);
    if (bl && cl && *cl > *bl + o.tol_entry_lateral_m + kSlack) {
      why.push_back("entry lateral error " + text::fixed(bl, 3) + " -> " + text::fixed(cl, 3) + " m");
    }
    const auto bh = magnitude(bc.entry_heading_deg), ch = magnitude(cc->entry_heading_deg);
    if (bh && ch && *ch > *bh + o.tol_entry_heading_deg + kSlack) {
      why.push_back("entry heading error " + text::fixed(bh, 1) + " -> " + text::fixed(ch, 1) + " deg");
    }
    judge(row, why);
    rows.add(row, text::fixed(bc.rmse_m), text::fixed(cc->rmse_m), text::delta(bc.rmse_m, cc->rmse_m));
  }
}

void compare_batches(const Batch& b, const Batch& c, const RegressOptions& o, Rows& rows) {
  const std::string variant = b.label();
  // Ids identify runs across edits of a scenario; test numbers only where a side lacks them.
  auto all_ids = [](const Batch& r) {
    return std::all_of(r.runs.begin(), r.runs.end(), [](const RunRow& x) { return !x.id.empty(); });
  };
  const bool by_id = all_ids(b) && all_ids(c);
  auto same = [by_id](const RunRow& x, const RunRow& y) { return by_id ? x.id == y.id : x.test == y.test; };
  // --tol-success is what a run that now fails may cost: within it, the run
  // is listed as failing, not as a regression (the success-rate row judges).
  const bool rate_within_tolerance = c.success_rate >= b.success_rate - o.tol_success - kSlack;

  for (const RunRow& br : b.runs) {
    const auto it = std::find_if(c.runs.begin(), c.runs.end(), [&](const RunRow& x) { return same(br, x); });
    RegressRow row{variant, br.name(), br.rmse_m, std::nullopt, "ok", false};
    if (it == c.runs.end()) {
      row.verdict = "REGRESSED: missing from the current results", row.regressed = true;
      rows.add(row, text::fixed(br.rmse_m), "-", "");
      continue;
    }
    row.current = it->rmse_m;
    std::vector<std::string> why;
    const bool now_fails = br.success && !it->success;
    const std::string fails = "now fails (" + (it->reason.empty() ? "failed" : it->reason) + ")";
    if (now_fails && !rate_within_tolerance) why.push_back(fails);
    if (br.rmse_m && !it->rmse_m) why.push_back("no RMSE now");
    if (br.rmse_m && it->rmse_m && *it->rmse_m > *br.rmse_m + o.tol_rmse_m + kSlack) why.push_back("RMSE rose by more than the tolerance");
    if (br.plants_damaged && it->plants_damaged && *it->plants_damaged > *br.plants_damaged + o.tol_damage) {
      why.push_back("plants damaged " + std::to_string(*br.plants_damaged) + " -> " + std::to_string(*it->plants_damaged));
    }
    judge(row, why);
    if (!row.regressed && now_fails) row.verdict = "ok (" + fails + ", within --tol-success)";
    if (!row.regressed && br.interventions && it->interventions && *br.interventions != *it->interventions) {
      row.verdict += " (interventions " + std::to_string(*br.interventions) + " -> " + std::to_string(*it->interventions) + ")";
    }
    rows.add(row, text::fixed(br.rmse_m), text::fixed(it->rmse_m), text::delta(br.rmse_m, it->rmse_m));
    compare_corridors(br, *it, variant, o, rows);
  }
  for (const RunRow& cr : c.runs) {
    if (std::none_of(b.runs.begin(), b.runs.end(), [&](const RunRow& x) { return same(x, cr); })) {
      rows.add({variant, cr.name(), std::nullopt, cr.rmse_m, "new", false}, "-", text::fixed(cr.rmse_m), "");
    }
  }

  RegressRow mean{variant, "overall RMSE", b.rmse_mean_m, c.rmse_mean_m, "ok", false};
  if (b.rmse_mean_m && !c.rmse_mean_m) mean.verdict = "REGRESSED: no RMSE now", mean.regressed = true;
  if (b.rmse_mean_m && c.rmse_mean_m && *c.rmse_mean_m > *b.rmse_mean_m + o.tol_rmse_m + kSlack) {
    mean.verdict = "REGRESSED: RMSE mean rose by more than the tolerance", mean.regressed = true;
  }
  rows.add(mean, text::fixed(b.rmse_mean_m), text::fixed(c.rmse_mean_m), text::delta(b.rmse_mean_m, c.rmse_mean_m));

  RegressRow rate{variant, "success rate", b.success_rate, c.success_rate, "ok", false};
  if (c.success_rate < b.success_rate - o.tol_success - kSlack) {
    rate.verdict = "REGRESSED: success rate dropped by more than the tolerance", rate.regressed = true;
  }
  rows.add(rate, sim::success_rate_text(b.successes, b.count), sim::success_rate_text(c.successes, c.count),
           text::delta(b.success_rate, c.success_rate, 1, 100, " %"));
}

json differences_json(const std::vector<Difference>& d) {
  json out = json::array();
  for (const Difference& x : d) out.push_back({{"key", x.key}, {"baseline", x.baseline}, {"current", x.current}, {"one_side", x.one_side}});
  return out;
}

json optional_json(const std::optional<double>& v) { return v ? json(*v) : json(); }

}  // namespace

RegressReport regress(const fs::path& baseline, const fs::path& current, const RegressOptions& options) {
  const Results b = load_results(baseline), c = load_results(current);
  if (b.sweep != c.sweep) {
    throw InputError((b.sweep ? current : baseline).string() + ": not a sweep, while " + (b.sweep ? baseline : current).string() +
                     " is one (rule: a sweep is compared with a sweep, variant by variant)");
  }
  RegressReport report;
  Rows rows{report, {}};
  std::vector<std::pair<const Batch*, const Batch*>> pairs;
  for (const Batch& bv : b.variants) {
    const auto it = std::find_if(c.variants.begin(), c.variants.end(), [&](const Batch& x) { return x.variant == bv.variant; });
    if (it == c.variants.end()) {
      rows.add({bv.label(), "variant", std::nullopt, std::nullopt, "REGRESSED: missing from the current results", true}, "-", "-", "");
      continue;
    }
    pairs.emplace_back(&bv, &*it);
  }
  // Every pair's test cases first: a refusal comes before any row.
  for (const auto& [bv, cv] : pairs) {
    auto diff = test_case_differences(*bv, *cv);
    if (!diff.empty() && !options.allow_different_cases) {
      std::string list;
      for (const Difference& d : diff) list += "\n  " + d.key + ": " + d.baseline + " vs " + d.current;
      throw InputError(cv->file.string() + ": not the same test cases as " + bv->file.string() + ":" + list +
                       "\n(rule: regress compares results of the same scenario name, world, corridors, runs, start and run ids "
                       "and seeds; --allow-different-cases compares them anyway)");
    }
    for (Difference& d : diff) {
      if (!bv->variant.empty()) d.key = bv->variant + ": " + d.key;
      report.test_case_differences.push_back(std::move(d));
    }
    for (Difference& d : setting_differences(*bv, *cv)) {
      const bool seen = std::any_of(report.setting_differences.begin(), report.setting_differences.end(),
                                    [&](const Difference& x) { return x.key == d.key && x.baseline == d.baseline && x.current == d.current; });
      if (!seen) report.setting_differences.push_back(std::move(d));
    }
  }
  for (const auto& [bv, cv] : pairs) compare_batches(*bv, *cv, options, rows);
  for (const Batch& cv : c.variants) {
    if (std::none_of(b.variants.begin(), b.variants.end(), [&](const Batch& x) { return x.variant == cv.variant; })) {
      rows.add({cv.label(), "variant", std::nullopt, std::nullopt, "new", false}, "-", "-", "");
    }
  }

  std::ostringstream out;
  char tols[320];
  std::snprintf(tols, sizeof tols,
                "tolerances: RMSE may rise by %.4f m; success rate may drop by %.1f %%; plants damaged per run may rise by %d;\n"
                "            corridor entry errors may rise by %.3f m lateral, %.1f deg heading\n",
                options.tol_rmse_m, 100 * options.tol_success, options.tol_damage, options.tol_entry_lateral_m,
                options.tol_entry_heading_deg);
  out << "baseline: " << b.path.string() << "\ncurrent:  " << c.path.string() << "\n" << tols;
  if (report.test_case_differences.empty()) {
    out << "test cases: the same\n";
  } else {
    out << "test cases: DIFFERENT, compared anyway (--allow-different-cases):\n"
        << differences_text(report.test_case_differences, "  ");
  }
  out << settings_text(report.setting_differences, "what is compared");
  out << "\n";
  std::vector<std::vector<std::string>> table = {{"row", "baseline", "current", "delta", "verdict"}};
  int bad_rows = 0;
  std::string variant = "\x01";
  for (std::size_t i = 0; i < report.rows.size(); ++i) {
    const RegressRow& row = report.rows[i];
    if (b.sweep && row.variant != variant) {
      variant = row.variant;
      table.push_back({"[" + variant + "]"});
    }
    bad_rows += row.regressed ? 1 : 0;
    table.push_back({row.name, rows.shown[i][0], rows.shown[i][1], rows.shown[i][2], row.verdict});
  }
  out << text::columns(table, {false, true, true, true, false});
  const std::string result = report.regressed ? "REGRESSED (" + std::to_string(bad_rows) + " of " +
                                                    std::to_string(report.rows.size()) + " rows)"
                                              : "ok (" + std::to_string(report.rows.size()) + " rows)";
  out << "\nresult: " << result << "\n";
  report.text = out.str();

  json j_rows = json::array();
  for (const RegressRow& row : report.rows) {
    j_rows.push_back({{"variant", row.variant}, {"name", row.name}, {"baseline", optional_json(row.baseline)},
                      {"current", optional_json(row.current)}, {"verdict", row.verdict}, {"regressed", row.regressed}});
  }
  report.json = {{"baseline", b.path.string()},
                 {"current", c.path.string()},
                 {"tolerances",
                  {{"rmse_m", options.tol_rmse_m},
                   {"success", options.tol_success},
                   {"plants_damaged", options.tol_damage},
                   {"entry_lateral_m", options.tol_entry_lateral_m},
                   {"entry_heading_deg", options.tol_entry_heading_deg}}},
                 {"allow_different_cases", options.allow_different_cases},
                 {"test_case_differences", differences_json(report.test_case_differences)},
                 {"setting_differences", differences_json(report.setting_differences)},
                 {"rows", j_rows},
                 {"regressed", report.regressed},
                 {"result", result}};
  return report;
}

std::vector<JunitSuite> regress_junit(const RegressReport& report) {
  std::vector<JunitSuite> suites;
  for (const RegressRow& row : report.rows) {
    if (suites.empty() || suites.back().name != "regress" + (row.variant.empty() ? "" : " " + row.variant)) {
      suites.push_back({"regress" + (row.variant.empty() ? "" : " " + row.variant), {}});
    }
    JunitCase c;
    c.name = row.name;
    c.classname = "lavender.regress" + (row.variant.empty() ? "" : "." + row.variant.substr(0, row.variant.find(' ')));
    if (row.regressed) c.status = JunitCase::Status::kFailure, c.type = "regression", c.message = row.verdict;
    c.system_out = "baseline " + text::fixed(row.baseline) + ", current " + text::fixed(row.current) + ": " + row.verdict;
    suites.back().cases.push_back(std::move(c));
  }
  return suites;
}

}  // namespace lavender::evaluation
