#include "lavender/sim/coverage.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "lavender/render/camera.h"
#include "lavender/sim/metrics.h"

namespace lavender::sim {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

// The headland DWA within the robot's limits, one decision a camera frame.
control::DwaParams effective_dwa(const ScenarioParams& p) {
  control::DwaParams d = p.coverage->headland.dwa;
  d.v_max = std::min(d.v_max, p.robot.max_speed_mps);
  d.omega_max = std::min(d.omega_max, p.robot.max_yaw_rate_radps);
  d.accel_max = std::min(d.accel_max, p.robot.max_accel_mps2);
  d.yaw_accel_max = std::min(d.yaw_accel_max, p.robot.max_yaw_accel_radps2);
  d.period_s = 1.0 / p.loop.camera_rate_hz;
  return d;
}

ProgressWindow stuck_window(const MonitorParams& p, double start_t_s) {
  return {p.stuck_window_s, p.stuck_progress_m, start_t_s};
}

Eigen::Vector2d xy_of(const RunState& run) {
  const geometry::Pose2& pose = run.physics->robot_state().pose;
  return {pose.x, pose.y};
}

void event(RunState& run, double t_s, const char* from, const char* to) {
  const Mission& m = *run.mission;
  const Eigen::Vector2d xy = xy_of(run);
  run.result.events.push_back({t_s, "handover", {{"from", from}, {"to", to}, {"leg", m.leg},
                                                 {"corridor", m.route.legs[m.leg].corridor}, {"x", xy.x()}, {"y", xy.y()}}});
}

void open_leg(Mission& m, const RunState& run, double t_s, double headland_time_s) {
  const mission::Leg& leg = m.route.legs[m.leg];
  CorridorResult c;
  c.leg = static_cast<int>(m.leg);
  c.corridor = leg.corridor;
  c.direction = leg.direction;
  c.length_m = leg.centerline.length();
  c.t_start_s = t_s;
  c.headland_time_s = headland_time_s;
  c.entry_lateral_m = c.entry_heading_deg = std::nan("");
  if (m.leg > 0) c.entry_xy = xy_of(run);
  m.result.corridors.push_back(c);
  m.leg_first_sample = run.result.trajectory.size();
}

// The current leg's result from its samples since it opened.
void close_leg(Mission& m, const RunState& run, Outcome outcome, MissionPhase phase, double t_s) {
  CorridorResult& c = m.result.corridors.back();
  c.outcome = outcome;
  c.success = outcome == Outcome::kSuccess;
  c.reason = outcome_name(outcome);
  c.phase = phase_name(phase);
  c.t_end_s = t_s;
  const std::vector<Sample> samples(run.result.trajectory.begin() + static_cast<std::ptrdiff_t>(m.leg_first_sample),
                                    run.result.trajectory.end());
  compute_rmse(samples, c.length_m, run.params.loop.rmse_spacing_m, c.metrics);
  c.metrics.path_m = path_length_in_row(samples, c.length_m);
  if (c.success) ++m.result.corridors_completed;
}

// A failure outside the corridors ends the run; the corridor the turn led to
// is listed as not reached, with the phase.
Verdict fail_outside(RunState& run, const TickReading& r, Verdict v) {
  Mission& m = *run.mission;
  const double turn_time = r.t_s - m.result.corridors.back().t_end_s;
  m.result.failed_phase = phase_name(m.phase);
  m.result.headland_time_s += turn_time;
  if (v.check == Check::kCollision) ++m.result.collisions;
  ++m.leg;
  open_leg(m, run, r.t_s, turn_time);
  close_leg(m, run, v.outcome, m.phase, r.t_s);
  return v;
}

void start_turn(RunState& run, double t_s) {
  Mission& m = *run.mission;
  const mission::Turn& turn = m.route.turns[m.leg];
  const double reach = m.dwa.v_max * m.dwa.horizon_s + mission::footprint_reach(m.dwa) + m.dwa.clearance_cap_m + 1.0;
  m.driver.emplace(turn, mission::map_obstacles(*m.field, turn, reach), m.params.headland, m.dwa);
  m.phase = MissionPhase::kLeave;
  m.progress = stuck_window(run.params.monitors, t_s);
  m.blocked_since_s = -1;
  event(run, t_s, "row", "leave");
}

void hand_over_to_row(RunState& run, double t_s) {
  Mission& m = *run.mission;
  const double turn_time = t_s - m.result.corridors.back().t_end_s;
  m.result.headland_time_s += turn_time;
  ++m.result.turns;
  ++m.leg;
  m.phase = MissionPhase::kEntry;
  m.driver.reset();
  open_leg(m, run, t_s, turn_time);
  const ScenarioParams& p = run.params;
  run.row_length_m = m.route.legs[m.leg].centerline.length();
  run.controller = control::RowFollower(p.controller, controller_camera(p.camera, p.perception.width, p.perception.height));
  // The time limit is the whole run's: the new monitors keep the old ones'.
  run.monitors = Monitors(p.monitors, run.row_length_m, run.monitors.limit_ticks(), t_s);
  run.decision = {};
  event(run, t_s, "headland", "entry");
}

// Leave and headland: the mission's own checks and hand-overs.
std::optional<Verdict> monitor_turn(RunState& run, const TickReading& r) {
  Mission& m = *run.mission;
  const mission::HeadlandParams& h = m.params.headland;
  if (!r.finite) return fail_outside(run, r, {Check::kNonFinite, Outcome::kDiverged, "non-finite physics state"});
  if (r.collided) return fail_outside(run, r, {Check::kCollision, Outcome::kCollision, ""});
  const geometry::Pose2 pose = run.physics->robot_state().pose;
  const mission::PathPoint here = m.driver->locate(pose);
  if (std::abs(here.lateral_m) > h.max_path_error_m) {
    return fail_outside(run, r, {Check::kLeftCorridor, Outcome::kDiverged, "left the headland path"});
  }
  if (m.phase == MissionPhase::kLeave && here.s_m >= m.driver->turn().exit_s) {
    m.phase = MissionPhase::kHeadland;
    m.progress = stuck_window(run.params.monitors, r.t_s);
    run.centerline = m.route.legs[m.leg + 1].centerline;  // samples now measure towards the next corridor
    event(run, r.t_s, "leave", "headland");
  }
  if (m.phase == MissionPhase::kHeadland && r.decided) {
    switch (mission::handover_check(m.driver->turn().handover, pose, h)) {
      case mission::Handover::kAligned:
        hand_over_to_row(run, r.t_s);
        return std::nullopt;
      case mission::Handover::kMissed:
        return fail_outside(run, r, {Check::kMissedEntry, Outcome::kMissedEntry,
                                     "passed the hand-over pose of corridor " +
                                         std::to_string(m.route.legs[m.leg + 1].corridor) + " without being aligned"});
      case mission::Handover::kNotYet: break;
    }
  }
  if (m.progress.stalled(r.t_s, here.s_m)) {
    return fail_outside(run, r, {Check::kStuck, Outcome::kStuck,
                                 m.blocked_since_s >= 0 ? "no admissible velocity" : "no progress along the headland path"});
  }
  if (r.tick >= run.monitors.limit_ticks()) return fail_outside(run, r, {Check::kTimeLimit, Outcome::kTimeout, ""});
  return std::nullopt;
}

}  // namespace

std::shared_ptr<Mission> start_mission(const World& world, const RunState& run) {
  const ScenarioParams& p = run.params;
  if (!p.coverage) return nullptr;
  auto m = std::make_shared<Mission>();
  m->field = &world.field;
  m->params = *p.coverage;
  m->route = mission::plan_route(world.field, m->params, "scenario");
  m->dwa = effective_dwa(p);
  const render::Intrinsics k = render::intrinsics(p.camera);
  m->depth_camera = controller_camera(p.camera, k.width, k.height);
  m->result.corridors_planned = static_cast<int>(m->route.legs.size());
  open_leg(*m, run, 0.0, 0.0);
  return m;
}

bool mission_drives(const RunState& run) {
  return run.mission && (run.mission->phase == MissionPhase::kLeave || run.mission->phase == MissionPhase::kHeadland);
}

control::Decision mission_decide(RunState& run) {
  Mission& m = *run.mission;
  const physics::RobotState& state = run.physics->robot_state();
  mission::HeadlandCommand c;
  if (m.phase == MissionPhase::kLeave) {
    c = m.driver->leave(state.pose);
  } else {
    const auto seen = mission::depth_obstacles(run.frame.depth_m, m.depth_camera, state.world_from_base,
                                               m.field->terrain, m.params.headland);
    // The window is around the command in force, not the measured motion: a
    // skid-steer turns at well under its commanded yaw rate (the wheels
    // slip), and a window around the measured rate would never reach the
    // turn's command.
    m.driver->observe(run.in_force.omega_radps, state.yaw_rate_radps);
    c = m.driver->drive(state.pose, run.in_force.v_mps, run.in_force.omega_radps, seen);
  }
  if (!c.admissible) {
    if (m.blocked_since_s < 0) m.blocked_since_s = run.t_s();
  } else {
    m.blocked_since_s = -1;
  }
  control::Decision d;
  d.command = {c.v, c.omega};
  return d;
}

std::optional<Verdict> mission_monitor(RunState& run, const TickReading& r, const std::optional<Verdict>& row_verdict) {
  Mission& m = *run.mission;
  if (m.phase == MissionPhase::kLeave || m.phase == MissionPhase::kHeadland) return monitor_turn(run, r);
  if (m.phase == MissionPhase::kEntry && r.s_m >= m.params.entry_check_m) {
    CorridorResult& c = m.result.corridors.back();
    const Eigen::Vector2d t = run.centerline.tangent_at(r.s_m);
    c.entry_lateral_m = r.lateral_m;
    c.entry_heading_deg =
        geometry::wrap_angle(run.physics->robot_state().pose.yaw - std::atan2(t.y(), t.x())) * kRadToDeg;
    m.phase = MissionPhase::kRow;
  }
  if (!row_verdict) return std::nullopt;
  const MissionPhase where = m.phase;
  close_leg(m, run, row_verdict->outcome, where, r.t_s);
  if (row_verdict->outcome != Outcome::kSuccess) {
    m.result.failed_phase = phase_name(where);
    if (row_verdict->check == Check::kCollision) ++m.result.collisions;
    return row_verdict;
  }
  m.result.corridors.back().row_end_xy = xy_of(run);
  if (row_verdict->check == Check::kEndOfRow) {
    run.result.events.push_back({r.t_s, "end_of_row", {{"s_m", r.s_m}, {"distance_to_end_m", row_verdict->distance_to_end_m},
                                                       {"leg", m.leg}}});
  }
  if (m.leg + 1 == m.route.legs.size()) return row_verdict;  // the last corridor: the field is covered
  start_turn(run, r.t_s);
  return std::nullopt;
}

void finish_mission(Mission& m, RunResult& r, double rmse_spacing_m) {
  Metrics pooled;
  pooled.rmse_spacing_m = rmse_spacing_m;
  double sum_sq = 0, length = 0;
  for (const CorridorResult& c : m.result.corridors) {
    if (c.metrics.rmse_samples > 0) sum_sq += c.metrics.rmse_m * c.metrics.rmse_m * c.metrics.rmse_samples;
    pooled.rmse_samples += c.metrics.rmse_samples;
    pooled.path_m += c.metrics.path_m;
    pooled.max_abs_lateral_m = std::max(pooled.max_abs_lateral_m, c.metrics.max_abs_lateral_m);
    if (c.metrics.rmse_samples > 0) pooled.s_end_m += c.metrics.s_end_m - c.metrics.s_start_m;
  }
  for (const mission::Leg& leg : m.route.legs) length += leg.centerline.length();
  if (pooled.rmse_samples > 0) pooled.rmse_m = std::sqrt(sum_sq / pooled.rmse_samples);
  r.metrics = pooled;
  r.row_length_m = length;
  r.coverage = m.result;
}

}  // namespace lavender::sim
