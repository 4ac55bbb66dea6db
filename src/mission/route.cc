#include "lavender/mission/route.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

#include "lavender/common/error.h"
#include "lavender/mission/headland.h"

namespace lavender::mission {
namespace {

geometry::Polyline2 reversed(const geometry::Polyline2& line) {
  std::vector<Eigen::Vector2d> points = line.points();
  std::reverse(points.begin(), points.end());
  return geometry::Polyline2(std::move(points));
}

geometry::Pose2 pose_on(const Eigen::Vector2d& p, const Eigen::Vector2d& tangent) {
  return {p.x(), p.y(), std::atan2(tangent.y(), tangent.x())};
}

// Appends `points` to `path`, leaving out a first point equal to the last one held.
void append(std::vector<Eigen::Vector2d>& path, const std::vector<Eigen::Vector2d>& points) {
  for (const auto& p : points) {
    if (path.empty() || (p - path.back()).norm() > 1e-9) path.push_back(p);
  }
}

// Points every at most `step` from a to b, both included.
std::vector<Eigen::Vector2d> straight(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double step) {
  const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / step)));
  std::vector<Eigen::Vector2d> out;
  for (int k = 0; k <= n; ++k) out.push_back(a + (b - a) * (static_cast<double>(k) / n));
  return out;
}

double arc_length_to(const std::vector<Eigen::Vector2d>& points) {
  double s = 0;
  for (std::size_t k = 1; k < points.size(); ++k) s += (points[k] - points[k - 1]).norm();
  return s;
}

std::string metres(double x) {
  std::ostringstream out;
  out.precision(3);
  out << x << " m";
  return out.str();
}

// The keys that set the turn line, max(exit_m, entry_offset_m + approach),
// for the hint of a turn that does not fit: lowering any other changes nothing.
std::string turn_line_keys(const HeadlandParams& h, double approach) {
  if (h.exit_m >= h.entry_offset_m + approach) return "exit_m (" + metres(h.exit_m) + ", the turn line)";
  const char* approach_key = approach <= h.min_approach_m + 1e-9 ? "min_approach_m" : "approach_m";
  return std::string("entry_offset_m + ") + approach_key + " (" + metres(h.entry_offset_m) + " + " + metres(approach) +
         ", the turn line)";
}

Turn plan_turn(const field::Field& field, const Leg& from, const Leg& to, const HeadlandParams& h,
               const std::string& where) {
  const double length = from.centerline.length();
  const Eigen::Vector2d end = from.centerline.point_at(length), end_t = from.centerline.tangent_at(length);
  const Eigen::Vector2d start = to.centerline.point_at(0), start_t = to.centerline.tangent_at(0);
  const double reach = footprint_reach(h.dwa);
  // A U-turn's radius: half the distance between the corridors' ends.
  const double wanted = h.turn_radius_m > 0 ? h.turn_radius_m : (start - end).norm() / 2;
  // The approach shortens (to min_approach_m at least) where the headland
  // has no room for it and the wanted radius; then the radius is capped.
  double approach = h.approach_m;
  const double fits = field.headland_m - reach - h.edge_margin_m - wanted - h.entry_offset_m;
  if (approach > fits) approach = std::max(std::min(h.min_approach_m, h.approach_m), fits);
  const double turn_line = std::max(h.exit_m, h.entry_offset_m + approach);
  const geometry::Pose2 turn_from = pose_on(end + turn_line * end_t, end_t);
  const Eigen::Vector2d handover_xy = start - h.entry_offset_m * start_t;
  const Eigen::Vector2d approach_xy = handover_xy - approach * start_t;
  const geometry::Pose2 turn_to = pose_on(approach_xy, start_t);

  const double room = field.headland_m - turn_line - reach - h.edge_margin_m;
  // The robot may slow to half its cruise speed in the turn: at its
  // reachable yaw rate (omega_max * yaw_response) that is this radius.
  const double tightest = 0.5 * h.dwa.v_max / (h.dwa.omega_max * h.dwa.yaw_response);
  const double radius = h.turn_radius_m > 0 ? h.turn_radius_m : std::min(wanted, room);
  const std::string between = "the turn from corridor " + std::to_string(from.corridor) + " to corridor " +
                              std::to_string(to.corridor);
  if (radius < tightest - 1e-9) {
    throw InputError(where + ": coverage.headland: " + between + " needs a radius of at least " + metres(tightest) +
                     " (half of dwa.v_max at dwa.omega_max x dwa.yaw_response) but the headland leaves " + metres(room) +
                     " past the turn line " +
                     metres(turn_line) + " (world rows.headland_m = " + metres(field.headland_m) +
                     "): widen the headland or lower " + turn_line_keys(h, approach) + " or dwa.v_max");
  }
  const geometry::DubinsPath dubins = geometry::shortest_dubins_path(turn_from, turn_to, radius);

  Turn turn;
  turn.radius_m = radius;
  turn.approach_m = approach;
  turn.word = dubins.word;
  std::vector<Eigen::Vector2d> points;
  append(points, straight(end, {turn_from.x, turn_from.y}, h.path_step_m));
  append(points, dubins.sample(h.path_step_m));
  append(points, straight(approach_xy, handover_xy, h.path_step_m));
  turn.handover_s = arc_length_to(points);
  turn.handover = pose_on(handover_xy, start_t);
  append(points, straight(handover_xy, start, h.path_step_m));
  // On into the corridor, past the hand-over window and the DWA's goal.
  const double into = std::min(to.centerline.length(), h.handover_window_m + h.lookahead_m + 0.5);
  for (double s = h.path_step_m; s < into + 1e-9; s += h.path_step_m) append(points, {to.centerline.point_at(s)});
  turn.exit_s = h.exit_m;
  turn.path = geometry::Polyline2(std::move(points));

  // The footprint inside the field's border on the headland part.
  const field::Terrain& t = field.terrain;
  const double inset = footprint_reach(h.dwa) + h.edge_margin_m;
  const double x0 = t.origin_x_m + inset, x1 = t.origin_x_m + (t.nx - 1) * t.cell_m - inset;
  const double y0 = t.origin_y_m + inset, y1 = t.origin_y_m + (t.ny - 1) * t.cell_m - inset;
  constexpr double kTolerance = 1e-6;  // a turn planned to fill the headland touches its border exactly
  for (const auto& p : turn.path.points()) {
    if (p.x() < x0 - kTolerance || p.x() > x1 + kTolerance || p.y() < y0 - kTolerance || p.y() > y1 + kTolerance) {
      throw InputError(where + ": coverage.headland: " + between + " (radius " + metres(radius) + ", " +
                       geometry::dubins_word_name(dubins.word) + ") leaves the field at (" + metres(p.x()) + ", " +
                       metres(p.y()) + "): the footprint and edge_margin_m must stay inside the terrain; widen "
                       "rows.headland_m (" + metres(field.headland_m) + ") or set a smaller turn_radius_m");
    }
  }
  return turn;
}

}  // namespace

void CoverageParams::validate(const config::Checker& c) const {
  for (int k : corridors) {
    if (k < 0) c.fail("corridors", "must hold corridor indices >= 0", corridors);
  }
  if (headland.dwa.robot_radius_m <= 0) c.fail("headland.dwa.robot_radius_m", "must be > 0", headland.dwa.robot_radius_m);
}

std::vector<int> corridor_order(const CoverageParams& p, int corridor_count, const std::string& where) {
  const std::string field_has =
      " but the field has " + std::to_string(corridor_count) +
      (corridor_count == 1 ? std::string(" corridor (0)") : " corridors (0 to " + std::to_string(corridor_count - 1) + ")");
  std::vector<int> order;
  if (!p.corridors.empty()) {
    std::set<int> seen;
    for (int k : p.corridors) {
      if (k < 0 || k >= corridor_count) {
        throw InputError(where + ": coverage.corridors: lists corridor " + std::to_string(k) + field_has);
      }
      if (!seen.insert(k).second) {
        throw InputError(where + ": coverage.corridors: lists corridor " + std::to_string(k) + " twice");
      }
    }
    return p.corridors;
  }
  if (p.first >= corridor_count) {
    throw InputError(where + ": coverage.first: is corridor " + std::to_string(p.first) + field_has);
  }
  const int count = p.count > 0 ? p.count : corridor_count - p.first;
  if (p.first + count > corridor_count) {
    throw InputError(where + ": coverage.count: " + std::to_string(count) + " corridors from " +
                     std::to_string(p.first) + " run past the last one" + field_has);
  }
  if (p.pattern == "serpentine") {
    for (int k = 0; k < count; ++k) order.push_back(p.first + k);
  } else {  // skip
    for (int k = 0; k < count; k += 2) order.push_back(p.first + k);
    for (int k = (count % 2 == 0 ? count - 1 : count - 2); k > 0; k -= 2) order.push_back(p.first + k);
  }
  return order;
}

Route plan_route(const field::Field& field, const CoverageParams& params, const std::string& where) {
  Route route;
  const std::vector<int> order = corridor_order(params, static_cast<int>(field.corridors.size()), where);
  for (std::size_t i = 0; i < order.size(); ++i) {
    Leg leg;
    leg.corridor = order[i];
    leg.direction = i % 2 == 0 ? 1 : -1;
    const geometry::Polyline2& line = field.corridors.at(static_cast<std::size_t>(leg.corridor)).centerline;
    leg.centerline = leg.direction > 0 ? line : reversed(line);
    // The entry metrics are taken inside the corridor, before its end.
    if (params.entry_check_m >= leg.centerline.length()) {
      throw InputError(where + ": coverage.entry_check_m: " + metres(params.entry_check_m) +
                       " must lie inside each corridor, but corridor " + std::to_string(leg.corridor) + " is " +
                       metres(leg.centerline.length()) + " long");
    }
    route.legs.push_back(std::move(leg));
  }
  for (std::size_t i = 0; i + 1 < route.legs.size(); ++i) {
    route.turns.push_back(plan_turn(field, route.legs[i], route.legs[i + 1], params.headland, where));
  }
  return route;
}

}  // namespace lavender::mission
