// Synthetic RunResults and a small hand-made field for the results tests:
// no simulator needed.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "lavender/field/field.h"
#include "lavender/sim/result.h"

namespace lavender::sim::testing {

// A run along corridor 0 of fake_field(): x from 0.2 m to `length_m`, weaving
// sinusoidally `amplitude_m` around the centerline y = 0.75, one sample per
// 240 Hz tick at 0.5 m/s.
inline RunResult fake_run(int index, double rmse_m, double path_m, bool success = true,
                          Outcome outcome = Outcome::kSuccess, double length_m = 8.0, double amplitude_m = 0.08) {
  RunResult r;
  r.index = index;
  r.id = "run_" + std::to_string(index) + "_seed_" + std::to_string(index + 1);
  r.type = "simulation";
  r.seed = static_cast<std::uint64_t>(index + 1);
  r.corridor = 0;
  r.success = success;
  r.outcome = outcome;
  r.reason = outcome_name(outcome);
  r.metrics.rmse_m = rmse_m;
  r.metrics.rmse_samples = 160;
  r.metrics.path_m = path_m;
  r.metrics.s_start_m = 0.2;
  r.metrics.s_end_m = length_m;
  r.metrics.max_abs_lateral_m = amplitude_m;
  r.metrics.brushes = index;
  const double dt = 1.0 / 240, v = 0.5;
  const int n = static_cast<int>((length_m - 0.2) / (v * dt)) + 1;
  for (int i = 0; i < n; ++i) {
    Sample s;
    s.tick = i;
    s.t_s = i * dt;
    const double x = 0.2 + v * s.t_s, lat = amplitude_m * std::sin(1.3 * x + index);
    s.position = {x, 0.75 + lat, 0.1};
    s.pose = {x, 0.75 + lat, 0.1 * std::cos(1.3 * x + index)};
    s.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(s.pose.yaw, Eigen::Vector3d::UnitZ()));
    s.v_cmd = s.v_meas = v;
    s.omega_cmd = s.omega_meas = 0.01 * i;
    s.s_m = x;
    s.lateral_m = lat;
    s.cluster_first = 90;
    s.cluster_last = 130;
    s.d_px = 0.5;
    s.end_of_row = i == n - 1;
    r.trajectory.push_back(s);
  }
  r.sim_seconds = r.trajectory.back().t_s;
  r.wall_seconds = r.sim_seconds / 20;
  r.timing = {.render_s = 0.5, .segment_s = 0.25, .control_s = 0.01, .physics_s = 0.125, .output_s = 0.0625,
              .setup_s = 1.0, .setup = {.field_s = 0.75, .start_s = 0.25}, .frames = 100, .ticks = n};
  r.events.push_back({1.5, "brush", {{"instance", 3}}});
  r.events.push_back({r.sim_seconds, "termination", {{"reason", r.reason}, {"type", "clash"}}});
  r.config_used = {{"controller", {{"window", 3}, {"v_max", 0.5}}}, {"seed", r.seed}};
  return r;
}

// Three straight rows 1.5 m apart along +x, `length_m` long, plants every
// 0.4 m; corridor 0 between rows 0 and 1 (centerline y = 0.75), corridor 1 above.
inline field::Field fake_field(double length_m = 9) {
  field::Field f;
  f.name = "fake";
  f.row_pitch_m = 1.5;
  f.row_length_m = length_m;
  for (int r = 0; r < 3; ++r) {
    f.rows.push_back({r, geometry::Polyline2({{0, 1.5 * r}, {length_m, 1.5 * r}})});
    for (int k = 0; k * 0.4 <= length_m; ++k) {
      field::Instance p;
      p.position = {0.2 + 0.4 * k, 1.5 * r + 0.03 * std::sin(k), 0};
      p.canopy_radius_m = 0.3 + 0.05 * std::cos(k);
      p.core_radius_m = 0.06;
      p.row = r;
      f.plants.push_back(p);
    }
  }
  for (int c = 0; c < 2; ++c) {
    field::Corridor cor;
    cor.index = c;
    cor.right_row = c;
    cor.left_row = c + 1;
    cor.centerline = geometry::Polyline2({{0, 1.5 * c + 0.75}, {length_m, 1.5 * c + 0.75}});
    f.corridors.push_back(cor);
  }
  return f;
}

}  // namespace lavender::sim::testing
