#include "lavender/evaluation/pages.h"

#include <algorithm>
#include <string>
#include <vector>

#include "lavender/html/page.h"
#include "text.h"

namespace lavender::evaluation {
namespace {

using html::Mark;

// Settings (or test cases) that differ: key, one side, the other.
void differences_table(html::Section& s, const std::vector<Difference>& differences, const char* left,
                       const char* right) {
  html::Table t({"key", left, right});
  for (const Difference& d : differences) {
    t.row({d.key, d.one_side && d.baseline.empty() ? "(not recorded)" : d.baseline,
           d.one_side && d.current.empty() ? "(not recorded)" : d.current},
          Mark::kChanged);
  }
  t.legend(Mark::kChanged, "differs");
  s.table(t);
}

Mark regress_mark(const RegressRow& row) {
  if (row.regressed) return Mark::kBad;
  if (row.verdict == "new" || row.verdict.rfind("ok (", 0) == 0) return Mark::kChanged;
  return Mark::kNone;
}

// "[lo, hi]" of an interval.
std::string interval_text(const Interval& interval) {
  std::string s = "[";
  s += text::fixed(interval.lo);
  s += ", ";
  s += text::fixed(interval.hi);
  return s + "]";
}

// "success", else the run's reason (collision, error: ...).
// `cells` with a sweep's variant first; a plain batch has no such column.
std::vector<html::Cell> with_variant(bool sweep, const std::string& variant, std::vector<html::Cell> cells) {
  if (sweep) cells.insert(cells.begin(), html::Cell(variant));
  return cells;
}

std::vector<std::string> with_variant(bool sweep, std::vector<std::string> header) {
  if (sweep) header.insert(header.begin(), "variant");
  return header;
}

std::string outcome_of(const RunRow& run) { return run.success ? "success" : run.reason; }

}  // namespace

void write_regress_page(const RegressReport& report, const std::filesystem::path& baseline,
                        const std::filesystem::path& current, const std::filesystem::path& file) {
  html::Page page("lavender regress");
  int regressed = 0;
  for (const RegressRow& r : report.rows) regressed += r.regressed ? 1 : 0;
  page.lead()
      .facts({{"Baseline", baseline.string()},
              {"Current", current.string()},
              {"Result", report.regressed ? "REGRESSED: " + std::to_string(regressed) + " of " +
                                                std::to_string(report.rows.size()) + " checks"
                                          : "ok (" + std::to_string(report.rows.size()) + " checks)"}})
      .mark(report.regressed ? Mark::kBad : Mark::kGood);
  if (!report.test_case_differences.empty()) {
    html::Section& s = page.section("Test cases: different, compared anyway");
    s.mark(Mark::kBad);
    differences_table(s, report.test_case_differences, "baseline", "current");
  }
  if (!report.setting_differences.empty()) {
    differences_table(page.section("Settings that differ"), report.setting_differences, "baseline", "current");
  }
  const bool sweep = std::any_of(report.rows.begin(), report.rows.end(), [](const RegressRow& r) { return !r.variant.empty(); });
  html::Table checks(with_variant(sweep, {"check", "baseline", "current", "change", "verdict"}));
  checks.numeric(sweep ? std::vector<std::size_t>{2, 3, 4} : std::vector<std::size_t>{1, 2, 3});
  for (const RegressRow& r : report.rows) {
    checks.row(with_variant(sweep, r.variant,
                            {r.name, text::fixed(r.baseline), text::fixed(r.current), text::delta(r.baseline, r.current),
                             r.verdict}),
               regress_mark(r));
  }
  checks.legend(Mark::kBad, "regressed").legend(Mark::kChanged, "new, or changed within its tolerance");
  checks.caption("RMSE in metres, success rates as fractions; docs/evaluation.md#regress has the rules.");
  page.section("Checks").table(checks);
  page.footer("lavender regress");
  page.write(file);
}

void write_compare_page(const CompareReport& report, const std::filesystem::path& file) {
  html::Page page("lavender compare: " + report.plan);
  page.lead()
      .facts({{"Base", report.base.string()},
              {"Candidate", report.candidate.string()},
              {"Result", report.failed ? "FAIL: a threshold failed"
                                       : report.thresholds.empty() ? "no thresholds given" : "pass"}})
      .mark(report.failed ? Mark::kBad : Mark::kGood);
  if (!report.setting_differences.empty()) {
    differences_table(page.section("What differs (the change under test)"), report.setting_differences, "base",
                      "candidate");
  }

  html::Table groups({"group", "runs", "both succeeded", "lost", "gained", "both failed", "McNemar p",
                      "RMSE base [m]", "RMSE candidate [m]", "difference [m]", "interval [m]"});
  groups.numeric({1, 2, 3, 4, 5, 6, 7, 8, 9});
  // The whole first ("all runs", or a sweep's "all variants", which comes last), then each variant.
  std::vector<const PairedGroup*> order;
  if (!report.groups.empty()) order.push_back(&report.groups.back());
  for (std::size_t k = 0; k + 1 < report.groups.size(); ++k) order.push_back(&report.groups[k]);
  for (const PairedGroup* group : order) {
    const PairedGroup& g = *group;
    const auto& d = g.rmse_difference;
    // Worse: more runs lost than gained, or an interval wholly above 0; better: the reverse.
    const bool worse = g.lost > g.gained || (d && d->lo > 0);
    const bool better = g.gained > g.lost || (d && d->hi < 0);
    groups.row({g.name, std::to_string(g.runs), std::to_string(g.both_succeeded), std::to_string(g.lost),
                std::to_string(g.gained), std::to_string(g.both_failed), text::fixed(g.mcnemar_p, 4),
                text::fixed(g.base_rmse_mean_m), text::fixed(g.candidate_rmse_mean_m),
                d ? text::fixed(d->mean) : "-", d ? interval_text(*d) : "-"},
               worse && !better ? Mark::kBad : better && !worse ? Mark::kGood : Mark::kNone);
  }
  groups.legend(Mark::kBad, "worse: more runs lost than gained, or the RMSE interval above 0")
      .legend(Mark::kGood, "better: more runs gained than lost, or the RMSE interval below 0");
  groups.caption("difference: candidate − base over the runs with an RMSE on both sides; interval: percentile "
                 "bootstrap at " + text::fixed(report.options.confidence * 100, 0) + " %, " +
                 std::to_string(report.options.resamples) + " resamples, seeded.");
  html::Section& summary = page.section("Paired comparison");
  summary.table(groups);
  if (!report.thresholds.empty()) {
    html::Table t({"threshold", "rule", "measured", "verdict"});
    for (const Threshold& th : report.thresholds) {
      t.row({th.name, th.rule, th.message, th.passed ? "pass" : "FAIL"}, th.passed ? Mark::kGood : Mark::kBad);
    }
    t.legend(Mark::kGood, "passed").legend(Mark::kBad, "failed");
    summary.table(t);
  }
  if (!report.pairs.empty()) summary.image(compare_picture(report), "candidate against base RMSE per run");

  html::Table runs(with_variant(report.sweep, {"run", "base", "candidate", "RMSE base [m]", "RMSE candidate [m]",
                                               "change [m]", "plants damaged", "interventions"}));
  runs.numeric(report.sweep ? std::vector<std::size_t>{4, 5, 6} : std::vector<std::size_t>{3, 4, 5});
  const auto pair_of = [](const std::optional<int>& b, const std::optional<int>& c) {
    if (!b && !c) return std::string("-");
    return (b ? std::to_string(*b) : "-") + " → " + (c ? std::to_string(*c) : "-");
  };
  for (const RunPair& p : report.pairs) {
    const Mark mark = p.base.success && !p.candidate.success   ? Mark::kBad
                      : !p.base.success && p.candidate.success ? Mark::kGood
                                                               : Mark::kNone;
    runs.row(with_variant(report.sweep, p.variant,
                          {p.base.id.empty() ? p.base.name() : p.base.id, outcome_of(p.base), outcome_of(p.candidate),
                           text::fixed(p.base.rmse_m), text::fixed(p.candidate.rmse_m),
                           text::delta(p.base.rmse_m, p.candidate.rmse_m),
                           pair_of(p.base.plants_damaged, p.candidate.plants_damaged),
                           pair_of(p.base.interventions, p.candidate.interventions)}),
             mark);
  }
  runs.legend(Mark::kBad, "succeeded in the base, fails in the candidate")
      .legend(Mark::kGood, "failed in the base, succeeds in the candidate");
  page.section("Runs").table(runs);
  page.footer("lavender compare");
  page.write(file);
}

}  // namespace lavender::evaluation
