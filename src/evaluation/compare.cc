#include "lavender/evaluation/compare.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "lavender/common/error.h"
#include "lavender/common/rng.h"
#include "lavender/common/text.h"
#include "lavender/io/plot.h"
#include "lavender/sim/report.h"
#include "text.h"

namespace lavender::evaluation {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr double kSlack = 1e-9;  // a threshold met exactly is met, whatever the last bit

std::string format(const char* fmt, double v) {
  char s[64];
  std::snprintf(s, sizeof s, fmt, v);
  return s;
}

// The pairs' mean difference of one optional per-run figure.
template <class Get>
std::optional<PairedMean> paired_mean(const std::vector<const RunPair*>& pairs, Get get) {
  PairedMean m;
  for (const RunPair* p : pairs) {
    const auto b = get(p->base), c = get(p->candidate);
    if (!b || !c) continue;
    ++m.pairs;
    m.base_mean += *b, m.candidate_mean += *c;
  }
  if (m.pairs == 0) return std::nullopt;
  m.base_mean /= m.pairs, m.candidate_mean /= m.pairs;
  m.difference_mean = m.candidate_mean - m.base_mean;
  return m;
}

PairedGroup group_of(const std::string& name, const std::vector<const RunPair*>& pairs, const CompareOptions& o) {
  PairedGroup g;
  g.name = name;
  g.runs = static_cast<int>(pairs.size());
  std::vector<double> diffs;
  for (const RunPair* p : pairs) {
    const bool b = p->base.success, c = p->candidate.success;
    g.both_succeeded += b && c, g.lost += b && !c, g.gained += !b && c, g.both_failed += !b && !c;
    if (p->base.rmse_m && p->candidate.rmse_m) {
      diffs.push_back(*p->candidate.rmse_m - *p->base.rmse_m);
      g.base_rmse_mean_m += *p->base.rmse_m, g.candidate_rmse_mean_m += *p->candidate.rmse_m;
    }
  }
  g.mcnemar_p = mcnemar_exact_p(g.lost, g.gained);
  g.rmse_pairs = static_cast<int>(diffs.size());
  g.bootstrap_seed = Rng(kBootstrapSeed).stream(name).next_u64();
  if (!diffs.empty()) {
    g.base_rmse_mean_m /= g.rmse_pairs, g.candidate_rmse_mean_m /= g.rmse_pairs;
    g.rmse_difference = bootstrap_mean_interval(diffs, o.confidence, o.resamples, g.bootstrap_seed);
  }
  const auto as_double = [](const std::optional<int>& v) { return v ? std::optional<double>(*v) : std::nullopt; };
  g.plants_damaged = paired_mean(pairs, [&](const RunRow& r) { return as_double(r.plants_damaged); });
  g.interventions = paired_mean(pairs, [&](const RunRow& r) { return as_double(r.interventions); });
  return g;
}

[[noreturn]] void refuse(const fs::path& file, const std::string& what) {
  throw InputError(file.string() + ": " + what +
                   " (rule: compare takes two results of the same plan: the same scenario name, world, corridors, "
                   "runs, start, variants and run ids and seeds)");
}

void check_same_plan(const Results& b, const Results& c) {
  for (const Results* r : {&b, &c}) {
    for (const Batch& v : r->variants) {
      if (!v.config_used) refuse(v.file, "has no configuration (config_used): compare needs each side's summary.json");
    }
  }
  if (b.sweep != c.sweep) refuse(b.sweep ? c.path : b.path, b.sweep ? "is not a sweep, the base is" : "is not a sweep, the candidate is");
  if (b.variants.size() != c.variants.size()) {
    refuse(c.path, std::to_string(c.variants.size()) + " variants, the base " + std::to_string(b.variants.size()));
  }
  for (std::size_t i = 0; i < b.variants.size(); ++i) {
    const Batch &bv = b.variants[i], &cv = c.variants[i];
    if (bv.variant != cv.variant) refuse(cv.file, "variant " + cv.variant + " where the base has " + bv.variant);
    const auto diff = test_case_differences(bv, cv);
    if (!diff.empty()) {
      std::string list;
      for (const Difference& d : diff) list += "\n  " + d.key + ": " + d.baseline + " vs " + d.current;
      refuse(cv.file, "not the same test cases as " + bv.file.string() + ":" + list + "\n");
    }
  }
}

std::string mean_text(const std::optional<PairedMean>& m, const char* what) {
  if (!m) return "";
  char s[200];
  std::snprintf(s, sizeof s, " counted on both sides): %.2f -> %.2f, paired difference %+.2f\n", m->base_mean,
                m->candidate_mean, m->difference_mean);
  return "  " + std::string(what) + " per run (" + count_of(m->pairs, "run") + s;
}

std::string group_text(const PairedGroup& g, const CompareOptions& o) {
  std::ostringstream out;
  const int base_ok = g.both_succeeded + g.lost, cand_ok = g.both_succeeded + g.gained;
  out << g.name << " (" << count_of(g.runs, "run") << "):\n";
  out << "  success: " << sim::success_rate_text(base_ok, g.runs) << " -> " << sim::success_rate_text(cand_ok, g.runs)
      << "; lost " << g.lost << ", gained " << g.gained << " (both succeeded " << g.both_succeeded << ", both failed "
      << g.both_failed << "); exact McNemar p = " << format("%.4f", g.mcnemar_p) << "\n";
  if (g.rmse_difference) {
    const Interval& d = *g.rmse_difference;
    out << "  RMSE (" << count_of(g.rmse_pairs, "run") << " with an RMSE on both sides): " << format("%.4f", g.base_rmse_mean_m)
        << " -> " << format("%.4f", g.candidate_rmse_mean_m) << " m; candidate - base: mean " << format("%+.4f", d.mean)
        << " m, " << format("%.0f", 100 * o.confidence) << " % CI [" << format("%+.4f", d.lo) << ", "
        << format("%+.4f", d.hi) << "] m (percentile bootstrap, " << o.resamples << " resamples)\n";
  } else {
    out << "  RMSE: no run has an RMSE on both sides\n";
  }
  out << mean_text(g.plants_damaged, "plants damaged") << mean_text(g.interventions, "interventions");
  return out.str();
}

std::string outcome_text(const RunRow& r) { return r.reason.empty() ? (r.success ? "success" : "failed") : r.reason; }

std::string optional_int(const std::optional<int>& v) { return v ? std::to_string(*v) : "-"; }

json optional_json(const std::optional<double>& v) { return v ? json(*v) : json(); }
json optional_json(const std::optional<int>& v) { return v ? json(*v) : json(); }

json mean_json(const std::optional<PairedMean>& m) {
  if (!m) return json();
  return {{"pairs", m->pairs}, {"base_mean", m->base_mean}, {"candidate_mean", m->candidate_mean},
          {"difference_mean", m->difference_mean}};
}

}  // namespace

CompareReport compare(const fs::path& base, const fs::path& candidate, const CompareOptions& options) {
  if (!(options.confidence > 0 && options.confidence < 1)) {
    throw InputError("--confidence: must be between 0 and 1 (exclusive), got " + std::to_string(options.confidence));
  }
  if (options.resamples < 1) throw InputError("--resamples: must be >= 1, got " + std::to_string(options.resamples));
  const Results b = load_results(base), c = load_results(candidate);
  check_same_plan(b, c);
  CompareReport report;
  report.base = base, report.candidate = candidate, report.options = options, report.sweep = b.sweep;
  report.plan = b.variants.front().name;
  for (std::size_t i = 0; i < b.variants.size(); ++i) {
    const Batch &bv = b.variants[i], &cv = c.variants[i];
    for (Difference& d : setting_differences(bv, cv)) {
      const bool seen = std::any_of(report.setting_differences.begin(), report.setting_differences.end(),
                                    [&](const Difference& x) { return x.key == d.key && x.baseline == d.baseline && x.current == d.current; });
      if (!seen) report.setting_differences.push_back(std::move(d));
    }
    for (std::size_t k = 0; k < bv.runs.size(); ++k) report.pairs.push_back({bv.label(), bv.runs[k], cv.runs[k]});
  }
  std::vector<const RunPair*> all;
  for (const RunPair& p : report.pairs) all.push_back(&p);
  if (b.sweep) {
    for (const Batch& v : b.variants) {
      std::vector<const RunPair*> mine;
      for (const RunPair* p : all) {
        if (p->variant == v.label()) mine.push_back(p);
      }
      report.groups.push_back(group_of(v.label(), mine, options));
    }
  }
  report.groups.push_back(group_of(b.sweep ? "all variants" : "all runs", all, options));
  const PairedGroup& pooled = report.groups.back();

  if (options.max_success_drop) {
    Threshold t{"success drop", "", std::nullopt, *options.max_success_drop, false, ""};
    t.rule = "success rate may drop by at most " + format("%.1f", 100 * t.limit) + " % of the runs";
    const double drop = pooled.runs > 0 ? static_cast<double>(pooled.lost - pooled.gained) / pooled.runs : 0;
    t.value = drop;
    t.passed = drop <= t.limit + kSlack;
    t.message = (drop >= 0 ? "dropped by " + format("%.1f", 100 * drop) : "rose by " + format("%.1f", -100 * drop)) + " % (" + std::to_string(pooled.lost) + " lost, " +
                std::to_string(pooled.gained) + " gained; McNemar p = " + format("%.4f", pooled.mcnemar_p) + ")";
    report.thresholds.push_back(t);
  }
  if (options.max_rmse_rise_m) {
    Threshold t{"RMSE rise", "", std::nullopt, *options.max_rmse_rise_m, false, ""};
    t.rule = "mean RMSE may rise by at most " + format("%.4f", t.limit) + " m (the upper bound of the " +
             format("%.0f", 100 * options.confidence) + " % CI of the paired difference)";
    if (pooled.rmse_difference) {
      t.value = pooled.rmse_difference->hi;
      t.passed = *t.value <= t.limit + kSlack;
      t.message = "upper bound " + format("%+.4f", *t.value) + " m (mean " + format("%+.4f", pooled.rmse_difference->mean) + " m)";
    } else {
      t.message = "cannot be judged: no run has an RMSE on both sides";
    }
    report.thresholds.push_back(t);
  }
  report.failed = std::any_of(report.thresholds.begin(), report.thresholds.end(), [](const Threshold& t) { return !t.passed; });

  // The text.
  std::ostringstream out;
  out << "base:      " << base.string() << "\ncandidate: " << candidate.string() << "\n";
  out << "plan: " << (report.plan.empty() ? "(unnamed)" : report.plan) << ", " << report.pairs.size() << " paired runs"
      << (b.sweep ? " in " + std::to_string(b.variants.size()) + " variants" : "") << ", the same test cases\n";
  out << settings_text(report.setting_differences, "base -> candidate");
  out << "\n";
  std::vector<std::vector<std::string>> table = {
      {"run", "base RMSE", "cand RMSE", "delta", "base", "candidate", "damaged", "interventions"}};
  std::string variant = "\x01";
  for (const RunPair& p : report.pairs) {
    if (b.sweep && p.variant != variant) table.push_back({"[" + (variant = p.variant) + "]"});
    const bool changed = p.base.success != p.candidate.success;
    table.push_back({p.base.name(), text::fixed(p.base.rmse_m), text::fixed(p.candidate.rmse_m),
                     text::delta(p.base.rmse_m, p.candidate.rmse_m), outcome_text(p.base),
                     outcome_text(p.candidate) + (changed ? (p.base.success ? " (LOST)" : " (GAINED)") : ""),
                     optional_int(p.base.plants_damaged) + " -> " + optional_int(p.candidate.plants_damaged),
                     optional_int(p.base.interventions) + " -> " + optional_int(p.candidate.interventions)});
  }
  out << text::columns(table, {false, true, true, true, false, false, false, false}) << "\n";
  if (report.groups.size() > 1) {
    // A sweep: a line per variant, then the pooled group in full.
    std::vector<std::vector<std::string>> rows = {{"variant", "runs", "lost", "gained", "McNemar p", "RMSE diff", "CI lo", "CI hi"}};
    for (std::size_t i = 0; i + 1 < report.groups.size(); ++i) {
      const PairedGroup& g = report.groups[i];
      const auto& d = g.rmse_difference;
      rows.push_back({g.name, std::to_string(g.runs), std::to_string(g.lost), std::to_string(g.gained),
                      format("%.4f", g.mcnemar_p), d ? format("%+.4f", d->mean) : "-", d ? format("%+.4f", d->lo) : "-",
                      d ? format("%+.4f", d->hi) : "-"});
    }
    out << text::columns(rows, {false, true, true, true, true, true, true, true}) << "\n";
  }
  out << group_text(report.groups.back(), options);
  out << "\n";
  if (report.thresholds.empty()) {
    out << "thresholds: none given\n\nresult: pass (no thresholds)\n";
  } else {
    out << "thresholds (over " << pooled.name << "):\n";
    int failed = 0;
    for (const Threshold& t : report.thresholds) {
      failed += !t.passed;
      out << "  " << t.rule << ": " << t.message << " -> " << (t.passed ? "pass" : "FAIL") << "\n";
    }
    out << "\nresult: "
        << (report.failed ? "FAIL (" + std::to_string(failed) + " of " + std::to_string(report.thresholds.size()) + " thresholds)"
                          : "pass (" + std::to_string(report.thresholds.size()) + " thresholds)")
        << "\n";
  }
  report.text = out.str();

  // The data.
  json j_pairs = json::array(), j_groups = json::array(), j_thresholds = json::array(), j_settings = json::array();
  for (const RunPair& p : report.pairs) {
    auto side = [](const RunRow& r) {
      return json{{"success", r.success}, {"reason", r.reason}, {"rmse_m", optional_json(r.rmse_m)},
                  {"plants_damaged", optional_json(r.plants_damaged)}, {"interventions", optional_json(r.interventions)}};
    };
    j_pairs.push_back({{"variant", p.variant}, {"test", p.base.test}, {"id", p.base.id},
                       {"seed", p.base.seed ? json(*p.base.seed) : json()}, {"base", side(p.base)},
                       {"candidate", side(p.candidate)},
                       {"rmse_difference_m", p.base.rmse_m && p.candidate.rmse_m ? json(*p.candidate.rmse_m - *p.base.rmse_m) : json()}});
  }
  for (const PairedGroup& g : report.groups) {
    json rmse;
    if (g.rmse_difference) {
      rmse = {{"pairs", g.rmse_pairs}, {"base_mean_m", g.base_rmse_mean_m}, {"candidate_mean_m", g.candidate_rmse_mean_m},
              {"difference_mean_m", g.rmse_difference->mean}, {"ci_lo_m", g.rmse_difference->lo},
              {"ci_hi_m", g.rmse_difference->hi}, {"bootstrap_seed", g.bootstrap_seed}};
    }
    j_groups.push_back({{"name", g.name}, {"runs", g.runs}, {"both_succeeded", g.both_succeeded}, {"lost", g.lost},
                        {"gained", g.gained}, {"both_failed", g.both_failed}, {"mcnemar_p", g.mcnemar_p},
                        {"rmse", rmse}, {"plants_damaged", mean_json(g.plants_damaged)},
                        {"interventions", mean_json(g.interventions)}});
  }
  for (const Threshold& t : report.thresholds) {
    j_thresholds.push_back({{"name", t.name}, {"rule", t.rule}, {"value", optional_json(t.value)}, {"limit", t.limit},
                            {"passed", t.passed}, {"message", t.message}});
  }
  for (const Difference& d : report.setting_differences) {
    j_settings.push_back({{"key", d.key}, {"base", d.baseline}, {"candidate", d.current}, {"one_side", d.one_side}});
  }
  report.json = {{"base", base.string()},
                 {"candidate", candidate.string()},
                 {"plan", report.plan},
                 {"sweep", report.sweep},
                 {"confidence", options.confidence},
                 {"resamples", options.resamples},
                 {"bootstrap_seed", kBootstrapSeed},
                 {"setting_differences", j_settings},
                 {"runs", j_pairs},
                 {"groups", j_groups},
                 {"thresholds", j_thresholds},
                 {"result", report.failed ? "fail" : "pass"}};
  return report;
}

cv::Mat compare_picture(const CompareReport& report) {
  struct Class {
    const char* label;
    cv::Scalar colour;
    int radius;
    std::vector<double> x, y;
  };
  Class classes[] = {{"both succeeded", io::colour::kBlue, 3, {}, {}},
                     {"both failed", io::colour::kGrey, 3, {}, {}},
                     {"success lost", io::colour::kRed, 6, {}, {}},
                     {"success gained", io::colour::kGreen, 6, {}, {}}};
  double lo = INFINITY, hi = -INFINITY;
  int drawn = 0;
  for (const RunPair& p : report.pairs) {
    if (!p.base.rmse_m || !p.candidate.rmse_m) continue;
    const bool b = p.base.success, c = p.candidate.success;
    Class& k = classes[b && c ? 0 : !b && !c ? 1 : b ? 2 : 3];
    k.x.push_back(*p.base.rmse_m), k.y.push_back(*p.candidate.rmse_m);
    lo = std::min({lo, *p.base.rmse_m, *p.candidate.rmse_m}), hi = std::max({hi, *p.base.rmse_m, *p.candidate.rmse_m});
    ++drawn;
  }
  if (drawn == 0) lo = 0, hi = 0.1;
  const double pad = std::max(0.04 * (hi - lo), 0.002);
  lo = std::max(0.0, lo - pad), hi += pad;
  io::Plot plot(640, 600);
  plot.title("RMSE per run, candidate vs base (" + std::to_string(drawn) + " of " + count_of(static_cast<long long>(report.pairs.size()), "run") + ")")
      .xlabel("base RMSE [m]")
      .ylabel("candidate RMSE [m]")
      .x_range(lo, hi)
      .y_range(lo, hi)
      .legend(io::LegendPlace::kTopLeft);
  plot.line({lo, hi}, {lo, hi}, {io::colour::kGrey, 1, true}, "candidate = base");
  for (Class& k : classes) {
    if (!k.x.empty()) plot.scatter(std::move(k.x), std::move(k.y), k.colour, k.radius, k.label);
  }
  return plot.render();
}

std::vector<JunitSuite> compare_junit(const CompareReport& report) {
  JunitSuite suite{"compare " + (report.plan.empty() ? report.candidate.filename().string() : report.plan), {}};
  for (const Threshold& t : report.thresholds) {
    JunitCase c;
    c.name = t.rule;
    c.classname = "lavender.compare." + (report.plan.empty() ? std::string("results") : report.plan);
    if (!t.passed) c.status = JunitCase::Status::kFailure, c.type = "threshold", c.message = t.message;
    c.system_out = t.message;
    suite.cases.push_back(std::move(c));
  }
  return {suite};
}

}  // namespace lavender::evaluation
