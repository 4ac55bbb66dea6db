// Figures a person checks a generated field by: counts, measured spacing and
// pitch, and the free corridor widths. Printed by `lavender field` and
// written into field.json.
#pragma once

#include <nlohmann/json.hpp>

#include "lavender/field/field.h"

namespace lavender::field {

struct FieldSummary {
  int rows = 0;
  int corridors = 0;
  int plants = 0;
  int weeds = 0;
  int blocking_weeds = 0;
  double row_length_m = 0;             // mean length of the row lines
  double mean_plant_spacing_m = 0;     // between neighbours in a row, gaps excluded
  double missing_plant_share = 0;      // slots left empty by gaps
  double mean_plant_height_m = 0;
  double mean_canopy_diameter_m = 0;
  double mean_free_width_m = 0;        // over corridors
  double narrowest_free_width_m = 0;   // over corridors
  double max_weed_height_m = 0;
};

FieldSummary summarize(const Field& field);
nlohmann::json to_json(const FieldSummary& summary);

}  // namespace lavender::field
