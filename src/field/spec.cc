#include "lavender/field/spec.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "lavender/field/plant_shapes.h"

namespace lavender::field {
namespace {

std::string metres(double x) {
  std::ostringstream out;
  out.precision(3);
  out << x << " m";
  return out.str();
}

}  // namespace

void RowsSpec::validate(const config::Checker& c) const {
  if (plant_spacing_m > length_m) c.fail("plant_spacing_m", "must be <= " + c.other("length_m", metres(length_m)), plant_spacing_m);
  if (jitter_m >= plant_spacing_m / 4) {
    c.fail("jitter_m", "must be < plant_spacing_m / 4 (" + metres(plant_spacing_m / 4) + ", " +
                           c.other("plant_spacing_m", metres(plant_spacing_m)) + ") so plants keep their order",
           jitter_m);
  }
  // The outermost row is an offset of row 0 by (count - 1) pitches; it must
  // not reach the centre of curvature, or the rows would fold over.
  const double span = (count - 1) * pitch_m + pitch_m;  // plus half a corridor each side
  if (curvature.kind == "arc") {
    if (curvature.radius_m < 2 * span) {
      c.fail("curvature.radius_m", "must be >= 2 x the field's width (" + metres(2 * span) + ")", curvature.radius_m);
    }
    if (length_m > curvature.radius_m * M_PI / 2) {
      c.fail("length_m", "must be <= a quarter circle of curvature.radius_m (" + metres(curvature.radius_m * M_PI / 2) + ")", length_m);
    }
  } else if (curvature.kind == "sine" && curvature.amplitude_m > 0) {
    const double k = 2 * M_PI / curvature.wavelength_m;
    const double rho_min = 1.0 / (curvature.amplitude_m * k * k);
    if (rho_min < 2 * span) {
      c.fail("curvature.amplitude_m",
             "bends tighter than 2 x the field's width (radius " + metres(rho_min) + " < " + metres(2 * span) +
                 "); lower it or lengthen curvature.wavelength_m",
             curvature.amplitude_m);
    }
  }
}

void PlantsSpec::validate(const config::Checker& c) const {
  if (catalogue.empty() && models.empty() && growth_stage != "young" && growth_stage != "mature" &&
      growth_stage != "blooming") {
    c.fail("growth_stage", "must be one of young, mature, blooming (the shipped catalogue's groups)", growth_stage);
  }
  if (growth_stage.empty()) c.fail("growth_stage", "must not be empty", growth_stage);
}

void WeedsSpec::validate(const config::Checker& c) const {
  if (min_height_m > max_height_m) c.fail("min_height_m", "must be <= " + c.other("max_height_m", metres(max_height_m)), min_height_m);
}

void TerrainSpec::validate(const config::Checker& c) const {
  for (const auto* key : {"soil_colour", "grass_colour"}) {
    const auto& rgb = std::string(key) == "soil_colour" ? soil_colour : grass_colour;
    for (double x : rgb) {
      if (!(x >= 0 && x <= 1)) c.fail(key, "must hold three numbers in [0, 1]", rgb);
    }
  }
}

double max_canopy_diameter_m(const PlantsSpec& plants) {
  if (!plants.catalogue.empty() || !plants.models.empty()) return 0;
  return stage_shape(parse_stage(plants.growth_stage)).canopy_diameter_m * plants.size_scale * (1 + 3 * plants.size_sd);
}

void WorldSpec::validate(const config::Checker& c) const {
  const double canopy = max_canopy_diameter_m(plants);
  // Plants of the same row may touch; neighbouring rows' canopies must leave
  // soil between them, or there is no corridor at all.
  if (canopy >= rows.pitch_m) {
    c.fail("rows.pitch_m",
           "must be wider than the widest " + plants.growth_stage + " canopy (" + metres(canopy) +
               " at " + c.other("plants.size_scale", config::describe(plants.size_scale)) + "), or the corridor closes",
           rows.pitch_m);
  }
  if (terrain.bed_width_m >= rows.pitch_m) {
    c.fail("terrain.bed_width_m", "must be < " + c.other("rows.pitch_m", metres(rows.pitch_m)), terrain.bed_width_m);
  }
  const double area = rows.length_m * rows.count * rows.pitch_m;
  if (weeds.density_per_m2 * area > 200000) {
    c.fail("weeds.density_per_m2", "gives more than 200000 weeds over " + metres(area) + "^2", weeds.density_per_m2);
  }
  if ((rows.length_m + 2 * rows.headland_m) * (rows.count + 1) * rows.pitch_m / (terrain.cell_m * terrain.cell_m) > 4e7) {
    c.fail("terrain.cell_m", "makes a heightfield of more than 40 million samples", terrain.cell_m);
  }
}

WorldSpec load_world(const std::filesystem::path& file, const std::vector<std::string>& overrides,
                     const std::vector<std::string>& origins) {
  config::Document doc = config::load_file(file, "world file");
  for (std::size_t i = 0; i < overrides.size(); ++i) {
    config::apply_override(doc, overrides[i], i < origins.size() ? origins[i] : "--set");
  }
  WorldSpec spec = config::read_document<WorldSpec>(doc);
  spec.source = file.string();
  return spec;
}

}  // namespace lavender::field
