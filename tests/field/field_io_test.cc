#include <gtest/gtest.h>

#include "lavender/config/visit.h"
#include "lavender/field/field_io.h"
#include "lavender/field/generator.h"
#include "lavender/io/files.h"
#include "test_util.h"

namespace lavender::field {
namespace {

TEST(FieldJson, HoldsTheGroundTruth) {
  const WorldSpec spec = load_world(test::kRepo / "worlds/curved.yaml");
  const Field f = generate_field(spec, 5, test::kAssets);
  const nlohmann::json j = field_to_json(f, test::kAssets, config::to_json(spec));
  EXPECT_EQ(j.at("format"), "lavender.field/1");
  EXPECT_EQ(j.at("seed"), 5u);
  EXPECT_EQ(j.at("world").at("rows").at("curvature").at("kind"), "arc");
  EXPECT_EQ(j.at("plants").size(), f.plants.size());
  EXPECT_EQ(j.at("corridors").size(), 4u);
  const auto& plant = j.at("plants").at(0);
  for (const char* key : {"position", "yaw_rad", "scale", "mesh", "core_radius_m", "canopy_radius_m"}) {
    EXPECT_TRUE(plant.contains(key)) << key;
  }
  // Mesh paths are relative to the assets folder, so the file is the same anywhere.
  EXPECT_EQ(j.at("models").at(0).at("lods").at(0).get<std::string>().rfind("plants/", 0), 0u);
  EXPECT_EQ(j.at("rows").at(2).at("end").size(), 2u);
}

TEST(FieldJson, ReadsBackWhatItWrote) {
  const Field f = generate_field(load_world(test::kRepo / "worlds/wavy.yaml"), 2, test::kAssets);
  const auto file = test::temp_dir("io") / "field.json";
  const std::string text = field_json_text(f, test::kAssets);
  io::write_file_atomic(file, text);
  const Field back = read_field_json(file, test::kAssets);
  ASSERT_EQ(back.plants.size(), f.plants.size());
  ASSERT_EQ(back.weeds.size(), f.weeds.size());
  EXPECT_NEAR(back.plants[7].position.x(), f.plants[7].position.x(), 1e-6);  // rounded to 1 um
  EXPECT_EQ(back.models[3].lods[1], f.models[3].lods[1]);
  EXPECT_NEAR(back.corridors[1].centerline.length(), f.corridors[1].centerline.length(), 1e-5);
  // Rounding is idempotent, so a second write gives the same values, except
  // the terrain's height range (heights are not in the file) and the summary
  // (recomputed from the rounded values, it moves in the last digit).
  nlohmann::json again = field_to_json(back, test::kAssets), first = nlohmann::json::parse(text);
  for (auto* j : {&again, &first}) j->erase("terrain"), j->erase("summary");
  for (const auto& [key, value] : first.items()) EXPECT_EQ(again.at(key), value) << key;
}

TEST(FieldJson, BadFilesAreInputErrors) {
  const auto dir = test::temp_dir("io_bad");
  io::write_file_atomic(dir / "a.json", "{\"format\": \"lavender.field/1\", \"name\": 3}");
  EXPECT_NE(test::input_error([&] { read_field_json(dir / "a.json", test::kAssets); }).find("a.json: not a valid field.json"),
            std::string::npos);
  io::write_file_atomic(dir / "b.json", "[1, 2");
  EXPECT_NE(test::input_error([&] { read_field_json(dir / "b.json", test::kAssets); }).find("b.json"), std::string::npos);
}

}  // namespace
}  // namespace lavender::field
