// mesh::simplify and the levels load_model_levels makes with it.
#include <cmath>
#include <filesystem>
#include <iostream>

#include <gtest/gtest.h>

#include "lavender/mesh/model_meshes.h"
#include "lavender/mesh/ply.h"
#include "lavender/mesh/simplify.h"
#include "mesh_test_util.h"

namespace fs = std::filesystem;
using lavender::mesh::Mesh;
using lavender::mesh::simplify;

namespace {

// An n x n grid of quads over [0, 1]^2 with height `bump` * a smooth hill,
// its left and right halves two parts of two materials; uvs = (x, y).
Mesh hill(int n, float bump) {
  Mesh m;
  for (int y = 0; y <= n; ++y) {
    for (int x = 0; x <= n; ++x) {
      const float u = static_cast<float>(x) / n, v = static_cast<float>(y) / n;
      m.positions.emplace_back(u, v, bump * std::sin(3.14159f * u) * std::sin(3.14159f * v));
      m.normals.emplace_back(0, 0, 1);
      m.colours.emplace_back(u, v, 0.5f);
      m.uvs.emplace_back(u, v);
    }
  }
  const auto at = [&](int x, int y) { return static_cast<std::uint32_t>(y * (n + 1) + x); };
  for (int half = 0; half < 2; ++half) {
    const auto first = static_cast<std::uint32_t>(m.indices.size());
    for (int y = 0; y < n; ++y) {
      for (int x = half * n / 2; x < (half + 1) * n / 2; ++x) {
        m.indices.insert(m.indices.end(), {at(x, y), at(x + 1, y), at(x + 1, y + 1), at(x, y), at(x + 1, y + 1), at(x, y + 1)});
      }
    }
    m.parts.push_back({first, static_cast<std::uint32_t>(m.indices.size()) - first, half});
    m.materials.push_back({"half " + std::to_string(half), nullptr, false, 0.5f});
  }
  return m;
}

// Every vertex of `out` is one of `in`'s, with its attributes; every index a used vertex.
void expect_vertices_of(const Mesh& out, const Mesh& in) {
  ASSERT_EQ(out.normals.size(), out.positions.size());
  ASSERT_EQ(out.colours.size(), out.positions.size());
  ASSERT_EQ(out.uvs.size(), out.positions.size());
  std::vector<bool> used(out.positions.size());
  for (const auto i : out.indices) {
    ASSERT_LT(i, out.positions.size());
    used[i] = true;
  }
  EXPECT_TRUE(std::all_of(used.begin(), used.end(), [](bool b) { return b; })) << "unused vertices kept";
  for (std::size_t i = 0; i < out.positions.size(); ++i) {
    // The hill's vertices are apart by their uv, which is their x, y.
    const Eigen::Vector2f uv = out.positions[i].head<2>();
    EXPECT_TRUE(out.uvs[i].isApprox(uv)) << i;
    EXPECT_TRUE(out.colours[i].head<2>().isApprox(uv)) << i;
  }
  EXPECT_EQ(out.materials.size(), in.materials.size());
}

}  // namespace

TEST(Simplify, KeepsWithinTheBudgetAndKeepsPartsAndAttributes) {
  const Mesh fine = hill(40, 0.3f);  // 3200 triangles
  for (const std::size_t budget : {500u, 120u, 10u}) {
    SCOPED_TRACE(budget);
    const Mesh out = simplify(fine, budget, 0.0f);  // no error allowed: the budget alone
    EXPECT_LE(out.triangle_count(), budget);
    EXPECT_GT(out.triangle_count(), budget / 2);
    expect_vertices_of(out, fine);
    ASSERT_EQ(out.parts.size(), 2u);
    EXPECT_EQ(out.parts[0].material, 0);
    EXPECT_EQ(out.parts[1].first_index, out.parts[0].index_count);
    EXPECT_EQ(out.parts[0].index_count + out.parts[1].index_count, out.indices.size());
  }
}

TEST(Simplify, GoesAsFarAsTheErrorBoundAllowsWithinTheBudget) {
  const Mesh fine = hill(40, 0.3f);  // 3200 triangles
  // A flat grid loses all but a few triangles even at no error, down to a
  // quarter of the budget: the floor a thin leaf's triangles keep.
  EXPECT_LT(simplify(hill(40, 0.0f), 400, 0.0f).triangle_count(), 101u);
  EXPECT_EQ(simplify(hill(40, 0.0f), 3000, 0.0f).triangle_count(), 750u);
  // On a curved one, a looser bound takes more away; none at all keeps nearly everything.
  const std::size_t tight = simplify(fine, 3200, 0.0005f).triangle_count();
  const std::size_t loose = simplify(fine, 3200, 0.005f).triangle_count();
  EXPECT_LT(loose, tight);
  EXPECT_LT(tight, 3200u);
  EXPECT_GT(simplify(fine, 3200, 0.0f).triangle_count(), 3000u);
  // The budget wins over the bound.
  EXPECT_LE(simplify(fine, loose / 2, 0.005f).triangle_count(), loose / 2);
  std::cout << "[ simplify ] hill of 3200 triangles at 0.5 mm: " << tight << ", at 5 mm: " << loose << "\n";
}

TEST(Simplify, IsDeterministic) {
  const Mesh fine = hill(30, 0.2f);
  const Mesh a = simplify(fine, 200, 0.005f), b = simplify(fine, 200, 0.005f);
  EXPECT_EQ(a.indices, b.indices);
  EXPECT_EQ(a.positions, b.positions);
}

TEST(Simplify, AMeshWithoutPartsStaysWithout) {
  Mesh fine = hill(20, 0.2f);
  fine.parts.clear();
  fine.materials.clear();
  fine.uvs.clear();
  const Mesh out = simplify(fine, 100, 1.0f);
  EXPECT_LE(out.triangle_count(), 100u);
  EXPECT_TRUE(out.parts.empty() && out.uvs.empty());
}

TEST(ModelMeshes, MadeLevelsKeepTheRulesBudgets) {
  const fs::path dir = lavender::mesh::test::temp_dir("made_levels");
  Mesh fine = hill(40, 0.3f);
  fine.parts.clear();
  fine.materials.clear();
  fine.uvs.clear();
  lavender::mesh::write_ply(dir / "fine.ply", fine);
  const auto levels = lavender::mesh::load_model_levels({dir / "fine.ply", "", ""});
  EXPECT_EQ(levels[0]->triangle_count(), 3200u);
  EXPECT_LE(levels[1]->triangle_count(), 500u);
  EXPECT_LE(levels[2]->triangle_count(), 120u);
  EXPECT_GT(levels[2]->triangle_count(), 0u);
}

TEST(Testdata, CropcraftLevelsMadeFromTheFineOneStayTextured) {
  const fs::path file = fs::path(LAVENDER_TESTDATA_DIR) / "cropcraft/polygonum/polygonum_01.obj";
  if (!fs::exists(file)) GTEST_SKIP() << "no test data at " << file;
  const auto levels = lavender::mesh::load_model_levels({file, "", ""});
  std::cout << "[ levels   ] polygonum: " << levels[0]->triangle_count() << ", " << levels[1]->triangle_count() << ", "
            << levels[2]->triangle_count() << " triangles\n";
  EXPECT_LE(levels[1]->triangle_count(), 500u);
  EXPECT_LE(levels[2]->triangle_count(), 120u);
  for (const auto& level : levels) {
    EXPECT_TRUE(level->textured());
    EXPECT_EQ(level->uvs.size(), level->positions.size());
    EXPECT_EQ(level->materials[0].base_colour, levels[0]->materials[0].base_colour);
  }
}
