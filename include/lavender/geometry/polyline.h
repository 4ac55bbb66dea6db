// A 2-D polyline parametrised by arc length: row lines and corridor
// centerlines. Projection gives the arc length of the nearest point and the
// signed lateral offset (positive = left of the direction of travel).
#pragma once

#include <vector>

#include <Eigen/Core>

namespace lavender::geometry {

struct Projection {
  double s = 0;        // arc length of the nearest point on the polyline, m
  double lateral = 0;  // signed distance, positive to the left, m
  Eigen::Vector2d tangent{1, 0};  // unit direction at the nearest point
};

class Polyline2 {
 public:
  Polyline2() = default;
  // At least two points, no two consecutive points equal.
  explicit Polyline2(std::vector<Eigen::Vector2d> points);

  const std::vector<Eigen::Vector2d>& points() const { return points_; }
  double length() const { return cumulative_.empty() ? 0.0 : cumulative_.back(); }

  // Point and unit tangent at arc length s, clamped to [0, length].
  Eigen::Vector2d point_at(double s) const;
  Eigen::Vector2d tangent_at(double s) const;

  // Nearest point. Off the ends, `lateral` is the offset from the end
  // segment's infinite line, and `s` runs below 0 or past length().
  Projection project(const Eigen::Vector2d& p) const;

  // The polyline offset sideways by `offset` m (positive = left), point by point.
  Polyline2 offset(double offset) const;

 private:
  std::size_t segment_at(double s) const;
  std::vector<Eigen::Vector2d> points_;
  std::vector<double> cumulative_;  // arc length at each point
};

}  // namespace lavender::geometry
