#include "lavender/mission/headland.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace lavender::mission {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr double kBorderStepM = 0.25;

Eigen::Vector2d unit(double yaw) { return {std::cos(yaw), std::sin(yaw)}; }

}  // namespace

double footprint_reach(const control::DwaParams& dwa) {
  double far = 0;
  for (double o : dwa.footprint_offsets_m) far = std::max(far, std::abs(o));
  return far + dwa.robot_radius_m;
}

Handover handover_check(const geometry::Pose2& handover, const geometry::Pose2& robot, const HeadlandParams& p) {
  const Eigen::Vector2d axis = unit(handover.yaw);
  const Eigen::Vector2d d(robot.x - handover.x, robot.y - handover.y);
  const double along = axis.dot(d);
  const double lateral = axis.x() * d.y() - axis.y() * d.x();
  const double heading = geometry::wrap_angle(robot.yaw - handover.yaw);
  if (std::abs(along) <= p.handover_window_m && std::abs(lateral) <= p.handover_lateral_m &&
      std::abs(heading) <= p.handover_heading_deg * kDegToRad) {
    return Handover::kAligned;
  }
  return along > p.handover_window_m ? Handover::kMissed : Handover::kNotYet;
}

std::vector<control::Obstacle> map_obstacles(const field::Field& field, const Turn& turn, double reach_m) {
  Eigen::AlignedBox2d box;
  for (const auto& p : turn.path.points()) box.extend(p);
  box = Eigen::AlignedBox2d(box.min() - Eigen::Vector2d::Constant(reach_m), box.max() + Eigen::Vector2d::Constant(reach_m));
  std::vector<control::Obstacle> out;
  const auto add = [&](const field::Instance& i) {
    const Eigen::Vector2d xy = i.position.head<2>();
    if (box.contains(xy)) out.push_back({xy.x(), xy.y(), std::max(i.canopy_radius_m, i.core_radius_m)});
  };
  for (const auto& plant : field.plants) add(plant);
  for (const auto& weed : field.weeds) {
    if (weed.blocking) add(weed);
  }
  const field::Terrain& t = field.terrain;
  const double x0 = t.origin_x_m, x1 = t.origin_x_m + (t.nx - 1) * t.cell_m;
  const double y0 = t.origin_y_m, y1 = t.origin_y_m + (t.ny - 1) * t.cell_m;
  const auto border = [&](Eigen::Vector2d a, Eigen::Vector2d b) {
    const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / kBorderStepM)));
    for (int k = 0; k < n; ++k) {
      const Eigen::Vector2d p = a + (b - a) * (static_cast<double>(k) / n);
      if (box.contains(p)) out.push_back({p.x(), p.y(), 0.0});
    }
  };
  border({x0, y0}, {x1, y0});
  border({x1, y0}, {x1, y1});
  border({x1, y1}, {x0, y1});
  border({x0, y1}, {x0, y0});
  return out;
}

std::vector<control::Obstacle> depth_obstacles(const cv::Mat& depth_m, const control::CameraGeometry& camera,
                                               const Eigen::Isometry3d& world_from_base,
                                               const field::Terrain& terrain, const HeadlandParams& p) {
  std::vector<std::pair<long, long>> cells;
  if (depth_m.empty() || p.depth_range_m <= 0) return {};
  const Eigen::Isometry3d world_from_camera = world_from_base * camera.base_from_camera;
  for (int i = 0; i < depth_m.rows; i += p.depth_stride_px) {
    const auto* d = depth_m.ptr<float>(i);
    const double z_per_depth = -(i + 0.5 - camera.cy) / camera.fy;
    for (int j = 0; j < depth_m.cols; j += p.depth_stride_px) {
      const double x = d[j];
      if (!(x > 0) || x > p.depth_range_m) continue;
      // The camera frame here is x along the optical axis, y left, z up (as control/robust.h reads it).
      const Eigen::Vector3d w = world_from_camera * Eigen::Vector3d(x, -(j + 0.5 - camera.cx) / camera.fx * x,
                                                                    z_per_depth * x);
      if (w.z() - terrain.height_at(w.x(), w.y()) < p.depth_min_height_m) continue;
      cells.emplace_back(static_cast<long>(std::floor(w.x() / p.depth_cell_m)),
                         static_cast<long>(std::floor(w.y() / p.depth_cell_m)));
    }
  }
  // Sorted: the same obstacles in the same order every time.
  std::sort(cells.begin(), cells.end());
  cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
  std::vector<control::Obstacle> out;
  out.reserve(cells.size());
  const double radius = p.depth_cell_m * std::numbers::sqrt2 / 2;
  for (const auto& [ix, iy] : cells) out.push_back({(ix + 0.5) * p.depth_cell_m, (iy + 0.5) * p.depth_cell_m, radius});
  return out;
}

HeadlandDriver::HeadlandDriver(const Turn& turn, std::vector<control::Obstacle> map_obstacles,
                               const HeadlandParams& params, const control::DwaParams& dwa)
    : turn_(turn), map_(std::move(map_obstacles)), params_(params), dwa_(dwa) {
  const auto& pts = turn_.path.points();
  cumulative_.resize(pts.size(), 0.0);
  for (std::size_t k = 1; k < pts.size(); ++k) cumulative_[k] = cumulative_[k - 1] + (pts[k] - pts[k - 1]).norm();
  progress_m_ = -1e9;  // the first locate searches from the start
}

PathPoint HeadlandDriver::locate(const geometry::Pose2& pose) {
  const auto& pts = turn_.path.points();
  const Eigen::Vector2d at(pose.x, pose.y);
  // Only segments near the last place: back a little, forward a few metres.
  const double lo = progress_m_ - 0.5, hi = progress_m_ < -1e8 ? 3.0 : progress_m_ + 2.0;
  double best_d = std::numeric_limits<double>::infinity();
  PathPoint best;
  for (std::size_t k = 0; k + 1 < pts.size(); ++k) {
    if (cumulative_[k + 1] < lo || cumulative_[k] > hi) continue;
    const Eigen::Vector2d a = pts[k], seg = pts[k + 1] - pts[k];
    const double len = seg.norm();
    double u = seg.dot(at - a) / (len * len);
    u = k == 0 ? std::min(u, 1.0) : std::clamp(u, 0.0, 1.0);  // before the start: on the first segment's line
    const Eigen::Vector2d nearest = a + u * seg;
    const double dist = (at - nearest).norm();
    if (dist < best_d) {
      best_d = dist;
      const Eigen::Vector2d t = seg / len;
      best.s_m = cumulative_[k] + u * len;
      best.lateral_m = t.x() * (at - nearest).y() - t.y() * (at - nearest).x();
      best.heading_error_rad = geometry::wrap_angle(pose.yaw - std::atan2(t.y(), t.x()));
    }
  }
  progress_m_ = std::max(progress_m_, best.s_m);
  return best;
}

void HeadlandDriver::observe(double omega_commanded, double omega_measured) {
  if (std::abs(omega_commanded) < 0.2) return;  // too little turn to tell slip from noise
  const double ratio = std::clamp(omega_measured / omega_commanded, 0.2, 1.0);
  dwa_.yaw_response += 0.1 * (ratio - dwa_.yaw_response);
}

HeadlandCommand HeadlandDriver::leave(const geometry::Pose2& pose) {
  const PathPoint here = locate(pose);
  const Eigen::Vector2d goal = turn_.path.point_at(std::max(0.0, here.s_m + params_.lookahead_m));
  const double bearing = std::atan2(goal.y() - pose.y, goal.x() - pose.x);
  const double alpha = geometry::wrap_angle(bearing - pose.yaw);
  const double distance = std::hypot(goal.x() - pose.x, goal.y() - pose.y);
  const double v = dwa_.v_max;
  const double omega = std::clamp(2 * v * std::sin(alpha) / std::max(distance, 1e-3), -dwa_.omega_max, dwa_.omega_max);
  return {v, omega, true, 0.0};
}

HeadlandCommand HeadlandDriver::drive(const geometry::Pose2& pose, double v_now, double omega_now,
                                      const std::vector<control::Obstacle>& seen) {
  const PathPoint here = locate(pose);
  const double s_goal = here.s_m + params_.lookahead_m;
  const Eigen::Vector2d goal_xy = turn_.path.point_at(s_goal), tangent = turn_.path.tangent_at(s_goal);
  const geometry::Pose2 goal{goal_xy.x(), goal_xy.y(), std::atan2(tangent.y(), tangent.x())};
  // Only obstacles within an arc's reach and the clearance cap matter.
  const double reach = dwa_.v_max * dwa_.horizon_s + footprint_reach(dwa_) + dwa_.clearance_cap_m;
  const auto within = [&](const control::Obstacle& o) { return std::hypot(o.x - pose.x, o.y - pose.y) - o.radius_m < reach; };
  std::vector<control::Obstacle> near;
  for (const auto& o : map_) {
    if (within(o)) near.push_back(o);
  }
  const std::size_t mapped = near.size();
  // A depth cell inside a mapped obstacle adds nothing: the map has it.
  for (const auto& o : seen) {
    if (!within(o)) continue;
    const bool known = std::any_of(near.begin(), near.begin() + static_cast<std::ptrdiff_t>(mapped), [&](const auto& m) {
      return std::hypot(o.x - m.x, o.y - m.y) + o.radius_m <= m.radius_m + 0.05;
    });
    if (!known) near.push_back(o);
  }
  const auto chosen = control::dwa_step(pose, v_now, omega_now, goal, near, dwa_, &turn_.path);
  if (!chosen) return {0.0, 0.0, false, 0.0};
  return {chosen->v, chosen->omega, true, chosen->clearance_m};
}

}  // namespace lavender::mission
