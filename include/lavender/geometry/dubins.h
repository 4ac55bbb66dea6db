// Shortest paths of bounded curvature between two planar poses (Dubins,
// 1957): for a vehicle that drives forward only and turns no tighter than a
// radius r, the shortest path is one of six words of at most three segments,
// each a left arc (L), a straight (S) or a right arc (R): LSL, RSR, LSR,
// RSL, RLR, LRL. The headland turns between corridors use it: a skid-steer
// robot could turn on the spot, but a turn of radius r at the cruise speed
// keeps the yaw rate at v / r and the path smooth for the DWA to follow.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "lavender/geometry/pose.h"

namespace lavender::geometry {

enum class DubinsWord { kLSL, kRSR, kLSR, kRSL, kRLR, kLRL };
const char* dubins_word_name(DubinsWord word);  // "LSL", ...

struct DubinsPath {
  Pose2 start;
  double radius_m = 1;
  DubinsWord word = DubinsWord::kLSL;
  std::array<double, 3> lengths_m{};  // of the three segments, each >= 0
  double length_m() const { return lengths_m[0] + lengths_m[1] + lengths_m[2]; }
  // The pose at arc length s along the path, clamped to [0, length].
  Pose2 pose_at(double s) const;
  // Points every at most `step_m` from the start to the end, both included.
  std::vector<Eigen::Vector2d> sample(double step_m) const;
};

// The path of one word from `from` to `to`, or nullopt when that word has
// none (RLR and LRL exist only for poses nearer than 4 r).
std::optional<DubinsPath> dubins_path(const Pose2& from, const Pose2& to, double radius_m, DubinsWord word);

// The shortest of the six. Throws std::invalid_argument for radius <= 0.
DubinsPath shortest_dubins_path(const Pose2& from, const Pose2& to, double radius_m);

}  // namespace lavender::geometry
