// The row followers' parameters (docs/controller.md#parameters). Keys are
// the config keys under `controller.`: the paper's, `mode`, and the robust
// follower's under `controller.robust.`.
#pragma once

#include <optional>
#include <string>

#include "lavender/config/visit.h"
#include "lavender/external/params.h"

namespace lavender::control {

// The robust follower's own keys (robust.h; docs/controller.md#robust). The
// defaults were measured on varied 8-10 m rows (docs/controller.md).
struct RobustParams {
  // Crop farther ahead of the base than this is ignored (unless wide rows
  // need more: band_span_m): past 2.5 m a canopy edge is a few pixels wide
  // and a curve bends the line fit.
  double range_m = 2.5;
  // The pure-pursuit target lies on the centre line this far ahead of the
  // base, near the rows' part that the camera sees (from about 1.1 m), where
  // the fitted offset is surest; nearer targets lean on the fitted direction,
  // which is noisier (on 30 varied rows with the network: RMSE 0.042 m at
  // 1.5 m with the gain 1.5, 0.032 m at 1.2 m with the gain 4).
  double lookahead_m = 1.2;
  // Distance-ahead bins in which each side's innermost crop is its edge.
  double bin_m = 0.1;
  // A bin's edge is the crop point at this quantile of the insets from the
  // centre line (of the pixels sampled, every second of every second row),
  // from at least edge_min_points of them: stray pixels nearer the centre,
  // mask noise or a weed taken for crop, do not move it, for big plants and
  // small ones alike.
  double edge_quantile = 0.1;
  int edge_min_points = 3;
  // A side is fitted only from at least this many bins spanning at least
  // min_span_m: the last bins of a row's end give no direction worth following.
  int min_bins = 3;
  double min_span_m = 0.5;
  // Crop lower than this above the ground is not a canopy (mask noise on soil).
  double min_height_m = 0.05;
  // Until both sides have been seen together the half-width is unknown (it
  // is learned from such frames only, whatever the field's pitch): edges are
  // looked for out to max_half_width_m (a 2.6 m pitch of young plants leaves
  // about 1.15 m; a robot started off centre sees one row nearer than the
  // other), and one side alone gives the rows' direction but not the centre.
  double max_half_width_m = 1.4;
  // The near band reaches at least band_span_m of row beyond where the view
  // first takes in a row's inner edge at the (learned, else the largest)
  // half-width, and at least range_m: wide rows enter the view farther
  // ahead, and a fit needs a stretch of them.
  double band_span_m = 1.5;
  // At the start the robot may head towards a row: the corridor is looked
  // for over directions up to this far either side of straight ahead.
  double start_max_heading_deg = 25;
  // A side's edge is looked for up to this far beyond the tracked half-width:
  // far enough for a robot 0.2 m off centre, short of the next row.
  double side_margin_m = 0.3;
  // Edge samples farther than this from a side's first fit are dropped
  // before the second (leaves and flowers sticking out, weeds).
  double trim_m = 0.06;
  // Both sides seen, but their half-width differs from the tracked one by
  // more than this: the side that moved most is a hole or a stray, and dropped.
  double width_jump_m = 0.1;
  // Once the row has been seen, a side whose edge lies more than gate_m
  // from where the last line puts it, or whose direction differs from the
  // line's by more than gate_slope, is dropped: a fit to the wrong plants
  // would otherwise turn the line, and the next frame's sides with it.
  double gate_m = 0.15;
  double gate_slope = 0.12;
  // Weight of a new measurement of the rows' direction (a short fit's slope
  // is noisy: sd about 0.04 on mature rows, more on young ones).
  double heading_smoothing = 0.2;
  // Weight of a new half-width measurement in the tracked one.
  double width_smoothing = 0.2;
  // The row ends once no side has been fitted over this much travel: longer
  // than the view's blind stretch (the last plants leave the view about
  // 1.1 m before the base reaches them) and than a two-plant hole in both
  // rows at once (about 1.35 m: with 1.0, paper_real_like run 6 ended 8.6 m
  // early there, with the network and with the exact labels alike).
  double end_confirm_m = 1.5;
  // Multiplies the pure-pursuit yaw rate: the skid-steer achieves about half
  // a commanded turn, and a start 0.1 m off the centre should be corrected
  // within about 2 m of row, not 5 (the start's share of the RMSE). 8
  // corrects faster still, but swings a robot started 0.25 m off towards
  // the nearer row into it (robust_starts, sweep seed 9191: 3 starts).
  double turn_gain = 4.0;
  // Largest change of the yaw-rate command from one frame to the next.
  double omega_step_radps = 0.4;
  // Heading away from the centre line by more than this off the rows'
  // direction, the robot slows in proportion (v = v_max * slow_heading_deg /
  // heading) while keeping the yaw rate of v_max: a tighter arc, as a start
  // heading towards the nearer row needs.
  double slow_heading_deg = 6;
  // On wide corridors a side fitted in a frame is fitted again together
  // with its edges of earlier frames, moved with the odometry, until they
  // lie this far behind the base (0: this frame's edges only): the plants
  // passed and other views of those ahead steady the line where one view
  // sees a few plants far ahead.
  double edge_memory_m = 1.0;
  // ...while the tracked half-width is at least this: wider corridors,
  // whose inner edges enter the view 1.2 m ahead or farther.
  double memory_min_half_width_m = 0.55;
  // The share of the wheel odometry's turn that the robot really turns,
  // with which remembered edges are moved: a skid-steer's wheels overstate
  // its turns (this simulator's Husky, wheel_separation_multiplier 1:
  // about half).
  double odometry_turn_share = 0.5;

  template <class V>
  void visit(V& v) {
    v("range_m", range_m, config::positive());
    v("lookahead_m", lookahead_m, config::positive());
    v("bin_m", bin_m, config::positive());
    v("edge_quantile", edge_quantile, config::in_range(0, 1));
    v("edge_min_points", edge_min_points, config::int_at_least(1));
    v("min_bins", min_bins, config::int_at_least(2));
    v("min_span_m", min_span_m, config::positive());
    v("max_half_width_m", max_half_width_m, config::positive());
    v("min_height_m", min_height_m, config::non_negative());
    v("band_span_m", band_span_m, config::positive());
    v("start_max_heading_deg", start_max_heading_deg, config::in_open_range(0, 60));
    v("side_margin_m", side_margin_m, config::positive());
    v("trim_m", trim_m, config::positive());
    v("width_jump_m", width_jump_m, config::positive());
    v("gate_m", gate_m, config::positive());
    v("gate_slope", gate_slope, config::positive());
    v("heading_smoothing", heading_smoothing, config::in_range(0, 1));
    v("width_smoothing", width_smoothing, config::in_range(0, 1));
    v("end_confirm_m", end_confirm_m, config::non_negative());
    v("turn_gain", turn_gain, config::positive());
    v("omega_step_radps", omega_step_radps, config::positive());
    v("slow_heading_deg", slow_heading_deg, config::in_open_range(0, 90));
    v("edge_memory_m", edge_memory_m, config::non_negative());
    v("memory_min_half_width_m", memory_min_half_width_m, config::non_negative());
    v("odometry_turn_share", odometry_turn_share, config::in_range(0, 2));
  }
};

// controller.external: the process and what it receives by default.
struct ExternalControllerParams : external::ProcessParams {
  ExternalControllerParams() { inputs = {"mask", "depth", "odometry", "camera"}; }
};

struct ControllerParams {
  // paper: the paper's histogram controller, exactly (docs/controller.md#steps);
  // robust: the row follower of robust.h, with the keys under `robust`;
  // external: a process of the user's, with the keys under `external`
  // (docs/external.md; the drivers are sim's).
  std::string mode = "paper";
  // A column whose background share is strictly above this is cleared (paper: 97 %).
  double column_background_ratio = 0.97;
  // Most recent filtered masks OR-ed, the current one included. 3, as in the
  // authors' code: at 15 Hz it spans 0.2 s, enough to bridge a missing plant
  // or a flickering mask without lagging a turn.
  int window = 3;
  // Crop pixels farther than this are dropped. 1.5 m keeps the rows' near
  // part: with the D435's 69° field of view at 224 px, a canopy edge 0.3 m
  // off the centre at 1.5 m falls 32 px from the image centre, so the gap
  // stays clearly inside the frame, while plants past a curve or the row's
  // end no longer close it. A sweep over it is in the results.
  double depth_threshold_m = 1.5;
  // Runs of empty columns shorter than this are discarded (paper: 3).
  int min_cluster_columns = 3;
  // A largest run strictly longer than this share of the width means end of row (paper: 80 %).
  double end_of_row_ratio = 0.8;
  // m/s at zero offset. 0.5, the authors' clamp: half the Husky's top speed.
  double v_max = 0.5;
  // rad/s at an offset of half the image. 3.0, the authors' angular gain:
  // the law is quadratic, so a 1.0 gain corrects a 10 px offset with only
  // 0.008 rad/s and the robot drifts. On paper_sim with the colour segmenter
  // (3 runs each) RMSE fell from 0.046 m at 2.0 to 0.042 m at 3.0 and
  // 0.038 m at 4.0; 3.0 keeps the command within what a 15 Hz loop with a
  // skid-steer that achieves half its yaw command follows without weaving.
  // Commands above the Husky's 2 rad/s are limited by the drive.
  double omega_max = 3.0;
  RobustParams robust;
  // Absent unless given, so that other runs' settings stay as they were.
  std::optional<ExternalControllerParams> external;

  template <class V>
  void visit(V& v) {
    v("column_background_ratio", column_background_ratio, config::in_range(0, 1));
    v("window", window, config::int_at_least(1));
    v("depth_threshold_m", depth_threshold_m, config::positive());
    v("min_cluster_columns", min_cluster_columns, config::int_at_least(1));
    v("end_of_row_ratio", end_of_row_ratio, config::in_range(0, 1));
    v("v_max", v_max, config::non_negative());
    v("omega_max", omega_max, config::non_negative());
    v("mode", mode, config::one_of({"paper", "robust", "external"}));
    v("robust", robust);
    v("external", external);
  }
  void validate(const config::Checker& c) const;
};

}  // namespace lavender::control
