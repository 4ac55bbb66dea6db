// The robust row follower (robust.h) on frames rendered by the real renderer
// (EGL, llvmpipe without a GPU): two rows of box "plants" on flat ground at
// known places, the exact labels as the mask, so what it estimates can be
// checked against the geometry. Each rule at its edges: a two-plant hole on
// one side, the last plant beside the robot, a row's end with weeds beyond.
#include "lavender/control/robust.h"

#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "../render/test_scene.h"
#include "lavender/perception/labels.h"
#include "lavender/render/camera.h"

namespace lavender::control {
namespace {

using render::testing::add_model;
using render::testing::box_mesh;
using render::testing::instance;

constexpr double kHalfGap = 0.45;  // from the corridor's centre line to each row's plants
constexpr double kBoxHalf = 0.15;  // a plant's half-width: inner edges at +-0.30 m
constexpr double kInnerEdge = kHalfGap - kBoxHalf;
constexpr double kSpacing = 0.4;

// Rows of boxes along +x at y = +-kHalfGap, one every kSpacing from x = 0 to
// `row_end_m`, except the plants listed as missing on the left; weeds (boxes
// labelled weed) at the given places.
struct Rows {
  double row_end_m = 12;
  double half_gap_m = kHalfGap;  // the rows' plant centres at +-half_gap_m
  std::vector<int> missing_left;  // plant indices
  std::vector<Eigen::Vector2d> weeds;
  // Plants' half-widths across the row, plant k of a side taking entry
  // (3 k + 2 side) mod size: irregular rows. Empty: every plant kBoxHalf.
  std::vector<double> plant_half_widths;
};

struct Scene {
  field::Field field = render::testing::flat_field();
  mesh::ModelMeshes meshes;
};

Scene make_scene(const Rows& rows) {
  Scene s;
  const int plant = add_model(s.field, s.meshes, field::InstanceKind::kLavender,
                              {box_mesh(kBoxHalf, kBoxHalf, 0.5), box_mesh(kBoxHalf, kBoxHalf, 0.5),
                               box_mesh(kBoxHalf, kBoxHalf, 0.5)});
  std::vector<int> sized;  // a model per entry of plant_half_widths
  for (const double half : rows.plant_half_widths) {
    sized.push_back(add_model(s.field, s.meshes, field::InstanceKind::kLavender,
                              {box_mesh(kBoxHalf, half, 0.5), box_mesh(kBoxHalf, half, 0.5), box_mesh(kBoxHalf, half, 0.5)}));
  }
  auto model_of = [&](int k, int side) {
    return sized.empty() ? plant : sized[static_cast<std::size_t>(3 * k + 2 * side) % sized.size()];
  };
  const int weed = add_model(s.field, s.meshes, field::InstanceKind::kWeed,
                             {box_mesh(0.1, 0.1, 0.4), box_mesh(0.1, 0.1, 0.4), box_mesh(0.1, 0.1, 0.4)});
  for (int k = 0; k * kSpacing <= rows.row_end_m + 1e-9; ++k) {
    const bool missing = std::find(rows.missing_left.begin(), rows.missing_left.end(), k) != rows.missing_left.end();
    const double x = k * kSpacing;
    if (!missing) s.field.plants.push_back(instance(field::InstanceKind::kLavender, model_of(k, 0), {x, rows.half_gap_m, 0}));
    s.field.plants.push_back(instance(field::InstanceKind::kLavender, model_of(k, 1), {x, -rows.half_gap_m, 0}));
  }
  for (const auto& w : rows.weeds) s.field.weeds.push_back(instance(field::InstanceKind::kWeed, weed, {w.x(), w.y(), 0}));
  return s;
}

CameraGeometry geometry_of(const render::CameraParams& camera) {
  const render::Intrinsics k = render::intrinsics(camera);
  return {.fx = k.fx, .fy = k.fy, .cx = k.cx, .cy = k.cy, .base_from_camera = render::base_from_camera(camera.mount)};
}

cv::Mat crop_mask(const cv::Mat& label) {
  cv::Mat mask;
  cv::compare(label, static_cast<int>(perception::Label::kLavender), mask, cv::CMP_EQ);
  return mask;
}

// Renders the scene from base poses along the corridor and steps the
// follower on each, with the poses as its odometry.
struct Drive {
  explicit Drive(const Rows& rows, ControllerParams p = {}) : scene(make_scene(rows)), rig(scene.field, scene.meshes) {
    p.mode = "robust";
    follower.emplace(p, geometry_of(camera));
  }
  Decision at(double x, double y = 0, double yaw = 0) {
    const Eigen::Isometry3d base = render::base_pose(x, y, 0, 0, 0, yaw);
    const render::RgbdFrame f = rig.view.render_from_base(base, camera, render::LightingParams{}.at(0), 1);
    return follower->step(crop_mask(f.label), f.depth_m, geometry::Pose2{x, y, yaw});
  }
  Scene scene;
  render::testing::Rig rig;
  render::CameraParams camera;
  std::optional<RobustRowController> follower;
};

TEST(RobustFollower, EstimatesOffsetHeadingAndWidthFromRenderedRows) {
  for (const double lateral : {-0.1, 0.0, 0.12}) {
    for (const double yaw_deg : {-5.0, 0.0, 4.0}) {
      Drive drive({});
      const double yaw = yaw_deg * std::numbers::pi / 180;
      Decision d;
      // The same view over some frames: the estimate settles.
      for (int k = 0; k < 15; ++k) d = drive.at(1.5, lateral, yaw);
      ASSERT_TRUE(d.row) << lateral << " " << yaw_deg;
      EXPECT_TRUE(d.row->left_seen && d.row->right_seen);
      // The centre line in the base frame: the robot is `lateral` left of
      // it, so the centre is -lateral away; rotated by -yaw.
      EXPECT_NEAR(d.row->lateral_m, -lateral / std::cos(yaw), 0.02) << lateral << " " << yaw_deg;
      EXPECT_NEAR(d.row->heading_rad, -yaw, 0.02) << lateral << " " << yaw_deg;
      EXPECT_NEAR(d.row->half_width_m, kInnerEdge, 0.03);
      // It steers back towards the centre line.
      if (std::abs(lateral) > 0 && yaw_deg == 0) {
        EXPECT_LT(d.command.omega * lateral, 0);
      }
    }
  }
}

TEST(RobustFollower, StartHeadingTowardsARowIsReadAsSuchOnTheFirstFrame) {
  // Started off centre and heading towards the nearer row, up to the start
  // grid's corners: a line straight ahead would cut that row, put it on the
  // wrong side and turn the robot further into it.
  for (const double lateral : {-0.25, -0.2, 0.2, 0.25}) {
    for (const double yaw_deg : {12.0, 15.0}) {
      const double towards_row = lateral > 0 ? yaw_deg : -yaw_deg;
      const double yaw = towards_row * std::numbers::pi / 180;
      Drive drive({});
      const Decision d = drive.at(1.5, lateral, yaw);
      ASSERT_TRUE(d.row) << lateral << " " << towards_row;
      EXPECT_NEAR(d.row->heading_rad, -yaw, 0.03) << lateral << " " << towards_row;
      EXPECT_NEAR(d.row->lateral_m, -lateral / std::cos(yaw), 0.03) << lateral << " " << towards_row;
      // The first command already turns away from the row.
      EXPECT_LT(d.command.omega * yaw, 0) << lateral << " " << towards_row;
    }
  }
}

TEST(RobustFollower, LearnsTheHalfWidthOfNarrowAndWideRowsFromBothSides) {
  // Inner edges 0.25 m (a 1.2 m pitch of mature plants) and 1.15 m (2.6 m of
  // young ones) from the centre; started 0.1 m off it.
  for (const double half_gap : {0.4, 1.3}) {
    Rows rows;
    rows.half_gap_m = half_gap;
    Drive drive(rows);
    Decision d;
    for (double x = 1.0; x < 2.0; x += 0.1) d = drive.at(x, 0.1);
    ASSERT_TRUE(d.row) << half_gap;
    EXPECT_TRUE(d.row->left_seen && d.row->right_seen) << half_gap;
    EXPECT_NEAR(d.row->half_width_m, half_gap - kBoxHalf, 0.03) << half_gap;
    EXPECT_NEAR(d.row->lateral_m, -0.1, 0.02) << half_gap;
  }
}

TEST(RobustFollower, TwoPlantHoleOnOneSideIsNeitherTheEndNorAPull) {
  // Plants 10 and 11 on the left (x = 4.0, 4.4) are missing: a 1.2 m hole.
  Rows rows;
  rows.missing_left = {10, 11};
  Drive drive(rows);
  double worst = 0;
  for (double x = 1.0; x <= 6.0; x += 0.1) {
    const Decision d = drive.at(x);
    ASSERT_FALSE(d.end_of_row) << "at x = " << x;
    ASSERT_TRUE(d.row);
    worst = std::max(worst, std::abs(d.row->lateral_m));
    // The centre stays the corridor's, not the hole's: the command pulls
    // neither way by more than a small correction.
    EXPECT_LT(std::abs(d.command.omega), 0.1) << "at x = " << x;
  }
  EXPECT_LT(worst, 0.03);
}

// One view of irregular plants puts the edge line where those few plants
// reach; the same plants seen again from farther on, and those passed,
// average it out. A wide corridor (plant centres at +-0.9 m, seen from
// about 1.5 m ahead) of boxes 0.16-0.4 m wide, the robot driven 0.08 m
// left of the centre (whose free gap, averaged over the plants, is centred).
TEST(RobustFollower, RememberedEdgesSteadyTheLineAlongIrregularPlants) {
  Rows rows;
  rows.half_gap_m = 0.9;
  rows.plant_half_widths = {0.08, 0.2, 0.12, 0.17, 0.1};
  auto lateral_error_rms = [&](double memory_m) {
    ControllerParams p;
    p.robust.edge_memory_m = memory_m;
    p.robust.odometry_turn_share = 1;  // the odometry here is the true pose
    Drive drive(rows, p);
    double sum = 0;
    int n = 0;
    for (double x = 0.5; x <= 8.0; x += 0.05) {
      const Decision d = drive.at(x, 0.08);
      if (x < 2.5 || !d.row) continue;  // past the start, once remembered edges reach beside the base
      sum += std::pow(d.row->lateral_m + 0.08, 2);
      ++n;
    }
    return std::sqrt(sum / n);
  };
  const double without = lateral_error_rms(0), with = lateral_error_rms(RobustParams{}.edge_memory_m);
  EXPECT_LT(with, 0.7 * without) << "with memory " << with << " m, without " << without << " m";
}

// A narrow corridor (inner edges 0.3 m from the centre, below
// memory_min_half_width_m) is followed from this frame's edges alone.
TEST(RobustFollower, NarrowCorridorsAreFollowedWithoutRememberedEdges) {
  Rows rows;
  rows.plant_half_widths = {0.08, 0.2, 0.12, 0.17, 0.1};
  ControllerParams none;
  none.robust.edge_memory_m = 0;
  Drive remembering(rows), forgetting(rows, none);
  for (double x = 0.5; x <= 5.0; x += 0.05) {
    const Decision a = remembering.at(x, 0.05), b = forgetting.at(x, 0.05);
    ASSERT_TRUE(a.row && b.row);
    ASSERT_LT(a.row->half_width_m, RobustParams{}.memory_min_half_width_m);
    ASSERT_EQ(a.row->lateral_m, b.row->lateral_m) << "at x = " << x;
    ASSERT_EQ(a.command.omega, b.command.omega) << "at x = " << x;
  }
}

TEST(RobustFollower, LastPlantBesideTheRobotIsNotTheEndYet) {
  // The rows end at x = 6; the view loses the last plants before the base
  // reaches them, and the end waits for end_confirm_m of travel after that.
  Rows rows;
  rows.row_end_m = 6.0;
  Drive drive(rows);
  double first_unseen_x = -1, end_x = -1;
  for (double x = 3.0; x <= 9.0; x += 0.05) {
    const Decision d = drive.at(x);
    ASSERT_TRUE(d.row);
    if (first_unseen_x < 0 && !d.row->left_seen && !d.row->right_seen) first_unseen_x = x;
    if (d.end_of_row) {
      end_x = x;
      break;
    }
    EXPECT_GT(d.command.v, 0) << "at x = " << x;
  }
  ASSERT_GT(first_unseen_x, 0);
  ASSERT_GT(end_x, 0);
  // The plants leave the view while the base is still short of the last one...
  EXPECT_LT(first_unseen_x, 6.0);
  // ...and the end is declared one confirmation distance later, at the row's
  // end give or take the view's blind stretch.
  EXPECT_NEAR(end_x - first_unseen_x, RobustParams{}.end_confirm_m, 0.06);
  EXPECT_NEAR(end_x, 6.0, 0.5);
}

TEST(RobustFollower, RowEndWithWeedsBeyondIsStillTheEnd) {
  // Weeds (not crop) in the headland past the end: they are not rows.
  Rows rows;
  rows.row_end_m = 6.0;
  rows.weeds = {{7.0, 0.3}, {7.3, -0.35}, {7.8, 0.0}, {8.2, 0.5}};
  Drive drive(rows);
  double end_x = -1;
  for (double x = 3.0; x <= 9.0; x += 0.05) {
    if (drive.at(x).end_of_row) {
      end_x = x;
      break;
    }
  }
  EXPECT_NEAR(end_x, 6.0, 0.5);
}

TEST(RobustFollower, WithoutAnyRowItStops) {
  Rows rows;
  rows.row_end_m = -1;  // no plants at all
  Drive drive(rows);
  const Decision d = drive.at(1.0);
  EXPECT_FALSE(d.row);
  EXPECT_FALSE(d.row_seen());
  EXPECT_EQ(d.command.v, 0);
  EXPECT_EQ(d.command.omega, 0);
}

TEST(RobustFollower, RefusesMismatchedImages) {
  RobustRowController follower({}, geometry_of({}));
  EXPECT_THROW(follower.step(cv::Mat::zeros(10, 10, CV_8UC1), cv::Mat::zeros(10, 12, CV_32FC1), std::nullopt),
               std::invalid_argument);
  EXPECT_THROW(follower.step(cv::Mat::zeros(10, 10, CV_32FC1), cv::Mat::zeros(10, 10, CV_32FC1), std::nullopt),
               std::invalid_argument);
}

}  // namespace
}  // namespace lavender::control
