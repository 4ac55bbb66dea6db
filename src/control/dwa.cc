#include "lavender/control/dwa.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace lavender::control {
namespace {

// The least distance from the footprint's circles at `pose` to any obstacle,
// or clearance_cap_m when every obstacle is farther (beyond the cap nothing
// scores better, and nothing is inadmissible).
double clearance_at(const geometry::Pose2& pose, const std::vector<Obstacle>& obstacles, const DwaParams& p) {
  double least = p.clearance_cap_m;
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  for (const double offset : p.footprint_offsets_m) {
    const double x = pose.x + offset * c, y = pose.y + offset * s;
    for (const Obstacle& o : obstacles) {
      // Squared distances first: most obstacles are beyond the least so far.
      const double dx = o.x - x, dy = o.y - y, reach = least + o.radius_m + p.robot_radius_m;
      if (reach > 0 && dx * dx + dy * dy >= reach * reach) continue;
      least = std::min(least, std::sqrt(dx * dx + dy * dy) - o.radius_m - p.robot_radius_m);
    }
  }
  return least;
}

struct Rollout {
  geometry::Pose2 end;
  double clearance_m = 0;  // least along the arc, the start included
  bool admissible = false;
};

// A constant (v, omega) arc from `pose`, checked every rollout_dt_s.
Rollout roll_out(const geometry::Pose2& pose, double v, double omega, const std::vector<Obstacle>& obstacles,
                 const DwaParams& p) {
  Rollout r{pose, clearance_at(pose, obstacles, p), false};
  // Touching already: nothing is admissible. Inside the margin: arcs that get
  // no nearer than now are, so that the robot can leave it.
  if (r.clearance_m < 0) return r;
  const double least_allowed = std::min(p.min_clearance_m, r.clearance_m) - 1e-9;
  const int steps = std::max(1, static_cast<int>(std::ceil(p.horizon_s / p.rollout_dt_s)));
  const double dt = p.horizon_s / steps;
  geometry::Pose2 at = pose;
  for (int k = 0; k < steps; ++k) {
    if (std::abs(omega) < 1e-9) {
      at.x += v * dt * std::cos(at.yaw);
      at.y += v * dt * std::sin(at.yaw);
    } else {  // the exact arc
      const double yaw1 = at.yaw + omega * dt;
      at.x += v / omega * (std::sin(yaw1) - std::sin(at.yaw));
      at.y -= v / omega * (std::cos(yaw1) - std::cos(at.yaw));
      at.yaw = yaw1;
    }
    r.clearance_m = std::min(r.clearance_m, clearance_at(at, obstacles, p));
    // Nearer than min_clearance_m within the horizon: not admissible
    // (collision-free over the horizon is also room to stop: at v_max the
    // braking distance v^2 / 2a is well inside v * horizon).
    if (r.clearance_m < least_allowed) return r;
  }
  r.end = at;
  r.end.yaw = geometry::wrap_angle(at.yaw);
  r.admissible = true;
  return r;
}

// `count` values evenly across [lo, hi], both included (one value when they meet).
std::vector<double> samples(double lo, double hi, int count) {
  if (hi - lo < 1e-12) return {lo};
  std::vector<double> out(count);
  for (int k = 0; k < count; ++k) out[k] = lo + (hi - lo) * k / (count - 1);
  return out;
}

}  // namespace

std::optional<DwaCommand> dwa_step(const geometry::Pose2& pose, double v_now, double omega_now,
                                   const geometry::Pose2& goal, const std::vector<Obstacle>& obstacles,
                                   const DwaParams& p, const geometry::Polyline2* path) {
  // The dynamic window: reachable within one period, inside the limits.
  const double v_lo = std::clamp(v_now - p.accel_max * p.period_s, 0.0, p.v_max);
  const double v_hi = std::clamp(v_now + p.accel_max * p.period_s, 0.0, p.v_max);
  const double w_lo = std::clamp(omega_now - p.yaw_accel_max * p.period_s, -p.omega_max, p.omega_max);
  const double w_hi = std::clamp(omega_now + p.yaw_accel_max * p.period_s, -p.omega_max, p.omega_max);

  std::optional<DwaCommand> best;
  double best_score = -std::numeric_limits<double>::infinity();
  for (const double v : samples(v_lo, v_hi, p.v_samples)) {
    for (const double omega : samples(w_lo, w_hi, p.omega_samples)) {
      const Rollout r = roll_out(pose, v, p.yaw_response * omega, obstacles, p);
      if (!r.admissible) continue;
      const double bearing = std::atan2(goal.y - r.end.y, goal.x - r.end.x);
      const double distance = std::hypot(goal.x - r.end.x, goal.y - r.end.y);
      const double score = -p.heading_weight * std::abs(geometry::wrap_angle(bearing - r.end.yaw)) -
                           p.goal_heading_weight * std::abs(geometry::wrap_angle(goal.yaw - r.end.yaw)) -
                           (path != nullptr && p.path_weight > 0
                                ? p.path_weight * std::abs(path->project({r.end.x, r.end.y}).lateral)
                                : 0.0) -
                           p.distance_weight * distance +
                           p.clearance_weight * std::min(r.clearance_m, p.clearance_cap_m) + p.speed_weight * v;
      if (score > best_score) {  // strictly: ties keep the earlier (slower, more clockwise) sample
        best_score = score;
        best = DwaCommand{v, omega, r.clearance_m};
      }
    }
  }
  return best;
}

}  // namespace lavender::control
