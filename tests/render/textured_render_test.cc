// Textured materials in the renderer (issue #30), on a real EGL context:
// textures the right way up, cut-outs see-through in colour, labels, depth
// and shadows, labels by the model's kind, mipmaps averaging in linear
// light, far plants keeping their texture's hue, and the same bytes twice.
#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "lavender/common/error.h"
#include "lavender/perception/labels.h"
#include "lavender/render/renderer.h"
#include "test_scene.h"

namespace lavender::render {
namespace {

using perception::Label;
using testing::add_model;
using testing::facing_quad;
using testing::flat_field;
using testing::instance;
using testing::make_texture;
using testing::Rig;
using testing::with_texture;
using Texel = std::array<std::uint8_t, 4>;

constexpr int kLavender = static_cast<int>(Label::kLavender);
constexpr int kWeed = static_cast<int>(Label::kWeed);

// The optical axis level, 0.55 m up, 0.4 m ahead of the base at the origin.
CameraParams level_camera() {
  CameraParams c;
  c.mount.pitch_deg = 0;
  return c;
}
constexpr double kCameraX = 0.4, kCameraZ = 0.55;

// The pixel (column, row) of a world point seen by level_camera().
cv::Point pixel_of(double x, double y, double z) {
  const Intrinsics k = intrinsics(level_camera());
  const double d = x - kCameraX;
  return {int(std::floor(k.cx - k.fx * y / d)), int(std::floor(k.cy - k.fy * (z - kCameraZ) / d))};
}

Lighting unshadowed() {
  LightingParams p;
  p.shadows = false;
  return p.at(0);
}

RgbdFrame render_level(View& view, const Lighting& light, RenderOutputs outputs = RenderOutputs::kAll) {
  return view.render_from_base(Eigen::Isometry3d::Identity(), level_camera(), light, 1, outputs);
}

bool same(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && std::equal(a.datastart, a.dataend, b.datastart);
}

cv::Vec3b rgb_at(const RgbdFrame& f, cv::Point p) { return f.rgb.at<cv::Vec3b>(p); }
int label_at(const RgbdFrame& f, cv::Point p) { return f.label.at<std::uint8_t>(p); }

// Mostly the given channel: at least twice either other one.
bool mostly(cv::Vec3b c, int channel) {
  return c[channel] > 2 * c[(channel + 1) % 3] && c[channel] > 2 * c[(channel + 2) % 3];
}

// A facing quad 1 m wide and 1.1 m tall: its middle at the camera's height.
struct QuadScene {
  field::Field field = flat_field();
  mesh::ModelMeshes meshes;
  int add(field::InstanceKind kind, std::shared_ptr<const mesh::Texture> texture, bool alpha_test) {
    const auto quad = with_texture(facing_quad(0.5, 1.1), std::move(texture), alpha_test);
    return add_model(field, meshes, kind, {quad, nullptr, nullptr});
  }
  void place(field::InstanceKind kind, int model, double x, double y = 0) {
    (kind == field::InstanceKind::kWeed ? field.weeds : field.plants).push_back(instance(kind, model, {x, y, 0}));
  }
};

TEST(TexturedRender, TheTextureLandsTheRightWayUp) {
  // Top half red, its left quarter green; bottom half blue.
  const auto texture = make_texture(64, 64, [](int x, int y) {
    if (y >= 32) return Texel{0, 0, 255, 255};
    return x < 16 ? Texel{0, 255, 0, 255} : Texel{255, 0, 0, 255};
  });
  QuadScene s;
  s.place(field::InstanceKind::kLavender, s.add(field::InstanceKind::kLavender, texture, false), 2.4);
  Rig rig(s.field, s.meshes);
  const RgbdFrame f = render_level(rig.view, unshadowed());
  // The quad's y from 0.5 (left) to -0.5, z from 1.1 (top) to 0.
  EXPECT_TRUE(mostly(rgb_at(f, pixel_of(2.4, 0.38, 0.8)), 1)) << rgb_at(f, pixel_of(2.4, 0.38, 0.8));
  EXPECT_TRUE(mostly(rgb_at(f, pixel_of(2.4, -0.1, 0.8)), 0)) << rgb_at(f, pixel_of(2.4, -0.1, 0.8));
  EXPECT_TRUE(mostly(rgb_at(f, pixel_of(2.4, 0.38, 0.3)), 2)) << rgb_at(f, pixel_of(2.4, 0.38, 0.3));
  EXPECT_TRUE(mostly(rgb_at(f, pixel_of(2.4, -0.1, 0.3)), 2)) << rgb_at(f, pixel_of(2.4, -0.1, 0.3));
  EXPECT_EQ(label_at(f, pixel_of(2.4, 0.38, 0.8)), kLavender);
}

TEST(TexturedRender, LabelsAreTheModelsKindWhateverTheTexture) {
  const auto green = make_texture(8, 8, [](int, int) { return Texel{40, 200, 40, 255}; });
  const auto leafy = make_texture(8, 8, [](int x, int) { return Texel{40, 200, 40, std::uint8_t(x < 4 ? 0 : 255)}; });
  QuadScene s;
  s.place(field::InstanceKind::kLavender, s.add(field::InstanceKind::kLavender, green, false), 3.4, 1.0);
  s.place(field::InstanceKind::kWeed, s.add(field::InstanceKind::kWeed, green, false), 3.4, 0.0);
  s.place(field::InstanceKind::kWeed, s.add(field::InstanceKind::kWeed, leafy, true), 3.4, -1.0);
  Rig rig(s.field, s.meshes);
  const RgbdFrame f = render_level(rig.view, unshadowed());
  EXPECT_EQ(label_at(f, pixel_of(3.4, 1.0, 0.5)), kLavender);
  EXPECT_EQ(label_at(f, pixel_of(3.4, 0.0, 0.5)), kWeed);
  EXPECT_EQ(label_at(f, pixel_of(3.4, -1.3, 0.5)), kWeed);  // its opaque half
}

// A leaf whose left half is transparent, instanced (2 m) and baked (5 m):
// through that half colour, labels and depth are those of the frame
// without it, byte for byte; the other half is the leaf, at its depth.
TEST(TexturedRender, CutOutsShowTheGroundInColourLabelsAndDepth) {
  const auto leaf = make_texture(32, 32, [](int x, int) { return Texel{30, 180, 30, std::uint8_t(x < 16 ? 0 : 255)}; });
  for (double d : {2.0, 5.0}) {
    QuadScene s;
    const field::Field empty = s.field;
    s.place(field::InstanceKind::kWeed, s.add(field::InstanceKind::kWeed, leaf, true), kCameraX + d);
    Context context;
    const Scene with(context, s.field, s.meshes), without(context, empty, {});
    View leaf_view(with), ground_view(without);
    const RgbdFrame f = render_level(leaf_view, unshadowed()), ground = render_level(ground_view, unshadowed());
    const cv::Point top_left = pixel_of(kCameraX + d, 0.45, 1.0), bottom_right = pixel_of(kCameraX + d, -0.45, 0.1);
    const int mid = (top_left.x + bottom_right.x) / 2;
    int seen_through = 0, leaf_pixels = 0;
    for (int v = top_left.y; v <= bottom_right.y; ++v) {
      for (int u = top_left.x; u <= bottom_right.x; ++u) {
        if (std::abs(u - mid) <= 1) continue;  // the texels' edge, filtered
        const cv::Point p(u, v);
        if (u < mid) {
          ++seen_through;
          EXPECT_EQ(rgb_at(f, p), rgb_at(ground, p)) << d << " " << p;
          EXPECT_EQ(label_at(f, p), label_at(ground, p)) << d << " " << p;
          EXPECT_EQ(f.depth_m.at<float>(p), ground.depth_m.at<float>(p)) << d << " " << p;
        } else {
          ++leaf_pixels;
          EXPECT_EQ(label_at(f, p), kWeed) << d << " " << p;
          EXPECT_NEAR(f.depth_m.at<float>(p), d, 1e-3) << d << " " << p;
        }
      }
    }
    EXPECT_GT(seen_through, 100) << d;
    EXPECT_GT(leaf_pixels, 100) << d;
    const int expected_level = d < 3 ? 1 : 2;
    EXPECT_EQ(leaf_view.last_stats().instances_per_level[std::size_t(expected_level)], 1) << d;
  }
}

// A canopy 1.5 m up, out of view, casts its shadow on the ground ahead:
// opaque, the shadow is whole; with a checker of transparent cells, about
// half the shadowed ground is lit again.
TEST(TexturedRender, ShadowsOfCutOutsHaveHoles) {
  const auto opaque = make_texture(64, 64, [](int, int) { return Texel{30, 160, 30, 255}; });
  const auto checker = make_texture(64, 64, [](int x, int y) {
    return Texel{30, 160, 30, std::uint8_t((x / 16 + y / 16) % 2 == 0 ? 255 : 0)};
  });
  Lighting light = LightingParams{}.at(0);
  light.sun_direction = Eigen::Vector3d(0.2, 0.1, 1).normalized();
  light.cloud_cover = 0;
  RenderParams params;
  params.terrain_lod_m = 100;  // ground lit at every 10 cm vertex
  CameraParams camera;          // pitched down at the ground
  std::vector<RgbdFrame> frames;
  for (const auto& texture : {std::shared_ptr<const mesh::Texture>(), opaque, checker}) {
    field::Field field = flat_field();
    mesh::ModelMeshes meshes;
    if (texture) {
      const auto canopy = with_texture(testing::level_quad(-1, 1, -1, 1, 1.5), texture, true);
      field.weeds.push_back(instance(field::InstanceKind::kWeed,
                                     add_model(field, meshes, field::InstanceKind::kWeed, {canopy, nullptr, nullptr}),
                                     {3, 0, 0}));
    }
    Rig rig(field, meshes, params);
    frames.push_back(rig.view.render_from_base(Eigen::Isometry3d::Identity(), camera, light, 1));
    ASSERT_EQ(cv::countNonZero(frames.back().label == kWeed), 0) << "the canopy is out of view";
  }
  cv::Mat none, whole, holed;
  for (auto [frame, grey] : {std::pair{&frames[0], &none}, {&frames[1], &whole}, {&frames[2], &holed}}) {
    cv::extractChannel(frame->rgb, *grey, 1);
  }
  int shadowed = 0, lit_again = 0, still_dark = 0;
  for (int v = 0; v < none.rows; ++v) {
    for (int u = 0; u < none.cols; ++u) {
      const int n = none.at<std::uint8_t>(v, u), w = whole.at<std::uint8_t>(v, u), h = holed.at<std::uint8_t>(v, u);
      if (w >= 0.8 * n) continue;
      ++shadowed;
      if (h >= n - 2) ++lit_again;
      if (h <= w + 2) ++still_dark;
    }
  }
  ASSERT_GT(shadowed, 1000);
  EXPECT_GT(lit_again, shadowed / 4) << shadowed;
  EXPECT_GT(still_dark, shadowed / 4) << shadowed;
}

// A checker of single black and white texels, far away at its fine level:
// mipmapped, it is the grey of a flat texture of the mean (linear 0.5,
// sRGB 188), not aliased noise nor the sRGB mean (128).
TEST(TexturedRender, MipmapsAverageAFarCheckerInLinearLight) {
  const auto checker = make_texture(256, 256, [](int x, int y) {
    const std::uint8_t c = (x + y) % 2 == 0 ? 255 : 0;
    return Texel{c, c, c, 255};
  });
  const auto grey = make_texture(4, 4, [](int, int) { return Texel{188, 188, 188, 255}; });
  RenderParams fine_far;
  fine_far.lod_medium_m = fine_far.lod_coarse_m = fine_far.lod_far_m = fine_far.lod_distant_m = 100;
  std::vector<cv::Mat> patches;
  for (const auto& texture : {checker, grey}) {
    field::Field field = flat_field(-5, 45, -20, 20, 0.5);
    mesh::ModelMeshes meshes;
    const auto wall = with_texture(facing_quad(2, 2), texture, false);
    field.plants.push_back(instance(field::InstanceKind::kLavender,
                                    add_model(field, meshes, field::InstanceKind::kLavender, {wall, nullptr, nullptr}),
                                    {kCameraX + 20, 0, 0}));
    Rig rig(field, meshes, fine_far);
    const RgbdFrame f = render_level(rig.view, unshadowed());
    const cv::Point a = pixel_of(kCameraX + 20, 1.6, 1.6), b = pixel_of(kCameraX + 20, -1.6, 0.3);
    const cv::Rect inner(a, b);
    ASSERT_GT(inner.area(), 200);
    ASSERT_EQ(cv::countNonZero(f.label(inner) != kLavender), 0);
    patches.push_back(f.rgb(inner).clone());
  }
  cv::Scalar mean, stddev;
  cv::meanStdDev(patches[0], mean, stddev);
  EXPECT_LT(stddev[1], 3.0) << "aliased";
  const cv::Scalar flat = cv::mean(patches[1]);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(mean[c], flat[c], 4.0) << c;
}

// Past 7 m a plant is a lathe of its coarse mesh's colours; textured, the
// colours times the texture's mean: a red-textured white box stays red.
TEST(TexturedRender, FarTexturedPlantsKeepTheirHue) {
  const auto red = make_texture(16, 16, [](int, int) { return Texel{220, 30, 30, 255}; });
  auto box = std::make_shared<mesh::Mesh>(*testing::box_mesh(0.3, 0.3, 0.9));
  box->uvs.assign(box->positions.size(), Eigen::Vector2f(0.5f, 0.5f));
  const auto textured = with_texture(*box, red, false);
  field::Field field = flat_field();
  mesh::ModelMeshes meshes;
  const int model = add_model(field, meshes, field::InstanceKind::kLavender, {textured, nullptr, nullptr});
  field.plants.push_back(instance(field::InstanceKind::kLavender, model, {kCameraX + 10, 0, 0}));
  Rig rig(field, meshes);
  const RgbdFrame f = render_level(rig.view, unshadowed());
  EXPECT_EQ(rig.view.last_stats().instances_per_level[3], 1);  // the far lathe
  const cv::Mat plant = f.label == kLavender;
  ASSERT_GT(cv::countNonZero(plant), 20);
  const cv::Scalar mean = cv::mean(f.rgb, plant);
  EXPECT_GT(mean[0], 2 * mean[1]) << mean;
  EXPECT_GT(mean[0], 2 * mean[2]) << mean;
}

TEST(TexturedRender, SameBytesTwiceAndDepthLabelsMatchTheFullFrame) {
  const auto leaf = make_texture(32, 32, [](int x, int y) {
    return Texel{std::uint8_t(x * 8), 160, std::uint8_t(y * 8), std::uint8_t((x / 8 + y / 8) % 2 == 0 ? 255 : 0)};
  });
  QuadScene s;
  const int cut = s.add(field::InstanceKind::kWeed, leaf, true);
  const int solid = s.add(field::InstanceKind::kLavender, leaf, false);
  s.place(field::InstanceKind::kWeed, cut, 2.2, 0.3);
  s.place(field::InstanceKind::kLavender, solid, 3.0, -0.6);
  s.place(field::InstanceKind::kWeed, cut, 5.5, -0.2);     // baked
  s.place(field::InstanceKind::kLavender, solid, 6.0, 0.9);
  CameraParams camera;
  camera.depth_noise.sigma_at_1m_m = 0.002;
  camera.rgb_noise = 2.0;
  const Lighting light = LightingParams{}.at(0);
  ASSERT_TRUE(light.shadows);
  const Eigen::Isometry3d base = base_pose(0.3, 0.1, 0, 0, 0, 0.05);
  RgbdFrame a, b, c, dl;
  {
    Rig rig(s.field, s.meshes);
    a = rig.view.render_from_base(base, camera, light, 9);
    rig.view.render_from_base(base_pose(-2.5, 0.8, 0, 0, 0, 0.4), camera, light, 9);
    b = rig.view.render_from_base(base, camera, light, 9);
    dl = rig.view.render_from_base(base, camera, light, 9, RenderOutputs::kDepthLabels);
  }
  {
    Rig fresh(s.field, s.meshes);
    c = fresh.view.render_from_base(base, camera, light, 9);
  }
  for (const RgbdFrame* other : {&b, &c}) {
    EXPECT_TRUE(same(a.rgb, other->rgb));
    EXPECT_TRUE(same(a.depth_m, other->depth_m));
    EXPECT_TRUE(same(a.label, other->label));
  }
  EXPECT_TRUE(same(a.depth_m, dl.depth_m));
  EXPECT_TRUE(same(a.label, dl.label));
  EXPECT_GT(cv::countNonZero(a.label == kWeed), 200);
  EXPECT_GT(cv::countNonZero(a.label == kLavender), 200);
}

TEST(TexturedRender, MalformedTexturedMeshesAreInputErrors) {
  const auto texture = make_texture(4, 4, [](int, int) { return Texel{255, 255, 255, 255}; });
  const mesh::Mesh good = *with_texture(facing_quad(0.5, 1), texture, false);
  auto scene_with = [&](const mesh::Mesh& m) {
    field::Field field = flat_field(-2, 2, -2, 2, 0.5);
    mesh::ModelMeshes meshes;
    add_model(field, meshes, field::InstanceKind::kLavender, {std::make_shared<mesh::Mesh>(m), nullptr, nullptr});
    Context context;
    Scene scene(context, field, meshes);
  };
  EXPECT_NO_THROW(scene_with(good));
  mesh::Mesh no_uvs = good;
  no_uvs.uvs.clear();
  EXPECT_THROW(scene_with(no_uvs), InputError);
  mesh::Mesh gap = good;
  gap.parts[0].first_index = 3;
  EXPECT_THROW(scene_with(gap), InputError);
  mesh::Mesh no_material = good;
  no_material.parts[0].material = 1;
  EXPECT_THROW(scene_with(no_material), InputError);
  mesh::Mesh short_texture = good;
  auto broken = std::make_shared<mesh::Texture>(*texture);
  broken->rgba.pop_back();
  short_texture.materials[0].base_colour = broken;
  EXPECT_THROW(scene_with(short_texture), InputError);
}

}  // namespace
}  // namespace lavender::render
