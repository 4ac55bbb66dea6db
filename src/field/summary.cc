#include "lavender/field/summary.h"

#include <algorithm>
#include <cmath>
#include <map>

namespace lavender::field {

FieldSummary summarize(const Field& field) {
  FieldSummary s;
  s.rows = static_cast<int>(field.rows.size());
  s.corridors = static_cast<int>(field.corridors.size());
  s.plants = static_cast<int>(field.plants.size());
  s.weeds = static_cast<int>(field.weeds.size());
  for (const auto& row : field.rows) s.row_length_m += row.line.length() / std::max(1, s.rows);

  // Spacing between neighbours along each row; a step of more than 1.5
  // spacings is a gap, counted as missing slots instead.
  std::map<int, std::vector<double>> along;
  for (const auto& p : field.plants) along[p.row].push_back(field.rows[p.row].line.project(p.position.head<2>()).s);
  std::vector<double> steps;
  for (auto& [row, s_values] : along) {
    std::sort(s_values.begin(), s_values.end());
    for (std::size_t i = 1; i < s_values.size(); ++i) steps.push_back(s_values[i] - s_values[i - 1]);
  }
  if (!steps.empty()) {
    std::vector<double> sorted = steps;
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
    const double median = sorted[sorted.size() / 2];
    double sum = 0, missing = 0;
    int n = 0;
    for (double d : steps) {
      if (d < 1.5 * median) {
        sum += d;
        ++n;
      } else {
        missing += std::round(d / median) - 1;
      }
    }
    s.mean_plant_spacing_m = n > 0 ? sum / n : 0;
    s.missing_plant_share = missing / (missing + s.plants);
  }
  for (const auto& p : field.plants) {
    s.mean_plant_height_m += p.height_m / s.plants;
    s.mean_canopy_diameter_m += 2 * p.canopy_radius_m / s.plants;
  }
  s.narrowest_free_width_m = field.corridors.empty() ? 0 : field.row_pitch_m;
  for (const auto& c : field.corridors) {
    s.mean_free_width_m += c.free_width_m / s.corridors;
    s.narrowest_free_width_m = std::min(s.narrowest_free_width_m, c.narrowest_free_width_m);
  }
  for (const auto& w : field.weeds) {
    s.blocking_weeds += w.blocking ? 1 : 0;
    s.max_weed_height_m = std::max(s.max_weed_height_m, w.height_m);
  }
  return s;
}

nlohmann::json to_json(const FieldSummary& s) {
  return {{"rows", s.rows},
          {"corridors", s.corridors},
          {"plants", s.plants},
          {"weeds", s.weeds},
          {"blocking_weeds", s.blocking_weeds},
          {"row_length_m", s.row_length_m},
          {"mean_plant_spacing_m", s.mean_plant_spacing_m},
          {"missing_plant_share", s.missing_plant_share},
          {"mean_plant_height_m", s.mean_plant_height_m},
          {"mean_canopy_diameter_m", s.mean_canopy_diameter_m},
          {"mean_free_width_m", s.mean_free_width_m},
          {"narrowest_free_width_m", s.narrowest_free_width_m},
          {"max_weed_height_m", s.max_weed_height_m}};
}

}  // namespace lavender::field
