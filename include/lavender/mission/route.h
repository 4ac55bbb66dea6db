// A coverage mission's route, planned on the field's map before the robot
// moves, as the paper's waypoint generator and global planner give it: the
// corridors in order, each driven from one end to the other (directions
// alternate, so every turn is on the headland where the last corridor
// ended), and between two corridors the headland path from the first one's
// row-end waypoint to the second one's row-entry waypoint.
//
// A turn's path, along its arc length:
//   0                 the corridor's end (its centerline's last point)
//   exit_s            `exit_m` straight on: the leave phase ends here
//   (turn line)       still straight, to `turn_line_m` past the row ends;
//                     then the Dubins path of radius r (geometry/dubins.h)
//   approach start    `approach_m` before the hand-over pose, on the next
//                     corridor's axis, heading into it
//   handover_s        the hand-over pose, `entry_offset_m` before the next
//                     corridor's start
//   (end)             on along the next corridor's centerline, so that the
//                     DWA's goal stays ahead of the robot near the hand-over
// The radius wanted is headland.turn_radius_m, or half the distance between
// the two corridors' ends (a U-turn). The approach is approach_m, shortened
// (to min_approach_m at the least) where the headland has no room for it
// and that radius: headland_m - footprint reach - edge margin - radius -
// entry_offset_m. The turn line lies where both the exit and the approach
// fit: max(exit_m, entry_offset_m + approach) past the row ends. The radius
// is then capped by the room the headland leaves past the turn line
// (headland_m - turn line - footprint reach - edge margin). A radius below
// the tightest arc the robot drives at half its cruise speed (0.5 v_max /
// (omega_max x yaw_response): a skid-steer reaches about half the yaw rate
// it is commanded) is refused, and so is a path whose footprint leaves the field (the
// terrain's border less edge_margin_m).
#pragma once

#include <string>
#include <vector>

#include "lavender/field/field.h"
#include "lavender/geometry/dubins.h"
#include "lavender/geometry/polyline.h"
#include "lavender/geometry/pose.h"
#include "lavender/mission/params.h"

namespace lavender::mission {

// One corridor driven end to end.
struct Leg {
  int corridor = 0;
  int direction = 1;               // +1: from the row start (x = 0) to its end; -1: back
  geometry::Polyline2 centerline;  // the corridor's, in the driving direction
};

// The headland path from legs[i] to legs[i + 1].
struct Turn {
  geometry::Polyline2 path;        // see the top of this file
  double exit_s = 0;               // arc length where the leave phase ends
  double handover_s = 0;           // arc length of the hand-over pose
  geometry::Pose2 handover;        // the hand-over pose: on the next corridor's axis, heading into it
  double radius_m = 0;             // of the Dubins part
  double approach_m = 0;           // the straight before the hand-over pose, as it fitted
  geometry::DubinsWord word = geometry::DubinsWord::kLSL;
};

struct Route {
  std::vector<Leg> legs;
  std::vector<Turn> turns;         // legs.size() - 1 of them
};

// The corridor order: `corridors` as listed, or the pattern from `first`
// (`count` corridors; 0: all from `first` to the last):
//   serpentine  first, first + 1, first + 2, ...
//   skip        every other corridor outwards (first, first + 2, ...), then
//               the ones skipped on the way back, so that no turn is between
//               neighbours (wider turns on a narrow pitch)
// Throws InputError ("<where>: coverage.<key>: <rule>") for an index the
// field does not have, a corridor listed twice, or a pattern past the field.
std::vector<int> corridor_order(const CoverageParams& params, int corridor_count, const std::string& where);

// The whole route on the field's map: its corridor centerlines, headland
// width and terrain border (a field from generate_field or generate_layout).
// Throws InputError naming `where` and the key when a turn does not fit.
Route plan_route(const field::Field& field, const CoverageParams& params, const std::string& where);

}  // namespace lavender::mission
