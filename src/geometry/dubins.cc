#include "lavender/geometry/dubins.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace lavender::geometry {
namespace {

constexpr double kTwoPi = 2 * std::numbers::pi;

double mod_two_pi(double a) {
  const double m = std::fmod(a, kTwoPi);
  return m < 0 ? m + kTwoPi : m;
}

// Each word's turns: +1 left, -1 right, 0 straight.
std::array<int, 3> turns_of(DubinsWord word) {
  switch (word) {
    case DubinsWord::kLSL: return {1, 0, 1};
    case DubinsWord::kRSR: return {-1, 0, -1};
    case DubinsWord::kLSR: return {1, 0, -1};
    case DubinsWord::kRSL: return {-1, 0, 1};
    case DubinsWord::kRLR: return {-1, 1, -1};
    case DubinsWord::kLRL: return {1, -1, 1};
  }
  return {0, 0, 0};
}

// Moves `p` along one segment: an arc of `length` turning `turn`, or a straight.
Pose2 advance(Pose2 p, int turn, double length, double radius) {
  if (turn == 0) {
    p.x += length * std::cos(p.yaw);
    p.y += length * std::sin(p.yaw);
    return p;
  }
  const double dyaw = turn * length / radius;
  const double yaw1 = p.yaw + dyaw;
  p.x += turn * radius * (std::sin(yaw1) - std::sin(p.yaw));
  p.y -= turn * radius * (std::cos(yaw1) - std::cos(p.yaw));
  p.yaw = yaw1;
  return p;
}

// The three normalised segment lengths (angles for arcs, distance / r for
// the straight) in the frame where the goal lies on +x at distance d, the
// start heading alpha and the goal heading beta (Shkel and Lumelsky, 2001).
std::optional<std::array<double, 3>> normalised(DubinsWord word, double alpha, double beta, double d) {
  const double sa = std::sin(alpha), sb = std::sin(beta), ca = std::cos(alpha), cb = std::cos(beta);
  const double cab = std::cos(alpha - beta);
  switch (word) {
    case DubinsWord::kLSL: {
      const double p2 = 2 + d * d - 2 * cab + 2 * d * (sa - sb);
      if (p2 < 0) return std::nullopt;
      const double tmp = std::atan2(cb - ca, d + sa - sb);
      return std::array<double, 3>{mod_two_pi(tmp - alpha), std::sqrt(p2), mod_two_pi(beta - tmp)};
    }
    case DubinsWord::kRSR: {
      const double p2 = 2 + d * d - 2 * cab + 2 * d * (sb - sa);
      if (p2 < 0) return std::nullopt;
      const double tmp = std::atan2(ca - cb, d - sa + sb);
      return std::array<double, 3>{mod_two_pi(alpha - tmp), std::sqrt(p2), mod_two_pi(tmp - beta)};
    }
    case DubinsWord::kLSR: {
      const double p2 = -2 + d * d + 2 * cab + 2 * d * (sa + sb);
      if (p2 < 0) return std::nullopt;
      const double p = std::sqrt(p2);
      const double tmp = std::atan2(-ca - cb, d + sa + sb) - std::atan2(-2.0, p);
      return std::array<double, 3>{mod_two_pi(tmp - alpha), p, mod_two_pi(tmp - beta)};
    }
    case DubinsWord::kRSL: {
      const double p2 = -2 + d * d + 2 * cab - 2 * d * (sa + sb);
      if (p2 < 0) return std::nullopt;
      const double p = std::sqrt(p2);
      const double tmp = std::atan2(ca + cb, d - sa - sb) - std::atan2(2.0, p);
      return std::array<double, 3>{mod_two_pi(alpha - tmp), p, mod_two_pi(beta - tmp)};
    }
    case DubinsWord::kRLR: {
      const double c = (6 - d * d + 2 * cab + 2 * d * (sa - sb)) / 8;
      if (std::abs(c) > 1) return std::nullopt;
      const double p = mod_two_pi(kTwoPi - std::acos(c));
      const double t = mod_two_pi(alpha - std::atan2(ca - cb, d - sa + sb) + p / 2);
      return std::array<double, 3>{t, p, mod_two_pi(alpha - beta - t + p)};
    }
    case DubinsWord::kLRL: {
      const double c = (6 - d * d + 2 * cab + 2 * d * (sb - sa)) / 8;
      if (std::abs(c) > 1) return std::nullopt;
      const double p = mod_two_pi(kTwoPi - std::acos(c));
      const double t = mod_two_pi(-alpha + std::atan2(-ca + cb, d + sa - sb) + p / 2);
      return std::array<double, 3>{t, p, mod_two_pi(beta - alpha - t + p)};
    }
  }
  return std::nullopt;
}

}  // namespace

const char* dubins_word_name(DubinsWord word) {
  switch (word) {
    case DubinsWord::kLSL: return "LSL";
    case DubinsWord::kRSR: return "RSR";
    case DubinsWord::kLSR: return "LSR";
    case DubinsWord::kRSL: return "RSL";
    case DubinsWord::kRLR: return "RLR";
    case DubinsWord::kLRL: return "LRL";
  }
  return "?";
}

Pose2 DubinsPath::pose_at(double s) const {
  s = std::clamp(s, 0.0, length_m());
  const std::array<int, 3> turns = turns_of(word);
  Pose2 p = start;
  for (int k = 0; k < 3; ++k) {
    const double l = std::min(s, lengths_m[k]);
    p = advance(p, turns[k], l, radius_m);
    s -= l;
    if (s <= 0) break;
  }
  p.yaw = wrap_angle(p.yaw);
  return p;
}

std::vector<Eigen::Vector2d> DubinsPath::sample(double step_m) const {
  const double length = length_m();
  const int n = std::max(1, static_cast<int>(std::ceil(length / step_m)));
  std::vector<Eigen::Vector2d> points;
  points.reserve(static_cast<std::size_t>(n) + 1);
  for (int k = 0; k <= n; ++k) {
    const Pose2 p = pose_at(length * k / n);
    points.emplace_back(p.x, p.y);
  }
  return points;
}

std::optional<DubinsPath> dubins_path(const Pose2& from, const Pose2& to, double radius_m, DubinsWord word) {
  const double dx = to.x - from.x, dy = to.y - from.y;
  const double d = std::hypot(dx, dy) / radius_m;
  const double theta = d > 0 ? mod_two_pi(std::atan2(dy, dx)) : 0.0;
  const auto lengths = normalised(word, mod_two_pi(from.yaw - theta), mod_two_pi(to.yaw - theta), d);
  if (!lengths) return std::nullopt;
  DubinsPath path{from, radius_m, word, {}};
  for (int k = 0; k < 3; ++k) path.lengths_m[k] = (*lengths)[k] * radius_m;
  return path;
}

DubinsPath shortest_dubins_path(const Pose2& from, const Pose2& to, double radius_m) {
  if (!(radius_m > 0)) throw std::invalid_argument("shortest_dubins_path: radius must be > 0");
  std::optional<DubinsPath> best;
  for (DubinsWord w : {DubinsWord::kLSL, DubinsWord::kRSR, DubinsWord::kLSR, DubinsWord::kRSL, DubinsWord::kRLR,
                       DubinsWord::kLRL}) {
    const auto path = dubins_path(from, to, radius_m, w);
    if (path && (!best || path->length_m() < best->length_m())) best = path;
  }
  return *best;  // LSL, RSR or one of the mixed words always exists
}

}  // namespace lavender::geometry
