#include <filesystem>
#include <fstream>
#include <iostream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "lavender/common/error.h"
#include "lavender/field/catalogue.h"
#include "lavender/mesh/mesh.h"
#include "lavender/mesh/model_meshes.h"
#include "lavender/mesh/ply.h"
#include "mesh_test_util.h"

namespace fs = std::filesystem;
using lavender::InputError;
using lavender::mesh::load_mesh;
using lavender::mesh::Mesh;

namespace {

const fs::path kAssets = fs::path(LAVENDER_SOURCE_DIR) / "assets";

using lavender::mesh::test::temp_dir;

bool is_mesh_file(const fs::path& p) {
  const std::string ext = p.extension().string();
  return ext == ".ply" || ext == ".obj" || ext == ".dae" || ext == ".stl" || ext == ".gltf" || ext == ".glb";
}

}  // namespace

TEST(Ply, RoundTripsThroughAssimp) {
  Mesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  m.colours = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0.5f, 0.5f, 0.5f}};
  m.indices = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
  const fs::path file = temp_dir("ply") / "tetra.ply";
  lavender::mesh::write_ply(file, m, "test");
  const Mesh back = load_mesh(file);
  EXPECT_EQ(back.triangle_count(), 4u);
  ASSERT_EQ(back.positions.size(), 4u);  // joined vertices: none duplicated
  ASSERT_EQ(back.colours.size(), 4u);
  ASSERT_EQ(back.normals.size(), 4u);
  // Assimp may reorder vertices; match each by position. Colours pass
  // through 8 bits, so they agree within half a step.
  for (std::size_t i = 0; i < 4; ++i) {
    std::size_t j = 0;
    while (j < 4 && (back.positions[j] - m.positions[i]).norm() > 0) ++j;
    ASSERT_LT(j, 4u) << "vertex " << i << " lost";
    EXPECT_LT((back.colours[j] - m.colours[i]).cwiseAbs().maxCoeff(), 0.5f / 255 + 1e-6f);
    EXPECT_NEAR(back.normals[j].norm(), 1.0f, 1e-5f);
  }
  EXPECT_TRUE(back.bounds().isApprox(Eigen::AlignedBox3f(Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(1, 1, 1))));
}

TEST(LoadMesh, ScalesPositions) {
  Mesh m;
  m.positions = {{0, 0, 0}, {1000, 0, 0}, {0, 1000, 0}};
  m.indices = {0, 1, 2};
  const fs::path file = temp_dir("scale") / "mm.ply";
  lavender::mesh::write_ply(file, m);
  lavender::mesh::LoadOptions options;
  options.scale = 0.001f;
  EXPECT_FLOAT_EQ(load_mesh(file, options).bounds().max().x(), 1.0f);
}

TEST(LoadMesh, BadFilesAreInputErrorsNamingTheFile) {
  const fs::path dir = temp_dir("bad");
  std::ofstream(dir / "garbage.ply") << "ply\nthis is not a mesh\n";
  std::ofstream(dir / "empty.obj") << "# no faces\nv 0 0 0\n";
  for (const char* name : {"missing.ply", "garbage.ply", "empty.obj"}) {
    SCOPED_TRACE(name);
    EXPECT_THROW(
        try { load_mesh(dir / name); } catch (const InputError& e) {
          EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
          throw;
        },
        InputError);
  }
}

TEST(ModelMeshes, LevelsLoadFromTheirPathsAndAnEmptyPathIsMadeFromTheFinerLevel) {
  const fs::path dir = temp_dir("levels");
  Mesh fine, coarse;
  fine.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
  fine.indices = {0, 1, 2, 1, 3, 2};
  coarse.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  coarse.indices = {0, 1, 2};
  lavender::mesh::write_ply(dir / "fine.ply", fine);
  lavender::mesh::write_ply(dir / "coarse.ply", coarse);
  const auto levels = lavender::mesh::load_model_levels({dir / "fine.ply", "", dir / "coarse.ply"});
  ASSERT_TRUE(levels[0] && levels[2]);
  EXPECT_EQ(levels[0]->triangle_count(), 2u);
  EXPECT_EQ(levels[1], levels[0]);  // within the medium budget already: the fine level, shared
  EXPECT_EQ(levels[2]->triangle_count(), 1u);
  EXPECT_THROW(lavender::mesh::load_model_levels({dir / "missing.ply", "", ""}), InputError);
  EXPECT_THROW(lavender::mesh::load_model_levels({"", dir / "fine.ply", ""}), InputError);  // fine is required
}

TEST(LoadMesh, EmptyFileOrFolderSaysSo) {
  const fs::path dir = temp_dir("empty");
  std::ofstream(dir / "zero.ply").close();
  const auto message = [](const fs::path& file) {
    try {
      load_mesh(file);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(message(dir / "zero.ply"), (dir / "zero.ply").string() + ": the file is empty");
  EXPECT_EQ(message(dir), dir.string() + ": is a folder, not a mesh file");
}

// Layouts that assimp's PLY importer would follow out of bounds (found by
// tests/fuzz/): each must be an InputError naming the file and the problem.
TEST(LoadMesh, MalformedPlyLayoutsAreInputErrors) {
  const fs::path dir = temp_dir("ply_layout");
  const std::string header = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                             "property float z\n";
  const std::string faces = "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  const std::string vertices = "0 0 0\n1 0 0\n0 1 0\n";
  const std::pair<const char*, std::string> cases[] = {
      {"element 'vertex' declared twice", header + "element vertex 3\nproperty float x\n" + faces + vertices + "3 0 1 2\n"},
      {"vertex index 3 outside 0..2", header + faces + vertices + "3 0 1 3\n"},
      {"the file ends before it", header + faces + vertices},
      {"too few values", header + faces + "0 0\n1 0 0\n0 1 0\n3 0 1 2\n"},
      // assimp would end the body at the NUL and leak (found by tests/fuzz/).
      {"a NUL byte in the ascii body", header + faces + "0 0" + std::string(1, '\0') + "x 0\n1 0 0\n0 1 0\n3 0 1 2\n"},
      // strtoll clamps a count past long long's range, and the cast back was undefined (found by tests/fuzz/).
      {"99999999999999999999 is out of the range of its integer type", header + faces + vertices + "99999999999999999999 0 1 2\n"},
      {"256 is out of the range of its integer type", header + faces + vertices + "256 0 1 2\n"},
      {"-1 is out of the range of its integer type", header + faces + vertices + "-1 0 1 2\n"},
      {"face needs exactly one vertex_indices list", header + "element face 1\nproperty uchar flags\nend_header\n" + vertices + "1\n"},
      {"the file ends inside it", "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
                                  "property float y\nproperty float z\nend_header\n" + std::string(20, '\0')},
  };
  for (const auto& [why, text] : cases) {
    SCOPED_TRACE(why);
    const fs::path file = dir / "bad.ply";
    std::ofstream(file, std::ios::binary | std::ios::trunc) << text;
    try {
      load_mesh(file);
      ADD_FAILURE() << "loaded";
    } catch (const InputError& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find(file.string()), std::string::npos) << message;
      EXPECT_NE(message.find(why), std::string::npos) << message;
    }
  }
  std::ofstream(dir / "good.ply", std::ios::trunc) << header + faces + vertices + "3 0 1 2\n";
  EXPECT_EQ(load_mesh(dir / "good.ply").triangle_count(), 1u);
}

// A vertex line cut short by a NUL byte leaves faces that assimp's
// FindDegenerates empties; its Triangulate used to abort the process on
// them (found by tests/fuzz/, corpus/mesh/found_degenerate_face.ply).
TEST(LoadMesh, FacesLeftWithNoDistinctVertexAreInputErrors) {
  const fs::path dir = temp_dir("ply_degenerate");
  const std::string text = std::string("ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                                       "property float z\nelement face 4\nproperty list uchar int vertex_indices\n"
                                       "end_header\n0 0") +
                           '\0' + " 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n4 1 2 3 0\n";
  std::ofstream(dir / "nul.ply", std::ios::binary | std::ios::trunc) << text;
  try {
    load_mesh(dir / "nul.ply");  // loading is fine too, if assimp reads it whole; aborting is not
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find((dir / "nul.ply").string()), std::string::npos) << e.what();
  }
  // The fuzzer's own input, byte for byte: its NUL byte is now refused
  // before assimp reads it (a later finding leaked on the same NUL).
  const fs::path found = fs::path(LAVENDER_SOURCE_DIR) / "tests/fuzz/corpus/mesh/found_degenerate_face.ply";
  EXPECT_THAT([&] { load_mesh(found); },
              ::testing::ThrowsMessage<InputError>(::testing::HasSubstr("a NUL byte in the ascii body")));
}

// Indices assimp's OBJ importer rejects only after leaking (found by tests/fuzz/).
TEST(LoadMesh, ObjIndicesOutOfRangeAreInputErrors) {
  const fs::path dir = temp_dir("obj_indices");
  const std::string vertices = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\n";
  const std::pair<const char*, std::string> cases[] = {
      {"OBJ line 5: vertex index 4 but the file has 3", vertices + "f 1 2 4\n"},
      {"OBJ line 5: normal index 2 but the file has 1", vertices + "f 1//1 2//1 3//2\n"},
      {"OBJ line 5: vertex index -4 before the first vertex", vertices + "f -1 -2 -4\n"},
      {"OBJ line 5: vertex index 0", vertices + "f 0 1 2\n"},
      {"OBJ line 5: vertex index -99999999999999999999999 before the first vertex",
       vertices + "f 1 -99999999999999999999999 2\n"},
      {"OBJ line 7: a line element needs two vertices at least", vertices + "f 1 2 3\ng sides\nl 1\n"},
      {"OBJ line 7: a line element needs two vertices at least", vertices + "f 1 2 3\ng sides\nl1 1\n"},
      {"OBJ line 5: vertex index 9 but the file has 3", vertices + "f1 2 9\n"},
      {"OBJ line 6: a line element needs two vertices at least", vertices + "f 1 2 3\nl 1 x\n"},
      {"OBJ line 6: a NUL byte (an OBJ file is text)", vertices + "f 1 2 3\n" + std::string(3, '\0') + "l 1 2\n"},
      // assimp counts ".5" as no number: two coordinates, and it throws.
      {"OBJ line 5: a vertex needs 3, 4, 6 or 7 finite numbers", vertices + "v .5 1 1\nf 1 2 3\ng s\nf -1 -2 -3\n"},
      {"OBJ line 5: a vertex needs 3, 4, 6 or 7", vertices + "v 1 1\nf 1 2 3\n"},
      {"OBJ line 5: a vertex needs 3, 4, 6 or 7", vertices + "v 1 nan 1\nf 1 2 3\n"},
      {"OBJ line 5: a texture coordinate needs 2 or 3", vertices + "vt 0.5\nf 1/1 2/1 3/1\n"},
  };
  for (const auto& [why, text] : cases) {
    SCOPED_TRACE(why);
    const fs::path file = dir / "bad.obj";
    std::ofstream(file, std::ios::trunc) << text;
    try {
      load_mesh(file);
      ADD_FAILURE() << "loaded";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(file.string() + ": " + why), std::string::npos) << e.what();
    }
  }
  std::ofstream(dir / "good.obj", std::ios::trunc)
      << vertices + "v 1 1 0 1 # a comment\nv -1e-3 +1 0 0.5 0.5 0.5\nvt 0 1\nf 1/1/1 -2//1 3//-1\n";
  EXPECT_EQ(load_mesh(dir / "good.obj").triangle_count(), 1u);
}

TEST(Assets, EveryMeshLoadsWithinItsTriangleBudget) {
  int files = 0;
  for (const auto& entry : fs::recursive_directory_iterator(kAssets)) {
    if (!entry.is_regular_file() || !is_mesh_file(entry.path())) continue;
    SCOPED_TRACE(entry.path().string());
    const Mesh m = load_mesh(entry.path());
    ++files;
    EXPECT_GT(m.triangle_count(), 0u);
    EXPECT_EQ(m.colours.size(), m.positions.size());
    // The level-of-detail budgets, by the file's _lodN suffix.
    const std::string stem = entry.path().stem().string();
    constexpr std::size_t kBudget[3] = {2000, 500, 120};
    for (int lod = 0; lod < 3; ++lod) {
      if (stem.ends_with("_lod" + std::to_string(lod))) {
        EXPECT_LE(m.triangle_count(), kBudget[lod]);
      }
    }
  }
  EXPECT_GE(files, 39);  // 13 plant and weed models x 3 LODs, and whatever others add
}

TEST(Assets, ManifestMatchesTheMeshes) {
  const auto catalog = lavender::field::read_catalogue(kAssets / "plants/models.yaml");
  ASSERT_GE(catalog.models.size(), 13u);
  for (const auto& model : catalog.models) {
    SCOPED_TRACE(model.name);
    const Mesh fine = load_mesh(model.lods[0], model.load);
    float radius = 0;
    for (const auto& p : fine.positions) radius = std::max(radius, p.head<2>().norm());
    // The manifest rounds to 0.1 mm.
    EXPECT_NEAR(fine.bounds().max().z(), model.height_m, 1e-4);
    EXPECT_NEAR(radius, model.canopy_radius_m, 1e-4);
    EXPECT_NEAR(fine.bounds().min().z(), 0.0, 1e-6);  // stands on its base
    EXPECT_LT(model.core_radius_m, model.canopy_radius_m);
    // Coarser levels stay within the fine one's outline (5 % slack for their thicker spikes).
    for (int lod = 1; lod < 3; ++lod) {
      if (model.lods[lod].empty()) continue;  // made from the fine level
      const Mesh m = load_mesh(model.lods[lod], model.load);
      EXPECT_LT(m.triangle_count(), fine.triangle_count());
      EXPECT_LE(m.bounds().max().z(), model.height_m * 1.05);
    }
  }
}

TEST(Testdata, RealObjAndColladaFilesLoad) {
  const fs::path data(LAVENDER_TESTDATA_DIR);
  if (!fs::exists(data)) GTEST_SKIP() << "no test data at " << data << ": skipping the real OBJ and Collada files";
  const fs::path files[] = {data / "cropcraft/maize/maize_medium.obj", data / "cropcraft/polygonum/polygonum_01.obj",
                            data / "husky-description-meshes/base_link.dae", data / "husky-description-meshes/wheel.dae"};
  for (const auto& file : files) {
    SCOPED_TRACE(file.string());
    if (!fs::exists(file)) {
      ADD_FAILURE() << "expected test file missing";
      continue;
    }
    const Mesh m = load_mesh(file);
    const Eigen::Vector3f size = m.bounds().sizes();
    std::cout << "[ mesh     ] " << file.lexically_relative(data).string() << ": " << m.triangle_count() << " triangles, "
              << m.positions.size() << " vertices, size " << size.x() << " x " << size.y() << " x " << size.z() << "\n";
    EXPECT_GT(m.triangle_count(), 0u);
    EXPECT_EQ(m.normals.size(), m.positions.size());
    EXPECT_LT(size.maxCoeff(), 5.0f);  // metres: a plant or a robot part, so unit scaling happened
  }
  // The Husky's body is z-up in its Z_UP file: 0.81 m long, 0.57 m wide, 0.23 m tall
  // (assimp would otherwise rotate it to y-up).
  const Eigen::Vector3f body = load_mesh(data / "husky-description-meshes/base_link.dae").bounds().sizes();
  EXPECT_LT(body.z(), body.y());
}
