// The renderer against hand-computed expectations, on a real EGL context
// (llvmpipe without a GPU; no display needed).
#include "lavender/render/renderer.h"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "lavender/common/error.h"
#include "lavender/perception/labels.h"
#include "test_scene.h"

namespace lavender::render {
namespace {

using perception::Label;
using testing::add_model;
using testing::box_mesh;
using testing::flat_field;
using testing::instance;
using testing::Rig;

constexpr double kDeg = M_PI / 180.0;

// Depth tolerance: 1 mm. The depth buffer is 32-bit float; window depth d
// is near 1 where float steps are 6e-8, and z = 2nf / (f + n - (2d - 1)(f - n))
// magnifies a step by about z^2 / n (n = 0.05 m): 5e-5 m at 6.5 m, the
// farthest pixel checked. llvmpipe interpolates d in float32 with a few
// such steps of error, so the error stays well under 1 mm (measured: 0.11
// mm, recorded as max_depth_error_um); a wrong pixel centre or field of view
// would be off by centimetres.
constexpr double kDepthTolerance = 1e-3;

std::uint8_t label_at(const RgbdFrame& f, int v, int u) { return f.label.at<std::uint8_t>(v, u); }
float depth_at(const RgbdFrame& f, int v, int u) { return f.depth_m.at<float>(v, u); }

// The same size, type and bytes (continuous matrices).
bool same(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && std::equal(a.datastart, a.dataend, b.datastart);
}

TEST(Renderer, FlatSoilReadsAnalyticDepth) {
  const field::Field field = flat_field();
  Rig rig(field);
  const CameraParams camera;  // D435 at 224 x 224, 0.55 m up, pitched 15° down
  ASSERT_EQ(camera.width, 224);
  const Eigen::Isometry3d base = base_pose(2.0, 1.0, 0.0, 0.0, 0.0, 0.3);
  const RgbdFrame frame = rig.view.render_from_base(base, camera, LightingParams{}.at(0), 1);
  ASSERT_EQ(frame.depth_m.rows, 224);
  ASSERT_EQ(frame.depth_m.cols, 224);
  ASSERT_EQ(frame.depth_m.type(), CV_32F);
  const Intrinsics k = intrinsics(camera);
  const double h = camera.mount.height_m, pitch = camera.mount.pitch_deg * kDeg;
  int checked = 0;
  double worst = 0;
  for (int v : {50, 60, 90, 112, 160, 223}) {
    for (int u : {0, 57, 112, 170, 223}) {
      // The ray through the pixel centre, in the camera frame, has x = 1 and
      // z = -(v + 0.5 - cy) / fy; pitched down it falls by sin(p) + yn cos(p)
      // per unit of depth, and it starts h above the ground.
      const double yn = (v + 0.5 - k.cy) / k.fy;
      const double expected = h / (std::sin(pitch) + yn * std::cos(pitch));
      EXPECT_EQ(label_at(frame, v, u), static_cast<int>(Label::kSoil)) << v << "," << u;
      if (expected > camera.depth_max_m) {
        EXPECT_EQ(depth_at(frame, v, u), 0.0f) << "beyond depth_max_m at " << v << "," << u;
      } else {
        EXPECT_NEAR(depth_at(frame, v, u), expected, kDepthTolerance) << v << "," << u;
        worst = std::max(worst, std::abs(depth_at(frame, v, u) - expected));
        ++checked;
      }
    }
  }
  EXPECT_GE(checked, 20);
  RecordProperty("max_depth_error_um", static_cast<int>(std::ceil(worst * 1e6)));
  // The horizon is 15° above the centre: the top rows are sky, with no depth.
  const int horizon_row = static_cast<int>(k.cy - k.fy * std::tan(pitch));
  for (int u : {0, 112, 223}) {
    EXPECT_EQ(label_at(frame, horizon_row - 3, u), static_cast<int>(Label::kSky));
    EXPECT_EQ(depth_at(frame, horizon_row - 3, u), 0.0f);
    EXPECT_EQ(label_at(frame, 0, u), static_cast<int>(Label::kSky));
  }
  // Plausible colours: a bluish sky over brown soil.
  const cv::Vec3b sky = frame.rgb.at<cv::Vec3b>(0, 112), soil = frame.rgb.at<cv::Vec3b>(200, 112);
  EXPECT_GT(sky[2], sky[0]);
  EXPECT_GT(soil[0], soil[2]);
}

TEST(Renderer, FullPoseWithRollReadsRayDepth) {
  // A rolled and pitched base: depth from intersecting each pixel's ray with
  // the ground, in double precision.
  const field::Field field = flat_field();
  Rig rig(field);
  CameraParams camera;
  camera.width = 160;
  camera.height = 120;
  const Eigen::Isometry3d base = base_pose(5.0, -2.0, 0.1, 0.08, -0.05, -0.7);
  const Eigen::Isometry3d cam = world_from_camera(base, camera.mount);
  const RgbdFrame frame = rig.view.render(cam, camera, LightingParams{}.at(0), 1);
  const Intrinsics k = intrinsics(camera);
  int checked = 0;
  for (int v = 40; v < 120; v += 13) {
    for (int u = 3; u < 160; u += 31) {
      const Eigen::Vector3d ray_camera(1, -(u + 0.5 - k.cx) / k.fx, -(v + 0.5 - k.cy) / k.fy);
      const Eigen::Vector3d ray = cam.linear() * ray_camera;
      const double t = -cam.translation().z() / ray.z();  // depth, as ray_camera.x() = 1
      if (t <= 0 || t > camera.depth_max_m) continue;
      EXPECT_NEAR(depth_at(frame, v, u), t, kDepthTolerance) << v << "," << u;
      ++checked;
    }
  }
  EXPECT_GE(checked, 20);
}

struct PlantScene {
  field::Field field = flat_field();
  mesh::ModelMeshes meshes;
  PlantScene() {
    const int lavender = add_model(field, meshes, field::InstanceKind::kLavender,
                                   {box_mesh(0.2, 0.2, 0.8), nullptr, nullptr});
    const int weed = add_model(field, meshes, field::InstanceKind::kWeed,
                               {box_mesh(0.1, 0.2, 0.4, {0.2f, 0.5f, 0.1f}), nullptr, nullptr});
    // Straight ahead: the front face at x = 2.8, 2.4 m from the camera.
    field.plants.push_back(instance(field::InstanceKind::kLavender, lavender, {3.0, 0.0, 0.0}));
    // To the right, turned 90° and scaled 1.5: 0.3 deep, 0.15 across, front face at x = 2.8.
    field.weeds.push_back(instance(field::InstanceKind::kWeed, weed, {3.1, -1.5, 0.0}, M_PI / 2, 1.5));
  }
  static CameraParams level_camera() {
    CameraParams c;
    c.mount.pitch_deg = 0;  // optical axis level, 0.55 m above the ground
    return c;
  }
};

TEST(Renderer, PlantStraightAheadIsLavenderAtItsDistance) {
  PlantScene scene;
  Rig rig(scene.field, scene.meshes);
  const CameraParams camera = PlantScene::level_camera();
  const RgbdFrame frame =
      rig.view.render_from_base(Eigen::Isometry3d::Identity(), camera, LightingParams{}.at(0), 1);
  const Intrinsics k = intrinsics(camera);
  // The face spans y in [-0.2, 0.2] at 2.4 m: columns cx -+ fx * 0.2 / 2.4 = 112 -+ 13.5.
  for (int u : {100, 106, 112, 118, 124}) {
    for (int v : {90, 112, 140, 200}) {
      // Rows below the horizon hit the face while its bottom (z = -0.55 in the
      // camera frame) is below the ray: v + 0.5 < cy + fy * 0.55 / 2.4 = 177.9.
      if (v + 0.5 > k.cy + k.fy * 0.55 / 2.4) continue;
      EXPECT_EQ(label_at(frame, v, u), static_cast<int>(Label::kLavender)) << v << "," << u;
      EXPECT_NEAR(depth_at(frame, v, u), 2.4, kDepthTolerance) << v << "," << u;
    }
  }
  // Its top (0.25 m above the camera) at v = cy - fy * 0.25 / 2.4 = 82.0.
  EXPECT_EQ(label_at(frame, 84, 112), static_cast<int>(Label::kLavender));
  EXPECT_EQ(label_at(frame, 80, 112), static_cast<int>(Label::kSky));
  // Either side of it: the level camera sees the ground past depth_max_m.
  for (int u : {95, 130}) {
    EXPECT_EQ(label_at(frame, 120, u), static_cast<int>(Label::kSoil)) << u;
    EXPECT_EQ(depth_at(frame, 120, u), 0.0f) << u;
  }
  // The weed: centred at u = cx + fx * 1.5 / 2.4 = 213.1, 0.15 m either side (10.1 px).
  const double weed_u = k.cx + k.fx * 1.5 / 2.4;
  EXPECT_NEAR(weed_u, 213.1, 0.1);
  for (int u : {205, 213, 220}) {
    EXPECT_EQ(label_at(frame, 120, u), static_cast<int>(Label::kWeed)) << u;
    EXPECT_NEAR(depth_at(frame, 120, u), 2.4, kDepthTolerance) << u;
  }
  // Columns 185-202 see the weed's near side (y = -1.35, depths 2.4 to 3.0);
  // column 180 passes it.
  EXPECT_EQ(label_at(frame, 120, 195), static_cast<int>(Label::kWeed));
  EXPECT_EQ(label_at(frame, 120, 180), static_cast<int>(Label::kSoil));
  EXPECT_EQ(rig.view.last_stats().instances_drawn, 2);
}

TEST(Renderer, SamePoseTwiceGivesIdenticalBytes) {
  PlantScene scene;
  CameraParams camera;
  camera.depth_noise.sigma_at_1m_m = 0.002;
  camera.depth_noise.hole_fraction = 0.02;
  camera.rgb_noise = 2.0;
  const Eigen::Isometry3d base = base_pose(0.3, 0.1, 0, 0, 0, 0.05);
  const Lighting light = LightingParams{}.at(0);
  ASSERT_TRUE(light.shadows);
  RgbdFrame a, b, c, other_seed;
  {
    Rig rig(scene.field, scene.meshes);
    a = rig.view.render_from_base(base, camera, light, 42);
    // Elsewhere in between: the shadow map is redrawn for another cell, and
    // must come back the same.
    rig.view.render_from_base(base_pose(-2.5, 0.8, 0, 0, 0, 0.4), camera, light, 42);
    b = rig.view.render_from_base(base, camera, light, 42);
    other_seed = rig.view.render_from_base(base, camera, light, 43);
  }
  {
    Rig fresh(scene.field, scene.meshes);
    c = fresh.view.render_from_base(base, camera, light, 42);
  }
  EXPECT_TRUE(same(a.rgb, b.rgb));
  EXPECT_TRUE(same(a.depth_m, b.depth_m));
  EXPECT_TRUE(same(a.label, b.label));
  EXPECT_TRUE(same(a.rgb, c.rgb));
  EXPECT_TRUE(same(a.depth_m, c.depth_m));
  EXPECT_TRUE(same(a.label, c.label));
  // The seed drives the noise only: labels stay, depth and colour change.
  EXPECT_TRUE(same(a.label, other_seed.label));
  EXPECT_FALSE(same(a.depth_m, other_seed.depth_m));
  EXPECT_FALSE(same(a.rgb, other_seed.rgb));
}

TEST(Renderer, FramesDoNotDependOnWhatTheContextDrewBefore) {
  // A long-lived worker keeps one Context, caches Scenes and makes a View
  // per run. Run A alone; then, on one Context, A, then B on another scene
  // (another size, and depth and labels only in turn), then A again with a
  // fresh View on the cached Scene: A's bytes each time.
  PlantScene a;
  field::Field b_field = flat_field(-10, 30, -8, 8, 0.2);
  mesh::ModelMeshes b_meshes;
  const int bush =
      add_model(b_field, b_meshes, field::InstanceKind::kLavender, {box_mesh(0.3, 0.3, 0.6), nullptr, nullptr});
  for (double x = 1; x < 25; x += 0.8) {
    b_field.plants.push_back(instance(field::InstanceKind::kLavender, bush, {x, 0.7, 0}));
  }
  RenderParams b_params;
  b_params.shadow_map_px = 256;
  CameraParams camera;
  camera.depth_noise.sigma_at_1m_m = 0.002;
  camera.rgb_noise = 2.0;
  CameraParams b_camera = camera;
  b_camera.width = 320;
  b_camera.height = 240;
  const Lighting light = LightingParams{}.at(0);
  // Two shadow-map cells and back: the map is drawn, redrawn, then redrawn again.
  const std::vector<Eigen::Isometry3d> poses = {base_pose(0.3, 0.1, 0, 0, 0, 0.05), base_pose(-2.5, 0.8, 0, 0, 0, 0.4),
                                                base_pose(0.3, 0.1, 0, 0, 0, 0.05)};
  const auto run = [&](View& view, const CameraParams& cam, RenderOutputs outputs) {
    std::vector<RgbdFrame> frames;
    for (std::size_t i = 0; i < poses.size(); ++i) {
      frames.push_back(view.render_from_base(poses[i], cam, light, 100 + i, outputs));
    }
    return frames;
  };
  std::vector<RgbdFrame> alone;
  {
    Rig rig(a.field, a.meshes);
    alone = run(rig.view, camera, RenderOutputs::kAll);
  }
  Context context;
  const Scene a_scene(context, a.field, a.meshes), b_scene(context, b_field, b_meshes, b_params);
  std::vector<std::vector<RgbdFrame>> runs_of_a;
  {
    View view(a_scene);
    runs_of_a.push_back(run(view, camera, RenderOutputs::kAll));
    runs_of_a.push_back(run(view, camera, RenderOutputs::kAll));  // the same View, reused
  }
  {
    View view(b_scene);
    const auto b = run(view, b_camera, RenderOutputs::kAll);
    run(view, b_camera, RenderOutputs::kDepthLabels);
    ASSERT_GT(cv::countNonZero(b[0].label == static_cast<int>(Label::kLavender)), 100);
  }
  View fresh(a_scene);
  runs_of_a.push_back(run(fresh, camera, RenderOutputs::kAll));
  for (const auto& frames : runs_of_a) {
    for (std::size_t i = 0; i < poses.size(); ++i) {
      EXPECT_TRUE(same(frames[i].rgb, alone[i].rgb)) << i;
      EXPECT_TRUE(same(frames[i].depth_m, alone[i].depth_m)) << i;
      EXPECT_TRUE(same(frames[i].label, alone[i].label)) << i;
    }
  }
  // And the frames are not all alike: the poses see different things.
  EXPECT_FALSE(same(alone[0].rgb, alone[1].rgb));
}

TEST(Renderer, DepthLabelsOutputsMatchTheFullFrame) {
  // The depth-and-labels frame (the oracle segmenter's) has no colour, and
  // its depth and labels are the full frame's, byte for byte: the same
  // geometry, culling and levels, and invariant positions in both programs.
  PlantScene scene;
  Rig rig(scene.field, scene.meshes);
  const CameraParams camera;
  const Lighting light = LightingParams{}.at(0);
  for (const Eigen::Isometry3d& base : {base_pose(0.3, 0.1, 0, 0, 0, 0.05), base_pose(-1.0, 0.4, 0.02, 0.03, -0.02, -0.2)}) {
    const RgbdFrame all = rig.view.render_from_base(base, camera, light, 7);
    const RgbdFrame dl = rig.view.render_from_base(base, camera, light, 7, RenderOutputs::kDepthLabels);
    EXPECT_TRUE(dl.rgb.empty());
    ASSERT_EQ(dl.depth_m.size(), all.depth_m.size());
    ASSERT_EQ(dl.label.size(), all.label.size());
    EXPECT_TRUE(std::equal(all.depth_m.datastart, all.depth_m.dataend, dl.depth_m.datastart));
    EXPECT_TRUE(std::equal(all.label.datastart, all.label.dataend, dl.label.datastart));
    EXPECT_GT(cv::countNonZero(dl.label == static_cast<int>(Label::kLavender)), 100);
  }
}

TEST(Renderer, LevelOfDetailFollowsDistanceAndCullsOutOfView) {
  field::Field field = flat_field();
  mesh::ModelMeshes meshes;
  // Three levels told apart by their triangle counts: 36, 24, 12.
  auto boxes = [](int n) {
    auto m = std::make_shared<mesh::Mesh>();
    for (int i = 0; i < n; ++i) {
      const auto b = box_mesh(0.2, 0.2, 0.5 - 0.1 * i);
      const auto base = static_cast<std::uint32_t>(m->positions.size());
      m->positions.insert(m->positions.end(), b->positions.begin(), b->positions.end());
      m->normals.insert(m->normals.end(), b->normals.begin(), b->normals.end());
      m->colours.insert(m->colours.end(), b->colours.begin(), b->colours.end());
      for (auto idx : b->indices) m->indices.push_back(base + idx);
    }
    return std::shared_ptr<const mesh::Mesh>(m);
  };
  const int model = add_model(field, meshes, field::InstanceKind::kLavender, {boxes(3), boxes(2), boxes(1)});
  for (double x : {0.8, 2.0, 5.0, 12.0, 20.0}) {
    field.plants.push_back(instance(field::InstanceKind::kLavender, model, {x, 0, 0}));
  }
  field.plants.push_back(instance(field::InstanceKind::kLavender, model, {-3.0, 0, 0}));  // behind
  Rig rig(field, meshes);  // levels change at 1, 3, 7 and 14 m
  rig.view.render_from_base(Eigen::Isometry3d::Identity(), CameraParams{}, LightingParams{}.at(0), 1);
  const RenderStats& s = rig.view.last_stats();
  EXPECT_EQ(s.instances_drawn, 5);
  EXPECT_EQ(s.instances_culled, 1);
  // The far and distant levels are the renderer's own 15- and 9-triangle lathes.
  EXPECT_EQ(s.triangles - s.terrain_triangles, 36 + 24 + 12 + 15 + 9);
  EXPECT_EQ(s.instances_per_level, (std::array<int, 5>{1, 1, 1, 1, 1}));
  EXPECT_GT(s.terrain_triangles, 0);
}

TEST(Renderer, BakedLevelsArePlacedTintedAndLabelledLikeInstances) {
  // Plants past the medium level come from geometry baked into the world at
  // start-up, not from instances. With every level the same mesh, a turned,
  // scaled and tinted plant and weed at 5 m (coarse, baked) must give the
  // frame that the instanced path gives when the levels are pushed out.
  field::Field field = flat_field();
  mesh::ModelMeshes meshes;
  const auto box = box_mesh(0.25, 0.15, 0.5);
  const int plant = add_model(field, meshes, field::InstanceKind::kLavender, {box, box, box});
  const int weed = add_model(field, meshes, field::InstanceKind::kWeed, {box, box, box});
  field.plants.push_back(instance(field::InstanceKind::kLavender, plant, {5.0, 0.3, 0}, 0.6, 1.3));
  field.plants.back().tint = {0.9f, 0.7f, 1.1f};
  field.weeds.push_back(instance(field::InstanceKind::kWeed, weed, {5.2, -0.6, 0}, -0.4, 0.8));
  RenderParams instanced;
  instanced.lod_medium_m = instanced.lod_coarse_m = instanced.lod_far_m = instanced.lod_distant_m = 100;
  // One Context, two Scenes of the same field.
  Context context;
  const Scene baked_scene(context, field, meshes), instanced_scene(context, field, meshes, instanced);
  View baked_view(baked_scene), instanced_view(instanced_scene);
  const CameraParams camera = PlantScene::level_camera();
  LightingParams light;
  light.shadows = false;
  const RgbdFrame baked = baked_view.render_from_base(Eigen::Isometry3d::Identity(), camera, light.at(0), 1);
  EXPECT_EQ(baked_view.last_stats().instances_per_level, (std::array<int, 5>{0, 0, 2, 0, 0}));
  const RgbdFrame reference =
      instanced_view.render_from_base(Eigen::Isometry3d::Identity(), camera, light.at(0), 1);
  EXPECT_EQ(instanced_view.last_stats().instances_per_level, (std::array<int, 5>{2, 0, 0, 0, 0}));
  // Float placement on the CPU instead of the GPU: a pixel may flip at an
  // edge, nothing more.
  for (const Label l : {Label::kLavender, Label::kWeed}) {
    const int n = cv::countNonZero(reference.label == static_cast<int>(l));
    EXPECT_GT(n, 150);
    EXPECT_NEAR(cv::countNonZero(baked.label == static_cast<int>(l)), n, 4);
  }
  EXPECT_LE(cv::countNonZero(baked.label != reference.label), 8);
  cv::Mat both_plant = (baked.label == reference.label) & (reference.label >= static_cast<int>(Label::kLavender));
  double worst_depth = 0, worst_colour = 0;
  for (int v = 0; v < baked.label.rows; ++v) {
    for (int u = 0; u < baked.label.cols; ++u) {
      if (both_plant.at<std::uint8_t>(v, u) == 0) continue;
      worst_depth = std::max(worst_depth, double(std::abs(depth_at(baked, v, u) - depth_at(reference, v, u))));
      const cv::Vec3b a = baked.rgb.at<cv::Vec3b>(v, u), b = reference.rgb.at<cv::Vec3b>(v, u);
      for (int k = 0; k < 3; ++k) worst_colour = std::max(worst_colour, std::abs(double(a[k]) - b[k]));
    }
  }
  EXPECT_LT(worst_depth, kDepthTolerance);
  EXPECT_LE(worst_colour, 2);  // the tint is baked in, not lost
}

TEST(Scene, RejectsMeshesThatDoNotMatchTheModels) {
  PlantScene scene;
  scene.meshes.pop_back();
  Context context;
  EXPECT_THROW(Scene(context, scene.field, scene.meshes), InputError);
}

TEST(Scene, RejectsParametersThatBreakTheirRules) {
  // Built in code, not read from a file: the same rules hold (params.h).
  const PlantScene scene;
  RenderParams params;
  params.lod_far_m = 2;
  Context context;
  try {
    Scene(context, scene.field, scene.meshes, params);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("lod_far_m: must be >= lod_coarse_m (3), got 2"), std::string::npos) << e.what();
  }
}

TEST(EglContext, ParsesTheDeviceChoice) {
  EXPECT_EQ(parse_device_choice("software"), DeviceChoice::kSoftware);
  EXPECT_EQ(parse_device_choice(""), DeviceChoice::kAuto);
  try {
    parse_device_choice("gpu");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("LAVENDER_EGL_DEVICE"), std::string::npos);
  }
}

TEST(EglContext, SoftwareAndSurfacelessBothWork) {
  for (DeviceChoice choice : {DeviceChoice::kSoftware, DeviceChoice::kSurfaceless}) {
    EglContext context(choice);
    EXPECT_FALSE(context.info().renderer.empty());
    EXPECT_FALSE(context.info().version.empty());
  }
}

}  // namespace
}  // namespace lavender::render
