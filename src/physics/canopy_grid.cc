#include "lavender/physics/canopy_grid.h"

#include <algorithm>
#include <cmath>

namespace lavender::physics {

CanopyGrid::CanopyGrid(std::vector<Canopy> canopies) : canopies_(std::move(canopies)) {
  if (canopies_.empty()) return;
  double x1 = -1e300, y1 = -1e300;
  x0_ = y0_ = 1e300;
  for (const auto& c : canopies_) {
    x0_ = std::min(x0_, c.x);
    y0_ = std::min(y0_, c.y);
    x1 = std::max(x1, c.x);
    y1 = std::max(y1, c.y);
    max_radius_m_ = std::max(max_radius_m_, c.radius_m);
  }
  nx_ = static_cast<int>((x1 - x0_) / kCell_m) + 1;
  ny_ = static_cast<int>((y1 - y0_) / kCell_m) + 1;
  cells_.resize(static_cast<std::size_t>(nx_) * ny_);
  for (std::size_t id = 0; id < canopies_.size(); ++id) {
    const int ix = static_cast<int>((canopies_[id].x - x0_) / kCell_m);
    const int iy = static_cast<int>((canopies_[id].y - y0_) / kCell_m);
    cells_[static_cast<std::size_t>(iy) * nx_ + ix].push_back(static_cast<std::int32_t>(id));
  }
}

CanopyGrid CanopyGrid::of_field(const field::Field& field) {
  std::vector<Canopy> canopies;
  canopies.reserve(field.plants.size() + field.weeds.size());
  for (const auto* list : {&field.plants, &field.weeds}) {
    for (const auto& in : *list) canopies.push_back({in.position.x(), in.position.y(), in.canopy_radius_m});
  }
  return CanopyGrid(std::move(canopies));
}

std::vector<std::int32_t> CanopyGrid::overlapping(const geometry::Pose2& pose,
                                                  const Eigen::AlignedBox2d& footprint) const {
  std::vector<std::int32_t> now;
  if (canopies_.empty()) return now;
  const Eigen::Vector2d lo = footprint.min();
  const Eigen::Vector2d hi = footprint.max();
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  // Radius of the footprint about the base origin, plus the largest canopy:
  // every cell holding a centre that close.
  const double reach = std::max({lo.norm(), hi.norm(), Eigen::Vector2d(lo.x(), hi.y()).norm(),
                                 Eigen::Vector2d(hi.x(), lo.y()).norm()}) + max_radius_m_;
  const int ix0 = std::max(0, int(std::floor((pose.x - reach - x0_) / kCell_m)));
  const int iy0 = std::max(0, int(std::floor((pose.y - reach - y0_) / kCell_m)));
  const int ix1 = std::min(nx_ - 1, int(std::floor((pose.x + reach - x0_) / kCell_m)));
  const int iy1 = std::min(ny_ - 1, int(std::floor((pose.y + reach - y0_) / kCell_m)));
  for (int iy = iy0; iy <= iy1; ++iy) {
    for (int ix = ix0; ix <= ix1; ++ix) {
      for (const std::int32_t id : cells_[static_cast<std::size_t>(iy) * nx_ + ix]) {
        const Canopy& canopy = canopies_[id];
        // The circle's centre in the base frame, against the footprint box.
        const double dx = canopy.x - pose.x, dy = canopy.y - pose.y;
        const Eigen::Vector2d p(c * dx + s * dy, -s * dx + c * dy);
        const Eigen::Vector2d nearest = p.cwiseMax(lo).cwiseMin(hi);
        if ((p - nearest).squaredNorm() < canopy.radius_m * canopy.radius_m) now.push_back(id);
      }
    }
  }
  // Cells are visited row by row: ids come out of order.
  std::sort(now.begin(), now.end());
  return now;
}

int BrushCounter::update(std::vector<std::int32_t> now) {
  int started = 0;
  for (const std::int32_t id : now) {
    if (!std::binary_search(touching_.begin(), touching_.end(), id)) ++started;
  }
  total_ += started;
  touching_ = std::move(now);
  return started;
}

void BrushCounter::restart(std::vector<std::int32_t> now) { touching_ = std::move(now); }

}  // namespace lavender::physics
