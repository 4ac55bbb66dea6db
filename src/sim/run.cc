#include "lavender/sim/run.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "lavender/common/stopwatch.h"
#include "lavender/sim/coverage.h"
#include "lavender/sim/metrics.h"
#include "lavender/sim/recorder.h"

namespace lavender::sim {
namespace {

using Clock = std::chrono::steady_clock;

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

std::int64_t ticks_of(double seconds, const physics::PhysicsParams& physics) {
  return static_cast<std::int64_t>(std::llround(seconds * physics.rate_hz));
}

// Checks that `stage` is the one due and makes `then` due next.
void enter(RunState& run, Stage stage, Stage then) {
  if (run.next != stage) {
    throw std::logic_error(std::string("run stage ") + stage_name(stage) + " called while " + stage_name(run.next) +
                           " is due");
  }
  run.next = then;
}

}  // namespace

RunResult named_result(const RunPlan& plan) {
  RunResult r;
  r.index = plan.index;
  r.id = plan.id;
  r.type = plan.type;
  r.seed = plan.seed;
  r.corridor = plan.corridor;
  r.config_used = plan.config_used;
  r.inputs = plan.inputs;
  r.command = plan.command;
  r.metrics.rmse_spacing_m = plan.params.loop.rmse_spacing_m;  // a run that fails before driving has it too
  return r;
}

const char* stage_name(Stage stage) {
  switch (stage) {
    case Stage::kSense: return "sense";
    case Stage::kPerceive: return "perceive";
    case Stage::kDecide: return "decide";
    case Stage::kActuate: return "actuate";
    case Stage::kRecord: return "record";
    case Stage::kMonitor: return "monitor";
    case Stage::kEnded: return "none (the run has ended)";
  }
  return "?";
}

control::CameraGeometry controller_camera(const render::Intrinsics& k, const Eigen::Isometry3d& base_from_camera,
                                          int width, int height) {
  // The controller reads frames resized to the perception size.
  const double sx = static_cast<double>(width) / k.width;
  const double sy = static_cast<double>(height) / k.height;
  return {.fx = k.fx * sx, .fy = k.fy * sy, .cx = k.cx * sx, .cy = k.cy * sy, .base_from_camera = base_from_camera};
}

control::CameraGeometry controller_camera(const render::CameraParams& camera, int width, int height) {
  return controller_camera(render::intrinsics(camera), render::base_from_camera(camera.mount), width, height);
}

RunState start_run(const World& world, const RunPlan& plan) {
  const auto wall0 = Clock::now();
  const ScenarioParams& p = plan.params;
  const field::Corridor& corridor = world.field.corridors.at(static_cast<std::size_t>(plan.corridor));
  const double row_length = corridor.centerline.length();
  Rng rng(plan.seed);
  Rng start_rng = rng.stream("start");

  RunState run{
      .params = p,
      .corridor = plan.corridor,
      .row_length_m = row_length,
      .ticks_per_frame = static_cast<std::int64_t>(std::llround(p.physics.rate_hz / p.loop.camera_rate_hz)),
      // The oracle reads labels and the controller depth: nothing reads
      // colour, so the renderer skips shading, shadows and the colour readback.
      .outputs = p.perception.segmenter == "oracle" ? render::RenderOutputs::kDepthLabels : render::RenderOutputs::kAll,
      .physics = std::make_unique<physics::PhysicsWorld>(
          world.physics_scene ? world.physics_scene : physics::StaticScene::build(world.field), world.robot,
          p.physics, p.robot),
      .controller = control::RowFollower(p.controller, controller_camera(p.camera, p.perception.width, p.perception.height)),
      .camera_rng = rng.stream("camera"),
      .monitors = Monitors(p.monitors, row_length, ticks_of(p.monitors.time_limit_s, p.physics)),
      .commands = LatencyQueue(ticks_of(p.loop.latency_s, p.physics)),
      .odometry = WheelOdometry(world.robot.track_m * p.robot.wheel_separation_multiplier),
      .mission = nullptr,  // below, once the run's state exists
      .centerline = corridor.centerline,
      .result = named_result(plan),
      .wall_start = wall0,
  };

  run.mission = start_mission(world, run);
  const geometry::Pose2 start = start_pose(corridor.centerline, p.start, start_rng);
  run.physics->set_robot_pose(start);
  // Let the robot settle on its wheels before the clock starts.
  for (int k = 0; k < static_cast<int>(0.25 * p.physics.rate_hz); ++k) run.physics->step();
  run.result.events.push_back(
      {0.0, "start", {{"x", start.x}, {"y", start.y}, {"yaw", start.yaw}, {"corridor", plan.corridor}}});
  run.result.timing.setup.start_s = seconds_since(wall0);
  run.result.timing.setup_s = run.result.timing.setup.total();
  return run;
}

void sense(RunState& run, render::View& view) {
  enter(run, Stage::kSense, Stage::kPerceive);
  run.camera_tick = run.tick % run.ticks_per_frame == 0;
  if (!run.camera_tick) return;
  Stopwatch w(run.result.timing.render_s);
  run.frame = view.render_from_base(run.physics->robot_state().world_from_base, run.params.camera,
                                    run.params.lighting.at(run.t_s()), run.camera_rng.next_u64(), run.outputs);
}

void perceive(RunState& run, perception::Segmenter& segmenter) {
  enter(run, Stage::kPerceive, Stage::kDecide);
  if (!run.camera_tick) return;
  // Off the rows nothing reads a mask: the headland is driven on the map and
  // the depth image. Segmenters keep no state between frames, so skipping
  // these changes no later mask.
  if (mission_drives(run)) {
    run.mask.release();
    return;
  }
  Stopwatch w(run.result.timing.segment_s);
  const perception::Frame in{run.frame.rgb, run.frame.depth_m, run.frame.label, {}};
  run.mask = resized_nearest(segmenter.segment(in), run.params.perception.width, run.params.perception.height);
}

void decide(RunState& run) {
  enter(run, Stage::kDecide, Stage::kActuate);
  if (!run.camera_tick) return;
  {
    Stopwatch w(run.result.timing.control_s);
    run.decision = mission_drives(run)
                       ? mission_decide(run)
                       : run.controller.step(run.mask,
                                             resized_nearest(run.frame.depth_m, run.params.perception.width,
                                                             run.params.perception.height),
                                             run.odometry.state().pose);
  }
  ++run.result.timing.frames;
  run.commands.push(run.tick, physics::DriveCommand{run.decision.command.v, run.decision.command.omega});
}

void actuate(RunState& run) {
  enter(run, Stage::kActuate, Stage::kRecord);
  if (const auto due = run.commands.take_due(run.tick)) {
    run.in_force = *due;
    run.physics->set_command(run.in_force);
  }
  {
    Stopwatch w(run.result.timing.physics_s);
    run.physics->step();
  }
  run.odometry.update(run.physics->robot_state().wheels_measured, run.physics->dt_s());
  ++run.result.timing.ticks;
  ++run.tick;
}

void record(RunState& run) {
  enter(run, Stage::kRecord, Stage::kMonitor);
  const physics::RobotState& state = run.physics->robot_state();
  Sample s;
  s.tick = run.tick;
  s.t_s = run.t_s();
  s.position = state.world_from_base.translation();
  s.orientation = Eigen::Quaterniond(state.world_from_base.rotation());
  s.pose = state.pose;
  s.v_cmd = run.in_force.v_mps;
  s.omega_cmd = run.in_force.omega_radps;
  s.v_meas = state.velocity_in_base.x();
  s.omega_meas = state.yaw_rate_radps;
  const geometry::Projection where = locate(run.centerline, {state.pose.x, state.pose.y});
  s.s_m = where.s;
  s.lateral_m = where.lateral;
  if (run.decision.cluster) {
    s.cluster_first = run.decision.cluster->first;
    s.cluster_last = run.decision.cluster->last;
    s.d_px = *run.decision.d_px;
  }
  s.end_of_row = run.decision.end_of_row;
  if (run.mission) {
    // The leg s and lateral are measured along: on the headland, the next one.
    s.leg = static_cast<int>(run.mission->leg) + (run.mission->phase == MissionPhase::kHeadland ? 1 : 0);
    s.phase = run.mission->phase;
  }
  run.result.trajectory.push_back(s);

  const physics::StepEvents& ev = run.physics->events();
  if (ev.new_brushes > 0) run.result.events.push_back({s.t_s, "brush", {{"count", ev.new_brushes}, {"s_m", s.s_m}}});
}

void monitor(RunState& run) {
  enter(run, Stage::kMonitor, Stage::kSense);
  const Sample& s = run.result.trajectory.back();
  const physics::StepEvents& ev = run.physics->events();
  const TickReading reading{.tick = run.tick,
                            .t_s = s.t_s,
                            .s_m = s.s_m,
                            .lateral_m = s.lateral_m,
                            .finite = run.physics->robot_state().finite,
                            .collided = !ev.collisions.empty(),
                            .decided = run.camera_tick,
                            .end_of_row = run.decision.end_of_row,
                            .row_seen = run.decision.row_seen()};
  if (!run.mission) {
    run.verdict = run.monitors.check(reading);
  } else {
    // Off the rows the row's monitors have nothing to watch.
    const std::optional<Verdict> row = mission_drives(run) ? std::nullopt : run.monitors.check(reading);
    run.verdict = mission_monitor(run, reading, row);
  }
  if (!run.verdict) return;
  run.next = Stage::kEnded;
  if (run.verdict->check == Check::kCollision) {
    const auto& c = ev.collisions.front();
    run.result.events.push_back({s.t_s, "collision", {{"kind", c.kind == field::InstanceKind::kLavender ? "lavender" : "weed"},
                                                      {"index", c.index}, {"x", c.point.x()}, {"y", c.point.y()}}});
  } else if (run.verdict->check == Check::kEndOfRow && !run.mission) {  // a mission logs its own
    run.result.events.push_back(
        {s.t_s, "end_of_row", {{"s_m", s.s_m}, {"distance_to_end_m", run.verdict->distance_to_end_m}}});
  }
}

bool step(RunState& run, render::View& view, perception::Segmenter& segmenter) {
  sense(run, view);
  perceive(run, segmenter);
  decide(run);
  actuate(run);
  record(run);
  monitor(run);
  return !run.ended();
}

RunResult finish(RunState&& run) {
  if (!run.verdict) throw std::logic_error("finish: the run has not ended");
  RunResult r = std::move(run.result);
  r.outcome = run.verdict->outcome;
  r.success = r.outcome == Outcome::kSuccess;
  r.reason = outcome_name(r.outcome);
  r.sim_seconds = r.trajectory.empty() ? 0.0 : r.trajectory.back().t_s;
  r.row_length_m = run.row_length_m;
  if (run.mission) {
    finish_mission(*run.mission, r, run.params.loop.rmse_spacing_m);
  } else {
    compute_rmse(r.trajectory, run.row_length_m, run.params.loop.rmse_spacing_m, r.metrics);
    r.metrics.path_m = path_length_in_row(r.trajectory, run.row_length_m);
  }
  r.metrics.brushes = static_cast<int>(run.physics->total_brushes());
  r.events.push_back({r.sim_seconds, "termination", {{"reason", r.reason}, {"detail", run.verdict->detail}}});
  r.wall_seconds = seconds_since(run.wall_start);
  return r;
}

namespace {

// Calls `progress` about once per simulated second.
class ProgressEvery {
 public:
  explicit ProgressEvery(const ProgressFn& progress) : progress_(progress) {}
  void operator()(const RunState& run) {
    if (progress_ && run.t_s() >= next_s_) {
      progress_(run.t_s());
      next_s_ += 1.0;
    }
  }

 private:
  const ProgressFn& progress_;
  double next_s_ = 1.0;
};

}  // namespace

RunResult simulate(const World& world, const RunPlan& plan, render::View& view,
                   perception::Segmenter& segmenter, const ProgressFn& progress) {
  RunState run = start_run(world, plan);
  ProgressEvery report(progress);
  while (step(run, view, segmenter)) report(run);
  return finish(std::move(run));
}

RunResult simulate_recorded(const World& world, const RunPlan& plan, render::View& view,
                            perception::Segmenter& segmenter, Recorders& recorders, const ProgressFn& progress) {
  RunState run = start_run(world, plan);
  for (auto& r : recorders) r->begin(world, run);
  const auto after = [&](Stage stage) {
    for (auto& r : recorders) r->after(stage, world, run);
  };
  ProgressEvery report(progress);
  for (;;) {
    sense(run, view);
    after(Stage::kSense);
    perceive(run, segmenter);
    after(Stage::kPerceive);
    decide(run);
    after(Stage::kDecide);
    actuate(run);
    after(Stage::kActuate);
    record(run);
    after(Stage::kRecord);
    monitor(run);
    after(Stage::kMonitor);
    if (run.ended()) break;
    report(run);
  }
  RunResult result = finish(std::move(run));
  for (auto& r : recorders) r->end(result);
  return result;
}

}  // namespace lavender::sim
