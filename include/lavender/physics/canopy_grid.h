// Canopies and the brush test: plain 2-D geometry, no Bullet.
//
// A canopy (a plant's or a weed's foliage, Instance::canopy_radius_m) is a
// circle on the ground. The robot brushes it when the circle starts to
// overlap the robot's footprint: the planar bounds of its collision shapes, a
// box in the base frame that turns with the robot. Brushes are counted, not
// failures (docs/metrics.md).
//
// CanopyGrid files the circles in square cells so that a test looks only at
// the cells within reach of the robot: a grid lookup a tick where ~2,000
// circles, or as many Bullet ghost objects, would cost a test each.
// BrushCounter turns the overlaps of successive ticks into brushes.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "lavender/field/field.h"
#include "lavender/geometry/pose.h"

namespace lavender::physics {

struct Canopy {
  double x = 0, y = 0;  // centre, world, m
  double radius_m = 0;
};

class CanopyGrid {
 public:
  static constexpr double kCell_m = 1.0;

  CanopyGrid() = default;  // no canopies
  // Ids index `canopies` as given.
  explicit CanopyGrid(std::vector<Canopy> canopies);
  // The field's plants, then its weeds: id i < plants.size() is plants[i],
  // the others weeds[i - plants.size()].
  static CanopyGrid of_field(const field::Field& field);

  // The canopies that overlap `footprint` (a box in the base frame; its z is
  // ignored) with the base at `pose`, ids ascending. A circle that only
  // touches the box (distance == radius) does not overlap it.
  std::vector<std::int32_t> overlapping(const geometry::Pose2& pose, const Eigen::AlignedBox2d& footprint) const;

  const std::vector<Canopy>& canopies() const { return canopies_; }
  bool empty() const { return canopies_.empty(); }

 private:
  std::vector<Canopy> canopies_;
  std::vector<std::vector<std::int32_t>> cells_;  // ids per cell, row-major from (x0_, y0_)
  double x0_ = 0, y0_ = 0;                         // the lowest canopy centre on each axis
  double max_radius_m_ = 0;
  int nx_ = 0, ny_ = 0;
};

// Brushes from one tick's overlaps to the next: a canopy that overlaps now
// and did not at the last update is a brush; leaving and coming back is
// another.
class BrushCounter {
 public:
  // `now`: the canopies overlapping now, ids ascending (as overlapping()
  // gives them). Returns the brushes that started with this update.
  int update(std::vector<std::int32_t> now);
  // A new start: `now` overlaps without counting as brushes (starting inside
  // a canopy is not a brush). The total is kept.
  void restart(std::vector<std::int32_t> now);

  std::int64_t total() const { return total_; }

 private:
  std::vector<std::int32_t> touching_;  // ids, ascending
  std::int64_t total_ = 0;
};

}  // namespace lavender::physics
