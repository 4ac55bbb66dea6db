// The settings of a whole-field coverage mission (the scenario block
// `coverage:`, scenarios/README.md#coverage): which corridors in which order,
// and how the robot turns on the headland between them. Defaults and why
// in docs/coverage.md.
#pragma once

#include <string>
#include <vector>

#include "lavender/config/visit.h"
#include "lavender/control/dwa.h"

namespace lavender::mission {

// The headland: the turn's path, its DWA controller, the hand-over rules.
struct HeadlandParams {
  // Path (route.h). The robot leaves a corridor straight along its end,
  // turns on a line `turn_line_m` past the row ends, and comes back along the
  // next corridor's axis to the hand-over pose.
  double exit_m = 0.9;             // leave: straight past the row's end before the DWA takes over (the rear clears the last canopies)
  double entry_offset_m = 0.8;     // the hand-over pose lies this far before the next corridor's first plants
  double approach_m = 2.0;         // straight before the hand-over pose: the robot arrives aligned
  double min_approach_m = 1.0;     // a narrow headland shortens the approach down to this
  double turn_radius_m = 0;        // 0: half the distance between the two corridors, capped by the headland's room
  double edge_margin_m = 0.3;      // the footprint keeps this far inside the field's edge (the terrain's border)
  double path_step_m = 0.05;       // the planned path's point spacing
  // Driving.
  double lookahead_m = 0.8;        // the DWA's goal and the leave phase's pursuit point: this far ahead on the path
  double depth_range_m = 3.0;      // depth points nearer than this are obstacles too
  double depth_min_height_m = 0.15;// above the map's ground: lower points are soil and grass
  double depth_cell_m = 0.1;       // depth obstacles: one per occupied cell of this size
  int depth_stride_px = 4;         // every n-th pixel of the depth image, both ways
  // Hand-over to the row follower, checked every frame near the hand-over pose.
  double handover_lateral_m = 0.08;   // from the corridor's axis
  double handover_heading_deg = 4;    // from the corridor's direction
  double handover_window_m = 0.4;     // along the path, either side of the hand-over pose; past it unaligned: missed entry
  double max_path_error_m = 1.0;      // farther than this from the path: diverged
  // The headland's DWA; its limits are capped by robot.max_* (speed, yaw
  // rate, accelerations) and its period is the camera's.
  control::DwaParams dwa{.v_max = 0.4,
                         .omega_max = 1.2,
                         .accel_max = 0.5,
                         .yaw_accel_max = 1.5,
                         .horizon_s = 2.0,
                         .yaw_response = 0.5,  // the start of the driver's estimate (headland.h)
                         // The Husky's 0.99 x 0.67 m: three circles of 0.38 m along it cover its corners.
                         .robot_radius_m = 0.38,
                         .footprint_offsets_m = {-0.32, 0.0, 0.32},
                         .min_clearance_m = 0.05,
                         .heading_weight = 0.3,
                         .goal_heading_weight = 0.5,
                         .distance_weight = 1.5,
                         .path_weight = 6.0,
                         .clearance_weight = 0.2,
                         .speed_weight = 0.5};

  template <class V>
  void visit(V& v) {
    v("exit_m", exit_m, config::positive());
    v("entry_offset_m", entry_offset_m, config::non_negative());
    v("approach_m", approach_m, config::positive());
    v("min_approach_m", min_approach_m, config::positive());
    v("turn_radius_m", turn_radius_m, config::non_negative());
    v("edge_margin_m", edge_margin_m, config::non_negative());
    v("path_step_m", path_step_m, config::in_range(0.005, 0.5));
    v("lookahead_m", lookahead_m, config::positive());
    v("depth_range_m", depth_range_m, config::non_negative());
    v("depth_min_height_m", depth_min_height_m, config::positive());
    v("depth_cell_m", depth_cell_m, config::positive());
    v("depth_stride_px", depth_stride_px, config::int_at_least(1));
    v("handover_lateral_m", handover_lateral_m, config::positive());
    v("handover_heading_deg", handover_heading_deg, config::in_open_range(0, 90));
    v("handover_window_m", handover_window_m, config::positive());
    v("max_path_error_m", max_path_error_m, config::positive());
    v("dwa", dwa);
  }
};

struct CoverageParams {
  std::vector<int> corridors;          // the order, e.g. [0, 1, 2]; empty: from `pattern`
  std::string pattern = "serpentine";  // serpentine: first, first + 1, ...; skip: every other one out, the rest back
  int first = 0;                       // pattern: the corridor to start in
  int count = 0;                       // pattern: how many corridors; 0: all from `first` on
  double entry_check_m = 1.0;          // entry metrics at this distance into each corridor; failing before it is the entry phase
  HeadlandParams headland;

  template <class V>
  void visit(V& v) {
    v("corridors", corridors);
    v("pattern", pattern, config::one_of({"serpentine", "skip"}));
    v("first", first, config::int_at_least(0));
    v("count", count, config::int_at_least(0));
    v("entry_check_m", entry_check_m, config::positive());
    v("headland", headland);
  }
  void validate(const config::Checker& c) const;
};

}  // namespace lavender::mission
