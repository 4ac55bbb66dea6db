#include "lavender/geometry/polyline.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace lavender::geometry {
namespace {

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

}  // namespace

Polyline2::Polyline2(std::vector<Eigen::Vector2d> points) : points_(std::move(points)) {
  if (points_.size() < 2) throw std::invalid_argument("Polyline2 needs at least two points");
  cumulative_.reserve(points_.size());
  cumulative_.push_back(0.0);
  for (std::size_t i = 1; i < points_.size(); ++i) {
    const double step = (points_[i] - points_[i - 1]).norm();
    if (!(step > 0)) throw std::invalid_argument("Polyline2 has two equal consecutive points");
    cumulative_.push_back(cumulative_.back() + step);
  }
}

std::size_t Polyline2::segment_at(double s) const {
  // The segment i spans [cumulative_[i], cumulative_[i + 1]].
  const auto it = std::upper_bound(cumulative_.begin(), cumulative_.end(), s);
  const auto i = static_cast<std::size_t>(std::max<std::ptrdiff_t>(it - cumulative_.begin() - 1, 0));
  return std::min(i, points_.size() - 2);
}

Eigen::Vector2d Polyline2::point_at(double s) const {
  s = std::clamp(s, 0.0, length());
  const std::size_t i = segment_at(s);
  const double t = (s - cumulative_[i]) / (cumulative_[i + 1] - cumulative_[i]);
  return points_[i] + t * (points_[i + 1] - points_[i]);
}

Eigen::Vector2d Polyline2::tangent_at(double s) const {
  const std::size_t i = segment_at(std::clamp(s, 0.0, length()));
  return (points_[i + 1] - points_[i]).normalized();
}

Projection Polyline2::project(const Eigen::Vector2d& p) const {
  Projection best;
  double best_dist = std::numeric_limits<double>::infinity();
  const std::size_t last = points_.size() - 2;
  for (std::size_t i = 0; i <= last; ++i) {
    const Eigen::Vector2d a = points_[i];
    const Eigen::Vector2d seg = points_[i + 1] - a;
    const double len = cumulative_[i + 1] - cumulative_[i];
    const Eigen::Vector2d dir = seg / len;
    double t = (p - a).dot(dir);
    // The end segments extend past the ends, so points beyond them project.
    const double lo = (i == 0) ? -std::numeric_limits<double>::infinity() : 0.0;
    const double hi = (i == last) ? std::numeric_limits<double>::infinity() : len;
    t = std::clamp(t, lo, hi);
    const Eigen::Vector2d q = a + t * dir;
    const double dist = (p - q).norm();
    if (dist < best_dist) {
      best_dist = dist;
      best.s = cumulative_[i] + t;
      best.tangent = dir;
      best.lateral = cross(dir, p - a);
    }
  }
  return best;
}

Polyline2 Polyline2::offset(double offset) const {
  std::vector<Eigen::Vector2d> out;
  out.reserve(points_.size());
  for (std::size_t i = 0; i < points_.size(); ++i) {
    // Average the directions of the segments that meet at point i.
    Eigen::Vector2d dir = Eigen::Vector2d::Zero();
    if (i > 0) dir += (points_[i] - points_[i - 1]).normalized();
    if (i + 1 < points_.size()) dir += (points_[i + 1] - points_[i]).normalized();
    dir.normalize();
    out.push_back(points_[i] + offset * Eigen::Vector2d(-dir.y(), dir.x()));
  }
  return Polyline2(std::move(out));
}

}  // namespace lavender::geometry
