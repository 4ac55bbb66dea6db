#include "lavender/sim/sweep_report.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <optional>

#include "csv.h"
#include "lavender/common/text.h"
#include "lavender/io/plot.h"
#include "lavender/sim/report.h"

namespace lavender::sim {
namespace {

std::vector<std::string> swept_keys(const std::vector<VariantResult>& variants) {
  std::vector<std::string> keys;
  for (const auto& v : variants) {
    for (const auto& [k, value] : v.values) {
      if (std::find(keys.begin(), keys.end(), k) == keys.end()) keys.push_back(k);
    }
  }
  return keys;
}

std::optional<std::string> value_of(const VariantResult& v, const std::string& key) {
  for (const auto& [k, value] : v.values) {
    if (k == key) return value;
  }
  return std::nullopt;
}

std::optional<double> as_number(const std::string& s) {
  if (s.empty()) return std::nullopt;
  char* end = nullptr;
  const double x = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size() || !std::isfinite(x)) return std::nullopt;
  return x;
}

}  // namespace

std::string sweep_picture_name(const std::string& key) {
  std::string name = "sweep_" + key + ".png";
  for (char& c : name) {
    const bool keep = std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-';
    if (!keep) c = '_';
  }
  return name;
}

std::string sweep_csv(const std::vector<VariantResult>& variants) {
  // Appended cell by cell: GCC 12 warns falsely (-Wrestrict) on `"," + string`.
  std::string out = "variant";
  auto cell = [&out](const std::string& s) {
    out += ',';
    out += s;
  };
  const auto keys = swept_keys(variants);
  for (const auto& k : keys) cell(csv::quote(k));
  out += ",runs,successes,success_rate,rmse_mean_m,rmse_std_m\n";
  for (std::size_t i = 0; i < variants.size(); ++i) {
    out += std::to_string(i);
    for (const auto& k : keys) cell(csv::quote(value_of(variants[i], k).value_or("")));
    const BatchStats st = batch_stats(variants[i].runs);
    for (const auto& v : {std::to_string(st.runs), std::to_string(st.successes), csv::number(st.success_rate),
                          csv::number(st.rmse_mean_m), csv::number(st.rmse_std_m)}) {
      cell(v);
    }
    out += '\n';
  }
  return out;
}

std::vector<std::pair<std::string, cv::Mat>> sweep_plots(const std::vector<VariantResult>& variants) {
  const std::vector<std::string> keys = swept_keys(variants);
  auto numeric = [&](const std::string& key) {
    return std::all_of(variants.begin(), variants.end(),
                       [&](const VariantResult& v) { return as_number(value_of(v, key).value_or("")).has_value(); });
  };
  // Keys whose values are not numbers (controller.mode, a world file) group
  // the variants: each group is a series of its own, side by side.
  std::vector<std::string> group_keys;
  for (const auto& key : keys) {
    if (!numeric(key)) group_keys.push_back(key);
  }
  auto group_of = [&](const VariantResult& v) {
    std::string label;
    for (const auto& key : group_keys) {
      if (!label.empty()) label += ", ";
      label += value_of(v, key).value_or("-");
    }
    return label;
  };
  std::vector<std::string> groups;
  for (const auto& v : variants) {
    const std::string g = group_of(v);
    if (std::find(groups.begin(), groups.end(), g) == groups.end()) groups.push_back(g);
  }
  const cv::Scalar palette[] = {io::colour::kBlue, io::colour::kOrange, io::colour::kGreen, io::colour::kPurple,
                                io::colour::kRed, io::colour::kGold};
  const io::LegendPlace legend = groups.size() > 1 ? io::LegendPlace::kTopRight : io::LegendPlace::kNone;

  std::vector<std::pair<std::string, cv::Mat>> out;
  for (const auto& key : keys) {
    if (!numeric(key)) continue;
    io::Plot top(900, 380), bottom(900, 300);
    top.title("sweep over " + key + " (" + count_of(static_cast<long long>(variants.size()), "variant") + ")")
        .ylabel("RMSE [m], mean +/- std")
        .xlabel(key)
        .legend(legend);
    bottom.ylabel("success rate [%]").xlabel(key).y_range(-5, 105).legend(legend);
    for (std::size_t g = 0; g < groups.size(); ++g) {
      // Pool the runs of the group's variants at each value of this key.
      std::map<double, std::vector<RunResult>> by_value;
      for (const auto& v : variants) {
        if (group_of(v) != groups[g]) continue;
        auto& pool = by_value[*as_number(*value_of(v, key))];
        pool.insert(pool.end(), v.runs.begin(), v.runs.end());
      }
      std::vector<double> x, mean, std_m, rate;
      for (const auto& [value, runs] : by_value) {
        const BatchStats st = batch_stats(runs);
        x.push_back(value);
        mean.push_back(st.rmse_mean_m);  // NaN (no point) where no run has an RMSE
        std_m.push_back(st.rmse_std_m);
        rate.push_back(100 * st.success_rate);
      }
      const cv::Scalar colour = groups.size() > 1 ? palette[g % std::size(palette)] : io::colour::kBlue;
      top.line(x, mean, {groups.size() > 1 ? colour : io::colour::kGold, 1, false})
          .error_bars(x, mean, std_m, colour, groups[g]);
      bottom.line(x, rate, {groups.size() > 1 ? colour : io::colour::kGreen, 1, false})
          .scatter(x, rate, groups.size() > 1 ? colour : io::colour::kGreen, 4, groups[g]);
    }
    out.emplace_back(sweep_picture_name(key), io::stack_vertical({top.render(), bottom.render()}));
  }
  return out;
}

}  // namespace lavender::sim
