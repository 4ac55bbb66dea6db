// The renderer's own far and distant levels and the back-face test, on the
// CPU (src/render/far_mesh.h): triangle counts, the Cauchy mean-width rule,
// the weeds' mean reach, ring colours, a texture's mean colour.
#include "../../src/render/far_mesh.h"

#include <array>

#include <cmath>

#include <gtest/gtest.h>

#include "../../src/render/vertex.h"
#include "test_scene.h"

namespace lavender::render {
namespace {

// A bush-like coarse mesh: a ring of `n` vertices of radius `r` at z = 0 and
// at z = 0.55 h, and an apex at h, wound outwards, in one colour each ring.
mesh::Mesh dome(int n, float r, float h) {
  mesh::Mesh m;
  for (int ring = 0; ring < 2; ++ring) {
    for (int k = 0; k < n; ++k) {
      const float a = float(2 * M_PI) * float(k) / float(n);
      m.positions.emplace_back(r * std::cos(a), r * std::sin(a), ring == 0 ? 0.0f : 0.55f * h);
      m.colours.emplace_back(ring == 0 ? Eigen::Vector3f(0.2f, 0.4f, 0.1f) : Eigen::Vector3f(0.6f, 0.4f, 0.8f));
    }
  }
  m.positions.emplace_back(0.0f, 0.0f, h);
  m.colours.emplace_back(1.0f, 1.0f, 1.0f);
  const auto un = static_cast<std::uint32_t>(n);
  for (std::uint32_t k = 0; k < un; ++k) {
    const std::uint32_t a = k, b = (k + 1) % un;
    m.indices.insert(m.indices.end(), {a, b, b + un, a, b + un, a + un, a + un, b + un, 2 * un});
  }
  m.source = "dome";
  return m;
}

// The ring of `segments` vertices from index `first`: its perimeter.
double perimeter(const mesh::Mesh& m, int first, int segments) {
  double p = 0;
  for (int k = 0; k < segments; ++k) {
    p += (m.positions[std::size_t(first + k)] - m.positions[std::size_t(first + (k + 1) % segments)]).norm();
  }
  return p;
}

TEST(FarMesh, ThreeTrianglesPerSegment) {
  const mesh::Mesh coarse = dome(24, 0.3f, 0.5f);
  for (int segments : {5, 3}) {
    const mesh::Mesh far = far_mesh(coarse, Reach::kFarthest, segments);
    EXPECT_EQ(far.triangle_count(), std::size_t(3 * segments)) << segments;  // 15 and 9
    EXPECT_EQ(far.positions.size(), std::size_t(2 * segments + 1));         // two rings and the apex
    EXPECT_EQ(far.normals.size(), far.positions.size());
    EXPECT_EQ(far.colours.size(), far.positions.size());
    EXPECT_TRUE(outward_oriented(far)) << segments;
  }
}

TEST(FarMesh, RingsKeepTheBushsMeanWidth) {
  // Cauchy: a convex outline's mean width is its perimeter over pi. A bush of
  // radius 0.3 m is 0.6 m wide whichever way it is seen; the pentagon's
  // circumradius is widened by pi / (5 sin 36 deg) = 1.0690 so that its
  // perimeter over pi is 0.6 m too (unwidened it would be 0.561 m).
  const mesh::Mesh coarse = dome(48, 0.3f, 0.5f);
  const mesh::Mesh far = far_mesh(coarse, Reach::kFarthest, 5);
  EXPECT_NEAR(far.positions[0].head<2>().norm(), 0.3 * 1.0690, 1e-4);
  EXPECT_NEAR(perimeter(far, 0, 5) / M_PI, 0.6, 1e-5);  // base ring
  EXPECT_NEAR(perimeter(far, 5, 5) / M_PI, 0.6, 1e-5);  // the ring at 55 %
  const mesh::Mesh distant = far_mesh(coarse, Reach::kFarthest, 3);
  // A triangle: pi / (3 sin 60 deg) = 1.2092.
  EXPECT_NEAR(distant.positions[0].head<2>().norm(), 0.3 * 1.2092, 1e-4);
  EXPECT_NEAR(perimeter(distant, 0, 3) / M_PI, 0.6, 1e-5);
  // Heights: base, 55 % and the apex, as the coarse mesh's.
  EXPECT_FLOAT_EQ(far.positions[0].z(), 0.0f);
  EXPECT_FLOAT_EQ(far.positions[5].z(), 0.275f);
  EXPECT_FLOAT_EQ(far.positions[10].z(), 0.5f);
}

TEST(FarMesh, WeedsReachTheMeanDistanceAndRingsTakeTheirVerticesColours) {
  // Base vertices 0.3 and 0.1 m from the axis: a weed's base ring reaches
  // their mean, 0.2 m, a bush's the farthest, 0.3 m (both widened).
  mesh::Mesh m;
  m.positions = {{0.3f, 0, 0}, {0, 0.1f, 0}, {-0.3f, 0, 0}, {0, -0.1f, 0}, {0, 0, 0.4f}};
  m.colours = {{0.4f, 0.4f, 0.4f}, {0.2f, 0.2f, 0.2f}, {0.4f, 0.4f, 0.4f}, {0.2f, 0.2f, 0.2f}, {1, 1, 1}};
  m.indices = {0, 1, 4, 1, 2, 4, 2, 3, 4, 3, 0, 4};
  const double widen = M_PI / (5 * std::sin(M_PI / 5));
  const mesh::Mesh weed = far_mesh(m, Reach::kMean, 5), bush = far_mesh(m, Reach::kFarthest, 5);
  EXPECT_NEAR(weed.positions[0].head<2>().norm(), 0.2 * widen, 1e-6);
  EXPECT_NEAR(bush.positions[0].head<2>().norm(), 0.3 * widen, 1e-6);
  // The base ring's colour is its four vertices' mean; no vertex is near
  // 55 %, so that ring takes the base ring's size and colour.
  EXPECT_TRUE(weed.colours[0].isApprox(Eigen::Vector3f(0.3f, 0.3f, 0.3f), 1e-6f));
  EXPECT_TRUE(weed.colours[5].isApprox(weed.colours[0]));
  EXPECT_NEAR(weed.positions[5].head<2>().norm(), 0.2 * widen, 1e-6);
  EXPECT_TRUE(weed.colours[10].isApprox(Eigen::Vector3f(1, 1, 1)));  // the apex's
}

TEST(TextureColours, MeanOfTheDrawnTexelsInLinearLight) {
  using Texel = std::array<std::uint8_t, 4>;
  // Black and white halves average to linear 0.5; the transparent column,
  // red, counts only without a cutoff.
  const auto t = testing::make_texture(3, 2, [](int x, int y) {
    if (x == 2) return Texel{255, 0, 0, 0};
    return (x + y) % 2 == 0 ? Texel{255, 255, 255, 255} : Texel{0, 0, 0, 255};
  });
  EXPECT_TRUE(mean_texture_colour(*t, 0.5f).isApprox(Eigen::Vector3f(0.5f, 0.5f, 0.5f), 1e-6f));
  EXPECT_TRUE(mean_texture_colour(*t, 0.0f).isApprox(Eigen::Vector3f(2.0f / 3, 1.0f / 3, 1.0f / 3), 1e-6f));
  const auto clear = testing::make_texture(1, 1, [](int, int) { return Texel{9, 9, 9, 0}; });
  EXPECT_EQ(mean_texture_colour(*clear, 0.5f), Eigen::Vector3f::Ones());  // nothing drawn
}

TEST(TextureColours, TexturedPartsTakeTheirTexturesMean) {
  using Texel = std::array<std::uint8_t, 4>;
  // Linear (1, 0.5, 0.25) over a grey box: its colours times that, sRGB.
  const auto t = testing::make_texture(1, 1, [](int, int) { return Texel{255, 188, 137, 255}; });
  mesh::Mesh box = *testing::box_mesh(0.2, 0.2, 0.5, {0.5f, 0.5f, 0.5f});
  box.uvs.assign(box.positions.size(), Eigen::Vector2f::Zero());
  const mesh::Mesh textured = *testing::with_texture(box, t, false, /*keep_colours=*/true);
  const mesh::Mesh out = texture_colours(textured);
  EXPECT_TRUE(out.materials.empty() && out.parts.empty() && out.uvs.empty());
  ASSERT_EQ(out.colours.size(), box.colours.size());
  const Eigen::Vector3f mean = mean_texture_colour(*t, 0);
  EXPECT_NEAR(mean.y(), 0.5f, 3e-3f);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(out.colours[0][c], encode_srgb(decode_srgb(0.5f) * mean[c]), 1e-6f) << c;
  // Without a texture: the mesh as it is.
  EXPECT_EQ(texture_colours(box).colours, box.colours);
}

TEST(OutwardOriented, ClosedOutwardMeshesOnly) {
  EXPECT_TRUE(outward_oriented(*testing::box_mesh(0.2, 0.2, 0.5)));
  EXPECT_TRUE(outward_oriented(dome(12, 0.3f, 0.5f)));  // open at the ground: allowed
  mesh::Mesh inward = *testing::box_mesh(0.2, 0.2, 0.5);
  for (std::size_t t = 0; t < inward.indices.size(); t += 3) std::swap(inward.indices[t + 1], inward.indices[t + 2]);
  EXPECT_FALSE(outward_oriented(inward));  // negative volume
  mesh::Mesh twisted = *testing::box_mesh(0.2, 0.2, 0.5);
  std::swap(twisted.indices[1], twisted.indices[2]);  // one triangle of the bottom turned over
  EXPECT_FALSE(outward_oriented(twisted));            // its edges now run the same way as a neighbour's
}

}  // namespace
}  // namespace lavender::render
