// A world of plant and weed models from files (docs/catalogue.md) through
// every command: glTF models the test writes (textured, cut-out leaves, a
// .gltf and a .glb), and cropcraft's OBJ maize and knotweed with their MTL
// and JPEG when the test data folder (LAVENDER_TESTDATA_DIR) is there. Bad
// models stop a run before it starts, naming the file.
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "cli.h"
#include "gltf_plant.h"

namespace lavender {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using testing::read_json;
using testing::read_text;
using testing::run_lavender;
using testing::ScratchDir;

const fs::path kCropcraft = fs::path(LAVENDER_TESTDATA_DIR) / "cropcraft";

void write(const fs::path& file, const std::string& text) { std::ofstream(file) << text; }

// A catalogue of a glTF crop and a .glb weed, a world of it and a scenario
// of one short row, in `dir`.
void write_gltf_world(const ScratchDir& dir) {
  testing::write_gltf_plant(dir.path(), "leafy", {.leaves = 9, .height_m = 0.55, .leaf_length_m = 0.28});
  testing::write_gltf_plant(dir.path(), "weedy", {.leaves = 5, .height_m = 0.3, .leaf_length_m = 0.15, .glb = true});
  write(dir / "catalogue.yaml",
        "description: test plants written as glTF\n"
        "models:\n"
        "  - {name: leafy, kind: crop, group: adult, mesh: leafy.gltf, up: y}\n"
        "  - {name: weedy, kind: weed, group: herb, mesh: weedy.glb, up: y}\n");
  write(dir / "world.yaml",
        "name: gltf_rows\n"
        "rows: {count: 3, length_m: 5, pitch_m: 1.5, plant_spacing_m: 0.4}\n"
        "plants: {catalogue: catalogue.yaml, growth_stage: adult}\n"
        "weeds: {catalogue: catalogue.yaml, density_per_m2: 0.8, where: both, min_height_m: 0.1, max_height_m: 0.3}\n");
  write(dir / "scenario.yaml",
        "name: gltf_rows\n"
        "world: {file: world.yaml}\n"
        "corridors: [0]\n"
        "runs: {count: 1}\n"
        "monitors: {time_limit_s: 20}\n"
        "perception: {segmenter: oracle}\n"
        "controller: {mode: robust}\n");
}

TEST(CatalogueCli, EveryCommandTakesAWorldOfModelsFromFiles) {
  ScratchDir dir("catalogue_cli_gltf");
  write_gltf_world(dir);

  // A run: it drives the row, and its provenance names every model file.
  const auto run = run_lavender("run " + (dir / "scenario.yaml").string() + " --out " + (dir / "res").string());
  ASSERT_EQ(run.status, 0) << run.err;
  const nlohmann::json result = read_json(testing::first_run(dir / "res") / "result.json");
  EXPECT_TRUE(result.at("success").get<bool>()) << result.at("reason");
  std::set<std::string> inputs;
  for (const auto& e : result.at("inputs")) inputs.insert(e.at("role").get<std::string>() + " " + fs::path(e.at("path").get<std::string>()).filename().string());
  EXPECT_THAT(inputs, ::testing::IsSupersetOf({"plant catalogue catalogue.yaml", "plant mesh leafy.gltf",
                                               "plant mesh weedy.glb", "plant material leafy_leaf.png"}));

  // field.json names each instance's model and the models' catalogue.
  ASSERT_EQ(run_lavender("field " + (dir / "world.yaml").string() + " --out " + (dir / "field").string()).status, 0);
  const nlohmann::json field = read_json(dir / "field" / "field.json");
  EXPECT_EQ(field.at("plants").at(0).at("mesh"), "leafy");
  EXPECT_EQ(field.at("weeds").at(0).at("mesh"), "weedy");
  EXPECT_EQ(field.at("models").at(0).at("group"), "adult");
  EXPECT_EQ(field.at("models").at(0).at("up"), "y");
  EXPECT_THAT(field.at("models").at(1).at("catalogue").get<std::string>(), HasSubstr("catalogue.yaml"));

  // A frame: crop and weed labels, from the models' kinds.
  ASSERT_EQ(run_lavender("render " + (dir / "world.yaml").string() + " --pose 0.2,0.75,0 --out " + (dir / "frame").string()).status, 0);
  const cv::Mat label = cv::imread((dir / "frame" / "label.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(label.empty());
  EXPECT_GT(cv::countNonZero(label == 2), 1000);
  EXPECT_GT(cv::countNonZero(label == 3), 20);
  EXPECT_TRUE(fs::is_regular_file(dir / "frame" / "panel.png"));

  // A dataset's index names the catalogue of every frame.
  const auto ds = run_lavender("dataset --worlds " + (dir / "world.yaml").string() + " --frames 2 --out " + (dir / "ds").string());
  ASSERT_EQ(ds.status, 0) << ds.err;
  const std::string index = read_text(dir / "ds" / "index.jsonl");
  EXPECT_EQ(std::count(index.begin(), index.end(), '\n'), 2);
  const nlohmann::json first = nlohmann::json::parse(index.substr(0, index.find('\n')));
  EXPECT_THAT(first.at("conditions").at("catalogue").get<std::string>(), HasSubstr("catalogue.yaml"));
  EXPECT_EQ(first.at("conditions").at("growth_stage"), "adult");
}

TEST(CatalogueCli, BadModelsStopTheRunBeforeItStartsNamingTheFile) {
  ScratchDir dir("catalogue_cli_bad");
  write_gltf_world(dir);
  const auto refused = [&](const std::string& why) {
    const auto r = run_lavender("run " + (dir / "scenario.yaml").string() + " --out " + (dir / "res").string());
    EXPECT_EQ(r.status, 2) << why << ": " << r.err;
    EXPECT_FALSE(fs::exists(dir / "res")) << why;
    return r.err;
  };
  const std::string png = read_text(dir / "leafy_leaf.png");
  fs::remove(dir / "leafy_leaf.png");
  EXPECT_THAT(refused("missing image"), HasSubstr("leafy_leaf.png: no such file"));
  write(dir / "leafy_leaf.png", "GIF89a, not what a model may use");
  EXPECT_THAT(refused("not PNG or JPEG"), HasSubstr("leafy_leaf.png: not a PNG or JPEG image"));
  write(dir / "leafy_leaf.png", png);
  const std::string weed = "  - {name: weedy, kind: weed, group: herb, mesh: weedy.glb, up: y}\n";
  write(dir / "catalogue.yaml", "models:\n  - {name: leafy, kind: crop, group: adult, mesh: leafy.gltf, up: y, scale: 100}\n" + weed);
  const std::string unit = refused("wrong unit");
  EXPECT_THAT(unit, HasSubstr("catalogue.yaml: model leafy: the mesh is"));
  EXPECT_THAT(unit, HasSubstr("set scale"));
  write(dir / "catalogue.yaml", "models:\n  - {name: leafy, kind: shrub, group: adult, mesh: leafy.gltf}\n" + weed);
  EXPECT_THAT(refused("bad kind"), HasSubstr("catalogue.yaml: models[0].kind: must be one of crop, weed, got shrub"));
}

TEST(CatalogueCli, CropcraftMaizeAndKnotweedDriveAsCropAndWeed) {
  if (!fs::is_directory(kCropcraft)) GTEST_SKIP() << "no " << kCropcraft.string() << ": skipped (shared test data absent)";
  ScratchDir dir("catalogue_cli_cropcraft");
  fs::copy(kCropcraft / "maize", dir / "maize", fs::copy_options::recursive);
  fs::copy(kCropcraft / "polygonum", dir / "polygonum", fs::copy_options::recursive);
  write(dir / "catalogue.yaml", "models:\n"
                                "  - {name: maize, kind: crop, group: v6, mesh: maize/maize_medium.obj}\n"
                                "  - {name: knotweed, kind: weed, group: polygonum, mesh: polygonum/polygonum_01.obj}\n");
  write(dir / "world.yaml", "rows: {count: 3, length_m: 5, pitch_m: 1.2, plant_spacing_m: 0.25}\n"
                            "plants: {catalogue: catalogue.yaml, growth_stage: v6, size_scale: 1.3}\n"
                            "weeds: {catalogue: catalogue.yaml, density_per_m2: 2, where: both, min_height_m: 0.05, max_height_m: 0.15}\n"
                            "terrain: {bed_width_m: 0.3}\n");
  write(dir / "scenario.yaml", "name: maize\nworld: {file: world.yaml}\ncorridors: [0]\nruns: {count: 1}\n"
                               "monitors: {time_limit_s: 20}\nperception: {segmenter: oracle}\ncontroller: {mode: robust}\n");
  const auto run = run_lavender("run " + (dir / "scenario.yaml").string() + " --out " + (dir / "res").string());
  ASSERT_EQ(run.status, 0) << run.err;
  const nlohmann::json result = read_json(testing::first_run(dir / "res") / "result.json");
  EXPECT_TRUE(result.at("success").get<bool>()) << result.at("reason");
  std::set<std::string> materials;
  for (const auto& e : result.at("inputs")) {
    if (e.at("role") == "plant material") materials.insert(fs::path(e.at("path").get<std::string>()).filename());
  }
  EXPECT_EQ(materials, (std::set<std::string>{"maize_leaf.jpg", "maize_medium.mtl", "polygonum_01.mtl", "polygonum_leaf.jpg"}));
}

}  // namespace
}  // namespace lavender
