// What a Scene holds on the CPU (src/render/scene_tables.h): five levels per
// model, labels and culling, placed instances, the baked batches in level
// order, and the errors of malformed input.
#include "../../src/render/scene_tables.h"

#include <array>
#include <cmath>

#include <gtest/gtest.h>

#include "lavender/common/error.h"
#include "lavender/perception/labels.h"
#include "test_scene.h"

namespace lavender::render {
namespace {

struct TwoModels {
  field::Field field = testing::flat_field(-2, 2, -2, 2, 0.5);
  mesh::ModelMeshes meshes;
  TwoModels() {
    const auto bush_box = testing::box_mesh(0.2, 0.2, 0.8), weed_box = testing::box_mesh(0.1, 0.1, 0.2);
    const int bush = testing::add_model(field, meshes, field::InstanceKind::kLavender, {bush_box, nullptr, nullptr});
    const int weed = testing::add_model(field, meshes, field::InstanceKind::kWeed,
                                        {weed_box, weed_box, testing::box_mesh(0.1, 0.1, 0.1)});
    field.plants.push_back(testing::instance(field::InstanceKind::kLavender, bush, {1, 0, 0}));
    field.plants.push_back(testing::instance(field::InstanceKind::kLavender, bush, {0, 1, 0.1}, M_PI / 2, 2.0));
    field.weeds.push_back(testing::instance(field::InstanceKind::kWeed, weed, {-1, 0, 0}));
  }
};

TEST(SceneTables, FiveLevelsPerModelWithTheirLabelsAndCulling) {
  const TwoModels s;
  const SceneTables t = build_scene_tables(s.field, s.meshes);
  ASSERT_EQ(t.models.size(), 2u);
  // The bush: one mesh for the fine, medium and coarse levels, two lathes.
  const ModelTable& bush = t.models[0];
  EXPECT_EQ(bush.mesh[1], bush.mesh[0]);
  EXPECT_EQ(bush.mesh[2], bush.mesh[0]);
  EXPECT_EQ(t.meshes[std::size_t(bush.mesh[3])].triangles, 15);
  EXPECT_EQ(t.meshes[std::size_t(bush.mesh[4])].triangles, 9);
  // The weed: three meshes of its own and its lathes; with the bush's three, 8.
  EXPECT_EQ(t.meshes.size(), 8u);
  EXPECT_EQ(bush.label, std::uint32_t(perception::Label::kLavender));
  EXPECT_EQ(t.models[1].label, std::uint32_t(perception::Label::kWeed));
  // A closed lavender box skips back faces; a weed's own meshes never do
  // (blades are single-sided), its lathes do.
  EXPECT_TRUE(t.meshes[std::size_t(bush.mesh[0])].cull);
  EXPECT_FALSE(t.meshes[std::size_t(t.models[1].mesh[0])].cull);
  EXPECT_TRUE(t.meshes[std::size_t(t.models[1].mesh[3])].cull);
  // Colours are decoded from sRGB: 0.5 -> 0.214.
  EXPECT_NEAR(t.meshes[0].geometry.vertices[0].colour[0], 0.2140, 1e-4);
}

TEST(SceneTables, InstancesArePlacedWithBoundingSpheres) {
  const TwoModels s;
  const SceneTables t = build_scene_tables(s.field, s.meshes);
  ASSERT_EQ(t.instances.size(), 3u);  // plants, then weeds
  // The box's centre is 0.4 m up, its corners sqrt(0.2^2 + 0.2^2 + 0.4^2) = 0.490 m away.
  EXPECT_TRUE(t.instances[0].centre.isApprox(Eigen::Vector3d(1, 0, 0.4), 1e-6));  // float meshes
  EXPECT_NEAR(t.instances[0].radius, 0.4899, 1e-4);
  // Turned and scaled 2: the centre 0.8 m above its base, the sphere twice as large.
  EXPECT_TRUE(t.instances[1].centre.isApprox(Eigen::Vector3d(0, 1, 0.9), 1e-6));
  EXPECT_NEAR(t.instances[1].radius, 0.9798, 1e-4);
  EXPECT_NEAR(t.instances[1].data.cos_sin[0], 0.0, 1e-7);
  EXPECT_NEAR(t.instances[1].data.cos_sin[1], 1.0, 1e-7);
  EXPECT_EQ(t.instances[1].data.position_scale[3], 2.0f);
  EXPECT_EQ(t.instances[2].model, 1);
}

TEST(SceneTables, BakedBatchesComeInLevelOrderWithOneRangePerInstance) {
  const TwoModels s;
  const SceneTables t = build_scene_tables(s.field, s.meshes);
  // Per baked level one batch of lavender and one of weeds: six, level by level.
  ASSERT_EQ(t.baked.batches.size(), 6u);
  for (std::size_t b = 0; b < 6; ++b) EXPECT_EQ(t.baked.batches[b].level, kFirstBakedLevel + int(b / 2)) << b;
  EXPECT_FALSE(t.baked.batches[1].cull);  // the weed's own coarse mesh
  ASSERT_EQ(t.baked.spans.size(), 3u);
  ASSERT_EQ(t.baked.ranges.size(), 9u);  // one part each, at three levels
  for (const auto& levels : t.baked.spans) {
    for (const RangeSpan& span : levels) EXPECT_EQ(span.count, 1u);
  }
  // The two bushes share their coarse batch, one after the other.
  const BakedRange& first = t.baked.ranges[t.baked.spans[0][0].first];
  const BakedRange& second = t.baked.ranges[t.baked.spans[1][0].first];
  EXPECT_EQ(first.batch, second.batch);
  EXPECT_EQ(first.count, 36);
  EXPECT_EQ(second.offset, first.offset + 36 * sizeof(std::uint32_t));
  // Baked vertices are in the world: the second bush's coarse box (after the
  // first's 24 vertices) has its corner (-0.2, -0.2, 0) scaled 2, turned 90
  // deg and moved to (0, 1, 0.1): (0.4, 0.6, 0.1).
  const Vertex& corner = t.baked.geometry.vertices[24];
  EXPECT_NEAR(corner.position[0], 0.4f, 1e-6);
  EXPECT_NEAR(corner.position[1], 0.6f, 1e-6);
  EXPECT_NEAR(corner.position[2], 0.1f, 1e-6);
  // The last vertex is the weed's distant lathe's apex, over its base at (-1, 0), 0.1 m up.
  const Vertex& apex = t.baked.geometry.vertices.back();
  EXPECT_NEAR(apex.position[0], -1.0f, 1e-6);
  EXPECT_NEAR(apex.position[1], 0.0f, 1e-6);
  EXPECT_NEAR(apex.position[2], 0.1f, 1e-6);
  std::size_t indices = 0;
  for (const BakedRange& r : t.baked.ranges) indices += std::size_t(r.count);
  EXPECT_EQ(indices, t.baked.geometry.indices.size());
}

TEST(SceneTables, TexturedMeshesHaveAPartPerMaterialAndBatchesPerLook) {
  using Texel = std::array<std::uint8_t, 4>;
  const auto leaf = testing::make_texture(2, 2, [](int x, int) { return Texel{0, 200, 0, std::uint8_t(x * 255)}; });
  // A box whose first two faces are cut-outs, the next two textured, the
  // rest vertex colours; two models share the texture.
  auto box = std::make_shared<mesh::Mesh>(*testing::box_mesh(0.2, 0.2, 0.8));
  box->uvs.assign(box->positions.size(), Eigen::Vector2f(0.25f, 0.75f));
  mesh::Material cut, solid;
  cut.base_colour = solid.base_colour = leaf;
  cut.alpha_test = true;
  cut.alpha_cutoff = 0.4f;
  box->materials = {cut, solid};
  box->parts = {{0, 12, 0}, {12, 12, 1}, {24, 12, -1}};
  field::Field field = testing::flat_field(-2, 2, -2, 2, 0.5);
  mesh::ModelMeshes meshes;
  for (auto kind : {field::InstanceKind::kLavender, field::InstanceKind::kWeed}) {
    const int m = testing::add_model(field, meshes, kind, {box, nullptr, nullptr});
    (kind == field::InstanceKind::kWeed ? field.weeds : field.plants).push_back(testing::instance(kind, m, {0, 0, 0}));
  }
  const SceneTables t = build_scene_tables(field, meshes);
  ASSERT_EQ(t.textures.size(), 1u);
  const MeshTable& bush = t.meshes[std::size_t(t.models[0].mesh[0])];
  ASSERT_EQ(bush.parts.size(), 3u);
  EXPECT_EQ(bush.parts[0].look, (Look{PartStyle::kCutout, 0, 0.4f}));
  EXPECT_EQ(bush.parts[1].look, (Look{PartStyle::kTextured, 0, 0.0f}));
  EXPECT_EQ(bush.parts[2].look, Look{});
  EXPECT_EQ(bush.parts[2].offset, 24 * sizeof(std::uint32_t));
  EXPECT_EQ(bush.parts[2].count, 12);
  EXPECT_FALSE(bush.cull);  // closed and outward, but its cut-outs show its inside
  // The lathes are vertex colours only.
  EXPECT_EQ(t.meshes[std::size_t(t.models[0].mesh[3])].parts.size(), 1u);
  EXPECT_EQ(t.meshes[std::size_t(t.models[0].mesh[3])].parts[0].look, Look{});
  // Coarse: three looks for each of two labels; far and distant: one each.
  ASSERT_EQ(t.baked.batches.size(), 6u + 2u + 2u);
  EXPECT_EQ(t.baked.spans[0][0].count, 3u);
  EXPECT_EQ(t.baked.spans[0][1].count, 1u);
  const BakedRange& cut_range = t.baked.ranges[t.baked.spans[0][0].first];
  EXPECT_EQ(t.baked.batches[std::size_t(cut_range.batch)].look.style, PartStyle::kCutout);
  EXPECT_EQ(cut_range.count, 12);
  // Baked vertices carry their uvs: the bush's coarse box first, the weed's
  // distant lathe (none) last.
  EXPECT_EQ(t.baked.geometry.vertices.front().uv[1], 0.75f);
  EXPECT_EQ(t.baked.geometry.vertices.back().uv[1], 0.0f);
}

TEST(SceneTables, MalformedInputIsAnInputError) {
  TwoModels s;
  mesh::ModelMeshes fewer = s.meshes;
  fewer.pop_back();
  EXPECT_THROW(build_scene_tables(s.field, fewer), InputError);
  mesh::ModelMeshes no_fine = s.meshes;
  no_fine[0][0] = nullptr;
  EXPECT_THROW(build_scene_tables(s.field, no_fine), InputError);
  auto broken = std::make_shared<mesh::Mesh>(*testing::box_mesh(0.1, 0.1, 0.1));
  broken->indices.back() = 999;
  mesh::ModelMeshes bad_index = s.meshes;
  bad_index[1][2] = broken;
  EXPECT_THROW(build_scene_tables(s.field, bad_index), InputError);
  field::Field stray = s.field;
  stray.weeds.push_back(testing::instance(field::InstanceKind::kWeed, 7, {0, 0, 0}));
  EXPECT_THROW(build_scene_tables(stray, s.meshes), InputError);
}

}  // namespace
}  // namespace lavender::render
