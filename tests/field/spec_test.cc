#include <algorithm>
#include <fstream>

#include <gtest/gtest.h>

#include "lavender/config/visit.h"
#include "lavender/field/spec.h"
#include "test_util.h"

namespace lavender::field {
namespace {

using test::input_error;

// A folder of the running test's own: ctest runs the cases as parallel
// processes, which must not clear each other's files.
std::filesystem::path test_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = std::string("spec_") + info->test_suite_name() + "_" + info->name();
  std::replace(name.begin(), name.end(), '/', '_');
  return test::temp_dir(name);
}

// Writes `text` as a world file and returns the error loading it gives.
std::string error_for(const std::string& text, const std::vector<std::string>& overrides = {}) {
  const auto file = test_dir() / "bad.yaml";
  std::ofstream(file) << text;
  return input_error([&] { load_world(file, overrides); });
}

TEST(WorldSpec, EveryShippedWorldLoads) {
  const auto worlds = test::world_files();
  ASSERT_GE(worlds.size(), 6u);
  for (const auto& file : worlds) {
    SCOPED_TRACE(file.string());
    const WorldSpec spec = load_world(file);
    EXPECT_EQ(spec.name, file.stem().string());  // the name is the file's, so results are traceable
    EXPECT_FALSE(spec.description.empty());
    EXPECT_EQ(spec.source, file.string());
  }
}

TEST(WorldSpec, DefaultsAreAValidWorld) {
  EXPECT_EQ(error_for("{}"), "");
  const WorldSpec spec = load_world(test::kRepo / "worlds/smoke.yaml");
  EXPECT_EQ(spec.plants.growth_stage, "mature");
}

TEST(WorldSpec, JsonAsUsedHasEveryKey) {
  const nlohmann::json j = config::to_json(WorldSpec{});
  EXPECT_EQ(j.at("rows").at("curvature").at("kind"), "none");
  EXPECT_EQ(j.at("terrain").at("soil_colour").size(), 3u);
  EXPECT_FALSE(j.contains("source"));  // not a key
}

TEST(WorldSpec, OverridesApply) {
  const WorldSpec spec = load_world(test::kRepo / "worlds/paper_sim.yaml", {"rows.count=3", "plants.growth_stage=young"});
  EXPECT_EQ(spec.rows.count, 3);
  EXPECT_EQ(spec.plants.growth_stage, "young");
}

struct BadCase {
  std::string name;  // the test's name: BadSpec/Cases.<name>
  std::string yaml;
  std::string key;   // the key path the message must name
  std::string rule;  // a piece of the rule it must state
};

void PrintTo(const BadCase& c, std::ostream* out) { *out << c.yaml; }

class BadSpec : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadSpec, NamesFileKeyAndRule) {
  const BadCase& c = GetParam();
  const std::string message = error_for(c.yaml);
  ASSERT_FALSE(message.empty()) << "accepted: " << c.yaml;
  EXPECT_NE(message.find("bad.yaml: " + c.key + ": "), std::string::npos) << message;
  EXPECT_NE(message.find(c.rule), std::string::npos) << message;
}

INSTANTIATE_TEST_SUITE_P(
    Cases, BadSpec,
    ::testing::Values(
        BadCase{"count_zero", "rows: {count: 0}", "rows.count", "must be an integer in [2, 200], got 0"},
        BadCase{"count_one", "rows: {count: 1}", "rows.count", "must be an integer in [2, 200]"},
        BadCase{"pitch_negative", "rows: {pitch_m: -0.8}", "rows.pitch_m", "must be > 0, got -0.8"},
        BadCase{"pitch_narrower_than_mature_canopy", "rows: {pitch_m: 0.6}", "rows.pitch_m", "must be wider than the widest mature canopy"},
        BadCase{"pitch_narrower_than_blooming_canopy", "rows: {pitch_m: 1.0}\nplants: {growth_stage: blooming}", "rows.pitch_m", "blooming canopy"},
        BadCase{"jitter_too_large", "rows: {plant_spacing_m: 0.4, jitter_m: 0.2}", "rows.jitter_m", "must be < plant_spacing_m / 4"},
        BadCase{"unknown_key", "rows: {lenght_m: 3}", "rows.lenght_m", "unknown key"},
        BadCase{"unknown_curvature", "rows: {curvature: {kind: spiral}}", "rows.curvature.kind", "must be one of none, arc, sine"},
        BadCase{"arc_too_tight_for_the_field", "rows: {count: 10, curvature: {kind: arc, radius_m: 10}}", "rows.curvature.radius_m", "must be >= 2 x the field's width"},
        BadCase{"arc_past_a_quarter_circle", "rows: {length_m: 40, curvature: {kind: arc, radius_m: 20}}", "rows.length_m", "quarter circle"},
        BadCase{"sine_bends_too_tight", "rows: {curvature: {kind: sine, amplitude_m: 3, wavelength_m: 10}}", "rows.curvature.amplitude_m", "bends tighter"},
        BadCase{"unknown_growth_stage", "plants: {growth_stage: flowering}", "plants.growth_stage", "must be one of young, mature, blooming"},
        BadCase{"weed_heights_swapped", "weeds: {min_height_m: 1.0, max_height_m: 0.5}", "weeds.min_height_m", "must be <= weeds.max_height_m"},
        BadCase{"unknown_weed_place", "weeds: {where: everywhere}", "weeds.where", "must be one of corridor, rows, both"},
        BadCase{"soil_colour_of_two", "terrain: {soil_colour: [0.5, 0.4]}", "terrain.soil_colour", "must be a list of 3 numbers"},
        BadCase{"grass_colour_out_of_range", "terrain: {grass_colour: [0.5, 2, 0.1]}", "terrain.grass_colour", "three numbers in [0, 1]"},
        BadCase{"bed_wider_than_pitch", "terrain: {bed_width_m: 2}", "terrain.bed_width_m", "must be < rows.pitch_m"},
        BadCase{"count_not_a_number", "rows: {count: many}", "rows.count", "must be an integer, got many"},
        BadCase{"rows_not_a_map", "rows: 3", "rows", "must be a map"}),
    [](const ::testing::TestParamInfo<BadCase>& info) { return info.param.name; });

TEST(WorldSpec, OverrideErrorsNameSet) {
  const std::string message = error_for("{}", {"rows.count=0"});
  EXPECT_NE(message.find("--set: rows.count: must be an integer in [2, 200], got 0"), std::string::npos) << message;
}

TEST(WorldSpec, MissingFileNamesIt) {
  EXPECT_EQ(input_error([] { load_world("no/such/world.yaml"); }), "no/such/world.yaml: no such file");
}

TEST(WorldSpec, AnEmptyFileIsNoWorld) {
  // An empty document is not "all defaults" (that is `{}`): a file that came
  // out empty is a mistake to report.
  EXPECT_EQ(error_for(""), (test_dir() / "bad.yaml").string() + ": the file is empty");
  EXPECT_NE(error_for("# rows: {count: 3}\n\n").find("bad.yaml: the file is empty"), std::string::npos);
}

TEST(WorldSpec, AFolderIsNoWorld) {
  const auto dir = test_dir();
  EXPECT_EQ(input_error([&] { load_world(dir); }), dir.string() + ": is a folder, not a world file");
}

}  // namespace
}  // namespace lavender::field
