#include <cmath>
#include <map>

#include <gtest/gtest.h>

#include "lavender/config/visit.h"
#include "lavender/field/field_io.h"
#include "lavender/field/generator.h"
#include "lavender/field/plant_shapes.h"
#include "test_util.h"

namespace lavender::field {
namespace {

const ModelCatalog& catalog() {
  static const ModelCatalog c = read_catalogue(test::kAssets / kShippedCatalogue);
  return c;
}

Field generate(const std::filesystem::path& world, std::uint64_t seed = 1, const std::vector<std::string>& set = {}) {
  return generate_field(load_world(world, set), seed, catalog());
}

class EveryWorld : public ::testing::TestWithParam<std::filesystem::path> {
 protected:
  void SetUp() override {
    spec = load_world(GetParam());
    field = generate_field(spec, 7, catalog());
  }
  WorldSpec spec;
  Field field;
};

TEST_P(EveryWorld, RowsMatchTheSpec) {
  ASSERT_EQ(static_cast<int>(field.rows.size()), spec.rows.count);
  ASSERT_EQ(static_cast<int>(field.corridors.size()), spec.rows.count - 1);
  // Row 0's line is the spec's length; the others are parallel offsets, so an
  // arc's rows scale with their radius. Chords lose < 1e-4 m per metre.
  EXPECT_NEAR(field.rows[0].line.length(), spec.rows.length_m, 1e-4 * spec.rows.length_m);
  for (const auto& row : field.rows) {
    // Every row starts on the y axis: the field's start line is x = 0.
    EXPECT_NEAR(row.line.points().front().x(), 0.0, 1e-9);
    EXPECT_NEAR(row.line.points().front().y(), row.index * spec.rows.pitch_m, 1e-9);
  }
}

TEST_P(EveryWorld, NeighbouringRowsArePitchApartEverywhere) {
  for (std::size_t r = 1; r < field.rows.size(); ++r) {
    const auto& line = field.rows[r].line;
    for (double s = 0; s <= line.length(); s += 0.25) {
      const auto p = field.rows[r - 1].line.project(line.point_at(s));
      // 0.5 mm: twice the 0.1 mm chord tolerance of each of the two lines.
      ASSERT_NEAR(p.lateral, spec.rows.pitch_m, 5e-4) << "rows " << r - 1 << "," << r << " at s = " << s;
    }
  }
}

TEST_P(EveryWorld, CenterlineLiesMidwayBetweenItsRows) {
  for (const auto& c : field.corridors) {
    EXPECT_EQ(c.left_row, c.right_row + 1);
    const auto& right = field.rows[c.right_row].line;
    const auto& left = field.rows[c.left_row].line;
    // The row ends bound the centerline: it starts and ends between them.
    EXPECT_NEAR((c.centerline.points().front() - (right.points().front() + left.points().front()) / 2).norm(), 0, 1e-6);
    EXPECT_NEAR((c.centerline.points().back() - (right.points().back() + left.points().back()) / 2).norm(), 0, 1e-6);
    for (double s = 0; s <= c.centerline.length(); s += 0.05) {
      const Eigen::Vector2d p = c.centerline.point_at(s);
      const double to_right = right.project(p).lateral, to_left = left.project(p).lateral;
      ASSERT_NEAR(to_right, spec.rows.pitch_m / 2, 3e-4) << "corridor " << c.index << " s = " << s;
      ASSERT_NEAR(to_left, -spec.rows.pitch_m / 2, 3e-4) << "corridor " << c.index << " s = " << s;
    }
  }
}

TEST_P(EveryWorld, PlantsFollowTheirRowsAtTheSpacing) {
  ASSERT_FALSE(field.plants.empty());
  std::map<int, std::vector<double>> along;
  for (const auto& p : field.plants) {
    ASSERT_GE(p.row, 0);
    const auto proj = field.rows[p.row].line.project(p.position.head<2>());
    // Jitter is normal with sd jitter_m: 5 sd is a one-in-3-million outlier.
    EXPECT_LE(std::abs(proj.lateral), 5 * spec.rows.jitter_m + 1e-9);
    EXPECT_GE(proj.s, -5 * spec.rows.jitter_m);
    EXPECT_LE(proj.s, field.rows[p.row].line.length() + 5 * spec.rows.jitter_m);
    EXPECT_NEAR(p.position.z(), field.terrain.height_at(p.position.x(), p.position.y()), 1e-9);
    along[p.row].push_back(proj.s);
  }
  // Mean spacing over neighbours without a gap between them; a mean of n
  // differences of jittered positions has sd about 1.4 jitter / sqrt(n).
  double sum = 0;
  int n = 0;
  for (auto& [row, s] : along) {
    std::sort(s.begin(), s.end());
    for (std::size_t i = 1; i < s.size(); ++i) {
      const double d = s[i] - s[i - 1];
      if (d < 1.5 * spec.rows.plant_spacing_m) sum += d, ++n;
    }
  }
  ASSERT_GT(n, 0);
  EXPECT_NEAR(sum / n, spec.rows.plant_spacing_m, 5 * 1.4 * spec.rows.jitter_m / std::sqrt(n) + 1e-3);
}

TEST_P(EveryWorld, PlantSizesFollowTheGrowthStage) {
  const StageShape shape = stage_shape(parse_stage(spec.plants.growth_stage));
  double height = 0, canopy = 0;
  for (const auto& p : field.plants) {
    EXPECT_GT(p.core_radius_m, 0);
    EXPECT_LT(p.core_radius_m, p.canopy_radius_m);
    EXPECT_EQ(field.models[p.model].name.find("lavender_" + spec.plants.growth_stage), 0u);
    height += p.height_m / field.plants.size();
    canopy += 2 * p.canopy_radius_m / field.plants.size();
  }
  // Meshes are built to the stage's nominal sizes within 10 %.
  EXPECT_NEAR(height, shape.height_m * spec.plants.size_scale, 0.1 * shape.height_m);
  EXPECT_NEAR(canopy, shape.canopy_diameter_m * spec.plants.size_scale, 0.1 * shape.canopy_diameter_m);
  EXPECT_GE(height, 0.28);
  EXPECT_LE(height, 0.75);
}

TEST_P(EveryWorld, FreeCorridorIsThePitchLessTheCanopies) {
  double canopy = 0;
  for (const auto& p : field.plants) canopy += 2 * p.canopy_radius_m / field.plants.size();
  for (const auto& c : field.corridors) {
    // Lateral jitter averages out: the mean free width is the pitch less one
    // mean canopy diameter, within 2 cm over a row's plants.
    EXPECT_NEAR(c.free_width_m, spec.rows.pitch_m - canopy, 0.02) << "corridor " << c.index;
    EXPECT_GT(c.narrowest_free_width_m, 0);
    EXPECT_LE(c.narrowest_free_width_m, c.free_width_m);
  }
}

TEST_P(EveryWorld, WeedsMatchTheSpec) {
  const WeedsSpec& w = spec.weeds;
  if (w.density_per_m2 == 0) {
    EXPECT_TRUE(field.weeds.empty());
    return;
  }
  for (const auto& weed : field.weeds) {
    EXPECT_GE(weed.height_m, w.min_height_m - 1e-9);
    EXPECT_LE(weed.height_m, w.max_height_m + 1e-9);
    EXPECT_EQ(weed.blocking, w.blocking);
    EXPECT_EQ(weed.kind, InstanceKind::kWeed);
    if (w.where == "corridor") {
      EXPECT_EQ(weed.row, -1);
    }
    if (w.where == "rows") {
      EXPECT_GE(weed.row, 0);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Worlds, EveryWorld, ::testing::ValuesIn(test::world_files()),
                         [](const auto& info) { return info.param.stem().string(); });

TEST(Generator, SameSeedSameBytesOtherSeedOtherField) {
  const auto world = test::kRepo / "worlds/tuscania_b.yaml";
  const std::string a = field_json_text(generate(world, 3), test::kAssets);
  const std::string b = field_json_text(generate(world, 3), test::kAssets);
  const std::string c = field_json_text(generate(world, 4), test::kAssets);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  const Field f3 = generate(world, 3), f4 = generate(world, 4);
  EXPECT_NE(f3.plants[0].position, f4.plants[0].position);
  EXPECT_EQ(f3.terrain.height_m, generate(world, 3).terrain.height_m);
  EXPECT_NE(f3.terrain.height_m, f4.terrain.height_m);
}

TEST(Generator, BloomingNarrowsTheCorridor) {
  const auto world = test::kRepo / "worlds/tuscania_a.yaml";
  const Field mature = generate(world, 1, {"rows.count=4", "rows.length_m=10"});
  const Field blooming = generate(world, 1, {"rows.count=4", "rows.length_m=10", "plants.growth_stage=blooming"});
  // Blooming stems splay about 12 cm further each side (plant_shapes.cc).
  EXPECT_LT(blooming.corridors[1].free_width_m, mature.corridors[1].free_width_m - 0.15);
}

TEST(Generator, GapsRemoveThePlannedShareOfPlants) {
  const auto world = test::kRepo / "worlds/tuscania_a.yaml";
  const Field none = generate(world, 1, {"rows.gap_probability=0"});
  const Field gaps = generate(world, 1, {"rows.gap_probability=0.1", "rows.gap_length_plants=3"});
  // Each slot starts a gap with p = 0.1 unless already in one: the missing
  // share is 3p / (1 + 2p) = 25 %, with a binomial sd under 1 % at 1,700 slots.
  const double missing = 1 - static_cast<double>(gaps.plants.size()) / none.plants.size();
  EXPECT_NEAR(missing, 0.3 / 1.2, 0.04);
}

TEST(Generator, WeedDensityMatches) {
  const auto world = test::kRepo / "worlds/tuscania_a.yaml";
  const Field f = generate(world, 1, {"weeds.density_per_m2=2", "weeds.where=both"});
  const double area = 22 * 35 * 1.45;
  EXPECT_NEAR(static_cast<double>(f.weeds.size()), 2 * area, 1.0);
  int in_rows = 0;
  for (const auto& w : f.weeds) in_rows += w.row >= 0 ? 1 : 0;
  EXPECT_GT(in_rows, 0);
  EXPECT_LT(in_rows, static_cast<int>(f.weeds.size()));
}

TEST(Terrain, BedsAreRaisedAndTheMeanIsZero) {
  const Field f = generate(test::kRepo / "worlds/tuscania_a.yaml", 1, {"terrain.roughness_m=0.002"});
  const Terrain& t = f.terrain;
  ASSERT_EQ(t.height_m.size(), static_cast<std::size_t>(t.nx) * t.ny);
  double mean = 0;
  for (float h : t.height_m) mean += h / t.height_m.size();
  EXPECT_NEAR(mean, 0, 1e-6);
  // On a bed top versus in a furrow, along row 3 and corridor 3 at x = 10 m.
  const double bed = t.height_at(10, 3 * 1.45), furrow = t.height_at(10, 3.5 * 1.45);
  EXPECT_NEAR(bed - furrow, 0.08, 0.02);  // bed_height_m, less roughness
  // Bilinear interpolation passes through the samples and clamps outside.
  EXPECT_DOUBLE_EQ(t.height_at(t.origin_x_m + 3 * t.cell_m, t.origin_y_m + 5 * t.cell_m), t.height_m[5 * t.nx + 3]);
  EXPECT_DOUBLE_EQ(t.height_at(t.origin_x_m - 100, t.origin_y_m - 100), t.height_m[0]);
  EXPECT_TRUE(t.colour_at(0, 0).allFinite());
  // The grid covers the headlands.
  EXPECT_LE(t.origin_x_m, -5 + 1e-9);
  EXPECT_GE(t.origin_x_m + (t.nx - 1) * t.cell_m, 35 + 5 - 1e-9);
}

TEST(Generator, MissingModelsAreInputErrors) {
  ModelCatalog empty;
  empty.files = {"nowhere.yaml"};
  const std::string message =
      test::input_error([&] { generate_field(load_world(test::kRepo / "worlds/smoke.yaml"), 1, empty); });
  EXPECT_NE(message.find("nowhere.yaml: has no crop model of group mature"), std::string::npos) << message;
  EXPECT_NE(test::input_error([] { read_catalogue("nowhere/plants/models.yaml"); }).find("nowhere/plants/models.yaml"),
            std::string::npos);
}

}  // namespace
}  // namespace lavender::field
