#include "lavender/sim/run.h"

#include <chrono>
#include <cmath>
#include <deque>
#include <numbers>

#include <opencv2/imgproc.hpp>

#include "lavender/control/controller.h"
#include "lavender/physics/world.h"
#include "lavender/sim/metrics.h"

namespace lavender::sim {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Accumulates wall time into a field for the scope's duration.
class Stopwatch {
 public:
  explicit Stopwatch(double& into) : into_(into), t0_(Clock::now()) {}
  ~Stopwatch() { into_ += seconds_since(t0_); }

 private:
  double& into_;
  Clock::time_point t0_;
};

cv::Mat resized_nearest(const cv::Mat& img, int w, int h) {
  if (img.empty() || (img.cols == w && img.rows == h)) return img;
  cv::Mat out;
  cv::resize(img, out, {w, h}, 0, 0, cv::INTER_NEAREST);
  return out;
}

geometry::Pose2 start_pose(const geometry::Polyline2& centerline, const StartParams& start, Rng& rng) {
  const double lateral = start.lateral_m.draw(rng);
  const double heading = start.heading_deg.draw(rng) * std::numbers::pi / 180.0;
  const Eigen::Vector2d p = centerline.point_at(start.s_m);
  const Eigen::Vector2d t = centerline.tangent_at(start.s_m);
  const Eigen::Vector2d left(-t.y(), t.x());
  const Eigen::Vector2d xy = p + lateral * left;
  return {xy.x(), xy.y(), geometry::wrap_angle(std::atan2(t.y(), t.x()) + heading)};
}

// The monitors that end a run early (STYLE.md 5, 12).
struct Monitors {
  const MonitorParams& p;
  std::deque<std::pair<double, double>> progress;  // (t, s) over the stuck window
  double no_gap_since_s = -1;

  bool stuck(double t, double s) {
    progress.emplace_back(t, s);
    while (progress.size() > 1 && progress.front().first < t - p.stuck_window_s) progress.pop_front();
    return t >= p.stuck_window_s && s - progress.front().second < p.stuck_progress_m;
  }
  bool row_lost(double t, bool has_gap) {
    if (has_gap) {
      no_gap_since_s = -1;
      return false;
    }
    if (no_gap_since_s < 0) no_gap_since_s = t;
    return t - no_gap_since_s >= p.row_lost_s;
  }
};

}  // namespace

RunResult named_result(const RunPlan& plan) {
  RunResult r;
  r.index = plan.index;
  r.id = plan.id;
  r.type = plan.type;
  r.seed = plan.seed;
  r.corridor = plan.corridor;
  r.config_used = plan.config_used;
  return r;
}

RunResult simulate(const World& world, const RunPlan& plan, render::View& view,
                   perception::Segmenter& segmenter, const ProgressFn& progress) {
  const auto wall0 = Clock::now();
  const ScenarioParams& p = plan.params;
  RunResult r = named_result(plan);

  const field::Corridor& corridor = world.field.corridors.at(static_cast<std::size_t>(plan.corridor));
  const double row_length = corridor.centerline.length();
  Rng rng(plan.seed);
  Rng start_rng = rng.stream("start");
  Rng camera_rng = rng.stream("camera");

  physics::PhysicsWorld physics(world.field, world.robot, p.physics, p.robot);
  control::RowController controller(p.controller);
  const auto ticks_per_frame = static_cast<std::int64_t>(std::llround(p.physics.rate_hz / p.loop.camera_rate_hz));
  const auto latency_ticks = static_cast<std::int64_t>(std::llround(p.loop.latency_s * p.physics.rate_hz));
  const auto limit_ticks = static_cast<std::int64_t>(std::llround(p.monitors.time_limit_s * p.physics.rate_hz));
  const double dt = physics.dt_s();

  const geometry::Pose2 start = start_pose(corridor.centerline, p.start, start_rng);
  physics.set_robot_pose(start);
  // Let the robot settle on its wheels before the clock starts.
  for (int k = 0; k < static_cast<int>(0.25 * p.physics.rate_hz); ++k) physics.step();
  r.events.push_back({0.0, "start", {{"x", start.x}, {"y", start.y}, {"yaw", start.yaw}, {"corridor", plan.corridor}}});
  r.timing.setup_s = seconds_since(wall0);

  // The oracle reads labels and the controller depth: nothing reads colour,
  // so the renderer skips shading, shadows and the colour readback.
  const render::RenderOutputs outputs =
      p.perception.segmenter == "oracle" ? render::RenderOutputs::kDepthLabels : render::RenderOutputs::kAll;
  Monitors monitors{p.monitors, {}, -1};
  std::deque<std::pair<std::int64_t, physics::DriveCommand>> pending;  // (tick it takes effect, command)
  physics::DriveCommand in_force;
  control::Decision last;
  Outcome outcome = Outcome::kTimeout;
  std::string detail;
  double next_progress_s = 1.0;

  for (std::int64_t tick = 0;; ++tick) {
    const double t = static_cast<double>(tick) * dt;
    if (tick % ticks_per_frame == 0) {
      const physics::RobotState& state = physics.robot_state();
      render::RgbdFrame frame;
      {
        Stopwatch w(r.timing.render_s);
        frame = view.render_from_base(state.world_from_base, p.camera, p.lighting.at(t), camera_rng.next_u64(),
                                      outputs);
      }
      cv::Mat mask;
      const int pw = p.perception.width, ph = p.perception.height;
      {
        Stopwatch w(r.timing.segment_s);
        perception::Frame in{frame.rgb, frame.depth_m, frame.label, {}};
        mask = resized_nearest(segmenter.segment(in), pw, ph);
      }
      {
        Stopwatch w(r.timing.control_s);
        last = controller.step(mask, resized_nearest(frame.depth_m, pw, ph));
      }
      ++r.timing.frames;
      pending.emplace_back(tick + latency_ticks, physics::DriveCommand{last.command.v, last.command.omega});
    }
    while (!pending.empty() && pending.front().first <= tick) {
      in_force = pending.front().second;
      pending.pop_front();
      physics.set_command(in_force);
    }
    {
      Stopwatch w(r.timing.physics_s);
      physics.step();
    }
    ++r.timing.ticks;

    const physics::RobotState& state = physics.robot_state();
    const double now = static_cast<double>(tick + 1) * dt;
    Sample s;
    s.tick = tick + 1;
    s.t_s = now;
    s.position = state.world_from_base.translation();
    s.orientation = Eigen::Quaterniond(state.world_from_base.rotation());
    s.pose = state.pose;
    s.v_cmd = in_force.v_mps;
    s.omega_cmd = in_force.omega_radps;
    s.v_meas = state.velocity_in_base.x();
    s.omega_meas = state.yaw_rate_radps;
    const geometry::Projection where = locate(corridor.centerline, {state.pose.x, state.pose.y});
    s.s_m = where.s;
    s.lateral_m = where.lateral;
    if (last.cluster) {
      s.cluster_first = last.cluster->first;
      s.cluster_last = last.cluster->last;
      s.d_px = *last.d_px;
    }
    s.end_of_row = last.end_of_row;
    r.trajectory.push_back(s);

    const physics::StepEvents& ev = physics.events();
    if (ev.new_brushes > 0) r.events.push_back({now, "brush", {{"count", ev.new_brushes}, {"s_m", s.s_m}}});

    // Monitors, in order of precedence.
    if (!state.finite || !std::isfinite(s.s_m)) {
      outcome = Outcome::kDiverged;
      detail = "non-finite physics state";
      break;
    }
    if (!ev.collisions.empty()) {
      const auto& c = ev.collisions.front();
      r.events.push_back({now, "collision", {{"kind", c.kind == field::InstanceKind::kLavender ? "lavender" : "weed"},
                                             {"index", c.index}, {"x", c.point.x()}, {"y", c.point.y()}}});
      outcome = Outcome::kCollision;
      break;
    }
    if (s.s_m >= row_length) {
      outcome = Outcome::kSuccess;
      detail = "passed the row's end";
      break;
    }
    if (std::abs(s.lateral_m) > p.monitors.max_lateral_m) {
      outcome = Outcome::kDiverged;
      detail = "left the corridor";
      break;
    }
    if (tick % ticks_per_frame == 0) {
      if (last.end_of_row) {
        const double to_end = row_length - s.s_m;
        r.events.push_back({now, "end_of_row", {{"s_m", s.s_m}, {"distance_to_end_m", to_end}}});
        outcome = to_end <= p.monitors.end_of_row_distance_m ? Outcome::kSuccess : Outcome::kEarlyEndOfRow;
        detail = "end of row reported " + std::to_string(to_end) + " m before the row's end";
        break;
      }
      if (monitors.row_lost(now, last.cluster.has_value())) {
        outcome = Outcome::kRowLost;
        break;
      }
    }
    if (monitors.stuck(now, s.s_m)) {
      outcome = Outcome::kStuck;
      break;
    }
    if (tick + 1 >= limit_ticks) {
      outcome = Outcome::kTimeout;
      break;
    }
    if (progress && now >= next_progress_s) {
      progress(now);
      next_progress_s += 1.0;
    }
  }

  r.outcome = outcome;
  r.success = outcome == Outcome::kSuccess;
  r.reason = outcome_name(outcome);
  r.sim_seconds = r.trajectory.empty() ? 0.0 : r.trajectory.back().t_s;
  compute_rmse(r.trajectory, row_length, p.loop.rmse_spacing_m, r.metrics);
  r.metrics.path_m = path_length_in_row(r.trajectory, row_length);
  r.metrics.brushes = static_cast<int>(physics.total_brushes());
  r.events.push_back({r.sim_seconds, "termination", {{"reason", r.reason}, {"detail", detail}}});
  r.wall_seconds = seconds_since(wall0);
  return r;
}

}  // namespace lavender::sim
