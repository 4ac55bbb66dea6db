#include "lavender/physics/canopy_grid.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "hand_field.h"
#include "lavender/common/rng.h"

namespace lavender::physics {
namespace {

using Ids = std::vector<std::int32_t>;

// A footprint 1 m long and 0.5 m wide about the base origin. The sizes below
// are sums of powers of two, so every distance in these tests is exact.
const Eigen::AlignedBox2d kFootprint(Eigen::Vector2d(-0.5, -0.25), Eigen::Vector2d(0.5, 0.25));

TEST(CanopyGrid, AnOverlapStartsInsideTheRadiusNotAtIt) {
  const CanopyGrid grid({{0.75, 0.0, 0.25}});  // 0.25 m ahead of the box's front
  EXPECT_EQ(grid.overlapping({0.0, 0, 0}, kFootprint), Ids{});  // touching only
  EXPECT_EQ(grid.overlapping({0.125, 0, 0}, kFootprint), Ids{0});
  EXPECT_EQ(grid.overlapping({-0.125, 0, 0}, kFootprint), Ids{});
  EXPECT_EQ(grid.overlapping({1.0, 0, 0}, kFootprint), Ids{0});  // over the box
  EXPECT_EQ(grid.overlapping({1.5, 0, 0}, kFootprint), Ids{});   // behind it, touching its back: ended
}

TEST(CanopyGrid, AtACornerTheDistanceIsToTheCorner) {
  // 0.375 m past the front-left corner (0.5, 0.25) along x and 0.5 m along
  // y: 0.625 m from it, but only 0.375 m and 0.5 m from its two sides.
  EXPECT_EQ(CanopyGrid({{0.875, 0.75, 0.625}}).overlapping({}, kFootprint), Ids{});
  EXPECT_EQ(CanopyGrid({{0.875, 0.75, 0.625 + 1e-9}}).overlapping({}, kFootprint), Ids{0});
}

TEST(CanopyGrid, TheFootprintTurnsWithTheRobot) {
  const CanopyGrid grid({{0.0, 0.625, 0.25}});
  EXPECT_EQ(grid.overlapping({0, 0, 0}, kFootprint), Ids{});  // 0.375 m left of the box's side
  EXPECT_EQ(grid.overlapping({0, 0, std::numbers::pi / 2}, kFootprint), Ids{0});  // the front now points at it
}

TEST(CanopyGrid, IdsComeAscendingWhateverCellsTheyLieIn) {
  // Cells are read row by row from the lowest y: 1, 2, 3, then 0.
  const CanopyGrid grid({{2.5, 1.5, 0.1}, {0.5, 0.5, 0.1}, {1.5, 0.5, 0.1}, {0.5, 1.5, 0.1}});
  const Eigen::AlignedBox2d everything(Eigen::Vector2d(-5, -5), Eigen::Vector2d(5, 5));
  EXPECT_EQ(grid.overlapping({1, 1, 0}, everything), (Ids{0, 1, 2, 3}));
}

TEST(CanopyGrid, FindsCanopiesFromOutsideTheGrid) {
  // The grid starts at the lowest centre; the robot may stand beyond it.
  const CanopyGrid grid({{0, 0, 0.25}, {3, 0, 0.25}});
  EXPECT_EQ(grid.overlapping({-0.625, 0, 0}, kFootprint), Ids{0});
  EXPECT_EQ(grid.overlapping({3.625, 0, 0}, kFootprint), Ids{1});
  EXPECT_EQ(grid.overlapping({-100, -100, 0}, kFootprint), Ids{});
  EXPECT_EQ(grid.overlapping({100, 100, 0}, kFootprint), Ids{});
  EXPECT_EQ(CanopyGrid().overlapping({}, kFootprint), Ids{});
}

TEST(CanopyGrid, ALargeCanopyIsFoundFromCellsAwayFromItsCentre) {
  // Its centre is three cells from the robot's, its edge reaches the box.
  const CanopyGrid grid({{0, 0, 0.125}, {4, 0, 1.75}});
  EXPECT_EQ(grid.overlapping({1.5, 0, 0}, kFootprint), Ids{});  // 0.25 m short
  EXPECT_EQ(grid.overlapping({1.875, 0, 0}, kFootprint), Ids{1});
}

// The grid only chooses which circles to test: it must find exactly what
// testing every circle finds, with centres on cell edges and anywhere else.
TEST(CanopyGrid, FindsWhatTestingEveryCanopyFinds) {
  Rng rng(7);
  std::vector<Canopy> canopies;
  for (int ix = 0; ix <= 6; ++ix) {
    for (int iy = 0; iy <= 4; ++iy) canopies.push_back({double(ix), double(iy), rng.uniform(0.05, 0.6)});
  }
  for (int i = 0; i < 60; ++i) canopies.push_back({rng.uniform(0, 6), rng.uniform(0, 4), rng.uniform(0.05, 0.6)});
  canopies.push_back({3.0, 2.0, 1.5});
  const CanopyGrid grid(canopies);
  int found = 0;
  for (int k = 0; k < 2000; ++k) {
    const geometry::Pose2 pose{rng.uniform(-2, 8), rng.uniform(-2, 6), rng.uniform(-4, 4)};
    const Eigen::Rotation2Dd base_from_world(-pose.yaw);
    Ids expected;
    for (std::size_t id = 0; id < canopies.size(); ++id) {
      const Eigen::Vector2d p = base_from_world * Eigen::Vector2d(canopies[id].x - pose.x, canopies[id].y - pose.y);
      if (kFootprint.squaredExteriorDistance(p) < canopies[id].radius_m * canopies[id].radius_m) {
        expected.push_back(static_cast<std::int32_t>(id));
      }
    }
    ASSERT_EQ(grid.overlapping(pose, kFootprint), expected) << "pose " << pose.x << ", " << pose.y << ", " << pose.yaw;
    found += static_cast<int>(expected.size());
  }
  EXPECT_GT(found, 500);  // the poses do meet canopies
}

TEST(CanopyGrid, OfAFieldNumbersThePlantsThenTheWeeds) {
  field::Field f;
  f.plants = {testing::hand_plant(1, 0), testing::hand_plant(2, 0)};
  field::Instance weed = testing::hand_plant(5, 1);
  weed.kind = field::InstanceKind::kWeed;
  weed.canopy_radius_m = 0.125;
  f.weeds = {weed};
  const CanopyGrid grid = CanopyGrid::of_field(f);
  ASSERT_EQ(grid.canopies().size(), 3u);
  EXPECT_EQ(grid.canopies()[1].x, 2.0);
  EXPECT_EQ(grid.canopies()[2].x, 5.0);
  EXPECT_EQ(grid.canopies()[2].radius_m, 0.125);
  EXPECT_EQ(grid.overlapping({5, 1, 0}, kFootprint), Ids{2});
}

TEST(BrushCounter, ABrushIsTheStartOfAnOverlap) {
  BrushCounter brushes;
  EXPECT_EQ(brushes.update({}), 0);
  EXPECT_EQ(brushes.update({3}), 1);
  EXPECT_EQ(brushes.update({3}), 0);     // still in it
  EXPECT_EQ(brushes.update({}), 0);      // out
  EXPECT_EQ(brushes.update({3}), 1);     // back in: another brush
  EXPECT_EQ(brushes.update({1, 3, 5}), 2);
  EXPECT_EQ(brushes.update({1, 5}), 0);
  EXPECT_EQ(brushes.total(), 4);
}

TEST(BrushCounter, ARestartInsideACanopyIsNoBrush) {
  BrushCounter brushes;
  EXPECT_EQ(brushes.update({7}), 1);
  brushes.restart({2});
  EXPECT_EQ(brushes.total(), 1);  // kept
  EXPECT_EQ(brushes.update({2}), 0);
  EXPECT_EQ(brushes.update({2, 7}), 1);  // 7 was forgotten by the restart
  brushes.restart({});
  EXPECT_EQ(brushes.update({2}), 1);
  EXPECT_EQ(brushes.total(), 3);
}

}  // namespace
}  // namespace lavender::physics
