// Frames of a shipped world pinned by hash: colour, labels and depth of the
// default camera in tuscania_a, with shadows, and the depth-and-labels
// frame. The hashes were taken before textured materials came in (issue
// #30): untextured meshes must keep drawing exactly as they did. They pin
// one renderer's rounding, Debian 12's llvmpipe at 256 bits: another
// renderer is skipped with a message, not failed. A change in the shipped
// assets or the generator changes them too.
#include <cstdint>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "lavender/field/generator.h"
#include "lavender/render/field_view.h"
#include "lavender/render/renderer.h"

namespace lavender::render {
namespace {

// FNV-1a over a matrix's bytes, as hex.
std::string hash_of(const cv::Mat& m) {
  std::uint64_t h = 14695981039346656037ull;
  for (const std::uint8_t* p = m.datastart; p != m.dataend; ++p) h = (h ^ *p) * 1099511628211ull;
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(h));
  return text;
}

TEST(ShippedFrames, AreTheBytesOfBeforeTextures) {
  const std::filesystem::path root = LAVENDER_SOURCE_DIR;
  const std::filesystem::path world = root / "worlds/tuscania_a.yaml";
  const field::Field field = field::generate_field(field::load_world(world), 1, world);
  const mesh::ModelMeshes meshes = field::load_model_meshes(field.models);
  Context context;
  constexpr const char* kPinned = "llvmpipe (LLVM 15.0.6, 256 bits)";
  if (context.info().renderer != kPinned) {
    GTEST_SKIP() << "the hashes pin " << kPinned << "; this is " << context.info().renderer;
  }
  FieldView field_view(context, field, meshes);
  const field::Corridor& corridor = field.corridors[field.corridors.size() / 2];
  const Lighting light = LightingParams{}.at(0);
  ASSERT_TRUE(light.shadows);
  // Near the start of the corridor and in its middle.
  std::vector<std::string> hashes;
  for (double s : {1.0, corridor.centerline.length() / 2}) {
    const Eigen::Vector2d p = corridor.centerline.point_at(s), t = corridor.centerline.tangent_at(s);
    const Eigen::Isometry3d base = base_pose_on_terrain(field.terrain, {p.x(), p.y(), std::atan2(t.y(), t.x())});
    const RgbdFrame all = field_view.view().render_from_base(base, CameraParams{}, light, 3);
    const RgbdFrame dl =
        field_view.view().render_from_base(base, CameraParams{}, light, 3, RenderOutputs::kDepthLabels);
    for (const cv::Mat* m : {&all.rgb, &all.label, &all.depth_m, &dl.label, &dl.depth_m}) hashes.push_back(hash_of(*m));
  }
  // Colour, labels, depth; the depth-and-labels frame's labels and depth.
  const std::vector<std::string> expected = {
      "eace7a58c108f0bc", "f53a431cc6533612", "bfc229f9f714bb57", "f53a431cc6533612", "bfc229f9f714bb57",
      "8e1ba3d2b16aec19", "43eb15d34e2ab837", "9cde54f609794f78", "43eb15d34e2ab837", "9cde54f609794f78"};
  EXPECT_EQ(hashes, expected);
}

}  // namespace
}  // namespace lavender::render
