// A world spec: the YAML file under worlds/ that the field generator turns
// into a Field. Every key is documented in worlds/README.md; the defaults here
// are a straight, mature, weed-free field.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "lavender/config/visit.h"

namespace lavender::field {

struct CurvatureSpec {
  std::string kind = "none";     // none | arc | sine
  std::string direction = "left";// left (+y) | right (-y)
  double radius_m = 40;          // arc: radius of row 0's line
  double amplitude_m = 0.5;      // sine: row 0 drifts as y = A (1 - cos(2 pi x / wavelength))
  double wavelength_m = 30;      // sine

  template <class V>
  void visit(V& v) {
    v("kind", kind, config::one_of({"none", "arc", "sine"}));
    v("direction", direction, config::one_of({"left", "right"}));
    v("radius_m", radius_m, config::positive());
    v("amplitude_m", amplitude_m, config::non_negative());
    v("wavelength_m", wavelength_m, config::positive());
  }
};

struct RowsSpec {
  int count = 4;                   // plant rows; a corridor lies between each pair
  double length_m = 9;             // along row 0's line, from row start to row end
  double pitch_m = 1.5;            // row centre to row centre
  double plant_spacing_m = 0.4;    // plant centre to plant centre along the row
  double jitter_m = 0.03;          // sd of each plant's offset from its slot, along and across
  double gap_probability = 0.02;   // chance that a gap (missing plants) starts at a slot
  int gap_length_plants = 2;       // plants missing in a gap
  double headland_m = 4;           // bare ground beyond both row ends
  CurvatureSpec curvature;

  template <class V>
  void visit(V& v) {
    v("count", count, config::int_in_range(2, 200));
    v("length_m", length_m, config::positive());
    v("pitch_m", pitch_m, config::positive());
    v("plant_spacing_m", plant_spacing_m, config::positive());
    v("jitter_m", jitter_m, config::non_negative());
    v("gap_probability", gap_probability, config::in_range(0, 0.5));
    v("gap_length_plants", gap_length_plants, config::int_in_range(1, 100));
    v("headland_m", headland_m, config::non_negative());
    v("curvature", curvature);
  }
  void validate(const config::Checker& c) const;
};

struct PlantsSpec {
  std::string catalogue;                // the crop's catalogue file (catalogue.h); "": the shipped lavender
  std::string growth_stage = "mature";  // the catalogue's group to plant: young | mature | blooming in the shipped one
  std::vector<std::string> models;      // names of the catalogue's crop models to plant instead of a group's
  double size_scale = 1.0;              // multiplies the models' sizes (height, canopy, core)
  double size_sd = 0.08;                // relative sd of each plant's scale (clamped at 3 sd)
  double tint_sd = 0.06;                // sd of each plant's colour multiplier (flower colour variation)

  template <class V>
  void visit(V& v) {
    v("catalogue", catalogue);
    v("growth_stage", growth_stage);
    v("models", models);
    v("size_scale", size_scale, config::in_range(0.5, 1.5));
    v("size_sd", size_sd, config::in_range(0, 0.3));
    v("tint_sd", tint_sd, config::in_range(0, 0.3));
  }
  // The shipped catalogue's groups are known without reading it.
  void validate(const config::Checker& c) const;
};

struct WeedsSpec {
  std::string catalogue;          // the weeds' catalogue file (catalogue.h); "": the shipped grass and broadleaf
  std::vector<std::string> models;// names of its weed models to draw from; none: every weed model of it
  double density_per_m2 = 0;      // weeds per square metre of the chosen area
  double min_height_m = 0.2;
  double max_height_m = 1.2;      // the paper's field had weeds taller than the robot
  std::string where = "corridor"; // corridor | rows | both
  double grass_share = 0.6;       // shipped catalogue: share of tall grass-like weeds; the rest are broadleaf
  bool blocking = false;          // whether a weed's core counts as a collision

  template <class V>
  void visit(V& v) {
    v("catalogue", catalogue);
    v("models", models);
    v("density_per_m2", density_per_m2, config::in_range(0, 20));
    v("min_height_m", min_height_m, config::positive());
    v("max_height_m", max_height_m, config::in_range(0, 2.5));
    v("where", where, config::one_of({"corridor", "rows", "both"}));
    v("grass_share", grass_share, config::in_range(0, 1));
    v("blocking", blocking);
  }
  void validate(const config::Checker& c) const;
};

struct TerrainSpec {
  double cell_m = 0.1;               // heightfield grid spacing
  double roughness_m = 0.01;         // sd of the bumps
  double roughness_length_m = 0.6;   // their typical size
  double bed_height_m = 0.06;        // raised bed under each row, above the furrow bottom
  double bed_width_m = 0.7;          // flat top of a bed, across the row
  std::vector<double> soil_colour{0.45, 0.36, 0.27};   // RGB in [0, 1]
  double soil_variation = 0.08;      // relative brightness variation of the soil
  std::vector<double> grass_colour{0.30, 0.42, 0.20};  // RGB in [0, 1]
  double grass_patches = 0.1;        // share of the ground under grass patches

  template <class V>
  void visit(V& v) {
    v("cell_m", cell_m, config::in_range(0.02, 1));
    v("roughness_m", roughness_m, config::in_range(0, 0.2));
    v("roughness_length_m", roughness_length_m, config::positive());
    v("bed_height_m", bed_height_m, config::in_range(0, 0.5));
    v("bed_width_m", bed_width_m, config::positive());
    v("soil_colour", soil_colour, config::size_is(3));
    v("soil_variation", soil_variation, config::in_range(0, 0.5));
    v("grass_colour", grass_colour, config::size_is(3));
    v("grass_patches", grass_patches, config::in_range(0, 1));
  }
  void validate(const config::Checker& c) const;
};

struct WorldSpec {
  std::string name = "field";
  std::string description;
  RowsSpec rows;
  PlantsSpec plants;
  WeedsSpec weeds;
  TerrainSpec terrain;
  std::string source = "world";  // the file it was read from, for messages (not a key)

  template <class V>
  void visit(V& v) {
    v("name", name);
    v("description", description);
    v("rows", rows);
    v("plants", plants);
    v("weeds", weeds);
    v("terrain", terrain);
  }
  // Combinations: canopies must leave a corridor, beds must fit the pitch,
  // curved rows must not fold over themselves.
  void validate(const config::Checker& c) const;
};

// The nominal widest canopy diameter a spec allows (3 sd above the mean
// scale), the figure the pitch is checked against before the models load:
// the shipped stage's; 0 for another catalogue (the generator checks the
// models' own sizes).
double max_canopy_diameter_m(const PlantsSpec& plants);

// Reads a world file with overrides ("rows.pitch_m=1.4") applied; throws
// InputError "file: key.path: rule, got value" for any bad or unknown key,
// naming an overridden key by its origin: origins[i] for overrides[i]
// (a scenario's "--set world.rows.pitch_m=1.4"), "--set" past their end.
WorldSpec load_world(const std::filesystem::path& file, const std::vector<std::string>& overrides = {},
                     const std::vector<std::string>& origins = {});

}  // namespace lavender::field
