// Catalogues: the shipped one as before, models from other projects' files
// (cropcraft's maize and polygonum, when the test data folder
// LAVENDER_TESTDATA_DIR is there), and every bad catalogue refused with its
// file, key and rule.
#include "lavender/field/catalogue.h"

#include <fstream>

#include <gtest/gtest.h>

#include "lavender/field/field_io.h"
#include "lavender/field/generator.h"
#include "test_util.h"

namespace lavender::field {
namespace {

namespace fs = std::filesystem;

const fs::path kCropcraft = fs::path(LAVENDER_TESTDATA_DIR) / "cropcraft";

#define SKIP_WITHOUT_CROPCRAFT()                                                                   \
  if (!fs::is_directory(kCropcraft)) GTEST_SKIP() << "no " << kCropcraft.string() << ": skipped (shared test data absent)"

void write(const fs::path& file, const std::string& text) {
  fs::create_directories(file.parent_path());
  std::ofstream(file) << text;
}

// A cone of `sides` triangles around z, `height` tall and `radius` wide, in
// the file's units, base at z = 0: OBJ text.
std::string cone_obj(double height, double radius, int sides) {
  std::string obj = "v 0 0 " + std::to_string(height) + "\n";
  for (int k = 0; k < sides; ++k) {
    const double a = 2 * M_PI * k / sides;
    obj += "v " + std::to_string(radius * std::cos(a)) + " " + std::to_string(radius * std::sin(a)) + " 0\n";
  }
  for (int k = 0; k < sides; ++k) obj += "f 1 " + std::to_string(2 + k) + " " + std::to_string(2 + (k + 1) % sides) + "\n";
  return obj;
}

// A catalogue of cropcraft's two models beside copies of their folders.
fs::path cropcraft_catalogue(const fs::path& dir, const std::string& extra = "") {
  fs::copy(kCropcraft / "maize", dir / "maize", fs::copy_options::recursive | fs::copy_options::overwrite_existing);
  fs::copy(kCropcraft / "polygonum", dir / "polygonum", fs::copy_options::recursive | fs::copy_options::overwrite_existing);
  write(dir / "catalogue.yaml", "description: cropcraft's maize and knotweed\nmodels:\n"
                                "  - {name: maize, kind: crop, group: v6, mesh: maize/maize_medium.obj" + extra + "}\n"
                                "  - {name: knotweed, kind: weed, group: polygonum, mesh: polygonum/polygonum_01.obj}\n");
  return dir / "catalogue.yaml";
}

TEST(Catalogue, TheShippedOneListsTheGeneratorsModels) {
  const ModelCatalog c = read_catalogue(test::kAssets / kShippedCatalogue);
  ASSERT_EQ(c.models.size(), 13u);
  EXPECT_EQ(c.models[3].name, "lavender_mature_0");
  EXPECT_EQ(c.models[3].kind, InstanceKind::kLavender);
  EXPECT_EQ(c.models[3].group, "mature");
  EXPECT_EQ(c.models[3].height_m, 0.5221);  // as stated, not measured
  EXPECT_EQ(c.models[3].core_radius_m, 0.07);
  EXPECT_EQ(c.models[3].core_height_m, 0);  // the plant's height
  EXPECT_EQ(c.models[3].lods[1].filename(), "lavender_mature_0_lod1.ply");
  EXPECT_EQ(c.find(InstanceKind::kWeed, "grass").size(), 2u);
  EXPECT_NO_THROW(check_catalogue_meshes(c));
}

TEST(Catalogue, AShippedWorldUsesTheShippedCatalogueInItsOrder) {
  const fs::path world = test::kRepo / "worlds/smoke.yaml";
  const ModelCatalog c = catalogue_for_world(load_world(world), world);
  const ModelCatalog shipped = read_catalogue(test::kAssets / kShippedCatalogue);
  ASSERT_EQ(c.models.size(), shipped.models.size());
  for (std::size_t i = 0; i < c.models.size(); ++i) EXPECT_EQ(c.models[i].name, shipped.models[i].name);
  EXPECT_EQ(c.files.size(), 1u);
}

TEST(Catalogue, SizesAreMeasuredWhereNotStated) {
  const fs::path dir = test::temp_dir("catalogue_measured");
  write(dir / "cone.obj", cone_obj(50, 20, 24));  // in cm
  write(dir / "c.yaml", "models:\n  - {name: cone, kind: crop, group: g, mesh: cone.obj, scale: 0.01}\n"
                        "  - {name: stated, kind: weed, group: g, mesh: cone.obj, scale: 0.01, height_m: 0.4,"
                        " canopy_radius_m: 0.1, core: {radius_m: 0.02, height_m: 0.1}}\n");
  const ModelCatalog c = read_catalogue(dir / "c.yaml");
  EXPECT_NEAR(c.models[0].height_m, 0.5, 1e-6);
  EXPECT_NEAR(c.models[0].canopy_radius_m, 0.2, 1e-6);
  // The base ring's reach: a cone has nothing narrower near the ground.
  EXPECT_NEAR(c.models[0].core_radius_m, 0.2, 1e-6);
  EXPECT_EQ(c.models[0].core_height_m, 0);
  EXPECT_TRUE(c.models[0].lods[1].empty());  // made at load time
  EXPECT_EQ(c.models[1].height_m, 0.4);
  EXPECT_EQ(c.models[1].core_height_m, 0.1);
  EXPECT_NO_THROW(check_catalogue_meshes(c));
}

TEST(Catalogue, OriginBasePutsTheFootprintOnTheOrigin) {
  const fs::path dir = test::temp_dir("catalogue_origin");
  std::string obj = cone_obj(0.5, 0.2, 12);
  std::string moved;
  std::istringstream lines(obj);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("v ", 0) == 0) {
      double x, y, z;
      std::sscanf(line.c_str(), "v %lf %lf %lf", &x, &y, &z);
      line = "v " + std::to_string(x + 3) + " " + std::to_string(y - 1) + " " + std::to_string(z - 0.25);
    }
    moved += line + "\n";
  }
  write(dir / "cone.obj", moved);
  write(dir / "c.yaml", "models:\n  - {name: cone, kind: crop, group: g, mesh: cone.obj, origin: base}\n");
  const ModelCatalog c = read_catalogue(dir / "c.yaml");
  EXPECT_NEAR(c.models[0].load.offset.x(), -3, 1e-5);
  EXPECT_NEAR(c.models[0].load.offset.z(), 0.25, 1e-5);
  EXPECT_NEAR(c.models[0].height_m, 0.5, 1e-5);
  EXPECT_NEAR(c.models[0].canopy_radius_m, 0.2, 1e-3);
}

TEST(Catalogue, BadCataloguesNameTheFileKeyAndRule) {
  const fs::path dir = test::temp_dir("catalogue_bad");
  write(dir / "cone.obj", cone_obj(0.5, 0.2, 12));
  const auto message = [&](const std::string& models) {
    write(dir / "c.yaml", "models:\n" + models);
    return test::input_error([&] { check_catalogue_meshes(read_catalogue(dir / "c.yaml")); });
  };
  const std::string file = (dir / "c.yaml").string();
  EXPECT_NE(message("  - {name: a, kind: tree, group: g, mesh: cone.obj}\n").find(file + ": models[0].kind: must be one of crop, weed, got tree"), std::string::npos);
  EXPECT_NE(message("  - {name: a, kind: crop, group: g, mesh: gone.obj}\n").find(file + ": models[0].mesh: no such mesh file, got gone.obj"), std::string::npos);
  EXPECT_NE(message("  - {name: a, kind: crop, group: g, mesh: cone.obj, lods: [cone.obj]}\n").find("models[0].lods: must be empty"), std::string::npos);
  EXPECT_NE(message("  - {name: a, kind: crop, group: g, mesh: cone.obj}\n  - {name: a, kind: weed, group: g, mesh: cone.obj}\n").find("models[1].name: must be unique"), std::string::npos);
  EXPECT_NE(message("  - {name: a, kind: crop, group: g, mesh: cone.obj, colour: red}\n").find("models[0].colour"), std::string::npos);
  EXPECT_NE(message("").find(file + ": models"), std::string::npos);
  // The unit: a 50 m plant (cm read as m) and a 5 mm one.
  const std::string big = message("  - {name: a, kind: crop, group: g, mesh: cone.obj, scale: 100}\n");
  EXPECT_NE(big.find(file + ": model a: the mesh is 50 m across"), std::string::npos) << big;
  EXPECT_NE(big.find("set scale"), std::string::npos) << big;
  EXPECT_NE(message("  - {name: a, kind: crop, group: g, mesh: cone.obj, scale: 0.01}\n").find("model a: the mesh is 0.005 m across"), std::string::npos);
  // The triangle budget.
  write(dir / "dense.obj", cone_obj(0.5, 0.2, int(kMaxModelTriangles) + 1));
  const std::string dense = message("  - {name: a, kind: crop, group: g, mesh: dense.obj}\n");
  EXPECT_NE(dense.find("dense.obj has 20001 triangles, more than the budget of 20000"), std::string::npos) << dense;
}

TEST(Catalogue, AWorldMustPlantWhatItsCatalogueHolds) {
  const fs::path dir = test::temp_dir("catalogue_world");
  write(dir / "cone.obj", cone_obj(0.5, 0.2, 12));
  write(dir / "c.yaml", "models:\n  - {name: cone, kind: crop, group: tall, mesh: cone.obj}\n"
                        "  - {name: weedy, kind: weed, group: w, mesh: cone.obj}\n");
  write(dir / "w.yaml", "rows: {count: 3}\nplants: {catalogue: c.yaml, growth_stage: tall}\n"
                        "weeds: {catalogue: c.yaml, density_per_m2: 0.5}\n");
  const fs::path world = dir / "w.yaml";
  const ModelCatalog c = catalogue_for_world(load_world(world), world);
  ASSERT_EQ(c.models.size(), 2u);
  const Field f = generate_field(load_world(world), 3, c);
  EXPECT_GT(f.plants.size(), 10u);
  EXPECT_GT(f.weeds.size(), 0u);
  for (const auto& w : f.weeds) EXPECT_EQ(f.models[std::size_t(w.model)].name, "weedy");
  const auto error = [&](const std::string& set) {
    return test::input_error([&] { catalogue_for_world(load_world(world, {set}), world); });
  };
  EXPECT_NE(error("plants.growth_stage=short").find(world.string() + ": plants.growth_stage: must be a group of the crop models of"), std::string::npos);
  EXPECT_NE(error("plants.growth_stage=short").find("(tall), got short"), std::string::npos);
  EXPECT_NE(error("plants.models=[weedy]").find("plants.models[0]: must name a crop model of"), std::string::npos);
  EXPECT_NE(error("weeds.models=[cone]").find("weeds.models[0]: must name a weed model of"), std::string::npos);
  EXPECT_NE(error("plants.catalogue=nope.yaml").find(world.string() + ": plants.catalogue: no such model catalogue, got nope.yaml"), std::string::npos);
  // Without a catalogue of its own, a stage must be the shipped catalogue's.
  EXPECT_NE(test::input_error([&] { load_world(test::kRepo / "worlds/smoke.yaml", {"plants.growth_stage=tall"}); })
                .find("plants.growth_stage: must be one of young, mature, blooming"),
            std::string::npos);
}

TEST(Catalogue, CropcraftModelsAsCropAndWeed) {
  SKIP_WITHOUT_CROPCRAFT();
  const fs::path dir = test::temp_dir("catalogue_cropcraft");
  const ModelCatalog c = read_catalogue(cropcraft_catalogue(dir));
  ASSERT_EQ(c.models.size(), 2u);
  EXPECT_NEAR(c.models[0].height_m, 0.3497, 1e-3);  // maize_medium.obj: z up, metres
  EXPECT_GT(c.models[0].canopy_radius_m, 0.15);
  EXPECT_LT(c.models[0].core_radius_m, c.models[0].canopy_radius_m);
  EXPECT_EQ(c.models[1].kind, InstanceKind::kWeed);
  EXPECT_NEAR(c.models[1].height_m, 0.0995, 1e-3);
  EXPECT_NO_THROW(check_catalogue_meshes(c));

  write(dir / "w.yaml", "rows: {count: 3, pitch_m: 0.75, plant_spacing_m: 0.3}\n"
                        "plants: {catalogue: catalogue.yaml, growth_stage: v6}\n"
                        "weeds: {catalogue: catalogue.yaml, density_per_m2: 1, min_height_m: 0.05, max_height_m: 0.2}\n"
                        "terrain: {bed_width_m: 0.3}\n");
  const Field f = generate_field(load_world(dir / "w.yaml"), 5, dir / "w.yaml");
  ASSERT_EQ(f.models.size(), 2u);
  EXPECT_GT(f.plants.size(), 50u);
  EXPECT_GT(f.weeds.size(), 5u);
  const nlohmann::json j = field_to_json(f, test::kAssets);
  EXPECT_EQ(j["plants"][0]["mesh"], "maize");
  EXPECT_EQ(j["models"][1]["group"], "polygonum");
  EXPECT_NE(j["models"][0]["catalogue"].get<std::string>().find("catalogue.yaml"), std::string::npos);
  EXPECT_EQ(j["models"][0]["lods"][1], "");  // made at load time
}

TEST(Catalogue, MissingMaterialFilesAreRefusedByName) {
  SKIP_WITHOUT_CROPCRAFT();
  const fs::path dir = test::temp_dir("catalogue_cropcraft_missing");
  const fs::path catalogue = cropcraft_catalogue(dir);
  fs::remove(dir / "maize/maize_leaf.jpg");
  std::string message = test::input_error([&] { check_catalogue_meshes(read_catalogue(catalogue)); });
  EXPECT_NE(message.find("maize_leaf.jpg"), std::string::npos) << message;
  EXPECT_NE(message.find(catalogue.string()), std::string::npos) << message;
  write(dir / "maize/maize_leaf.jpg", "not an image");
  message = test::input_error([&] { check_catalogue_meshes(read_catalogue(catalogue)); });
  EXPECT_NE(message.find("not a PNG or JPEG"), std::string::npos) << message;
  fs::remove(dir / "maize/maize_medium.mtl");
  message = test::input_error([&] { check_catalogue_meshes(read_catalogue(catalogue)); });
  EXPECT_NE(message.find("maize_medium.mtl"), std::string::npos) << message;
}

}  // namespace
}  // namespace lavender::field
