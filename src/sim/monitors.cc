#include "lavender/sim/monitors.h"

#include <cmath>

namespace lavender::sim {

Monitors::Monitors(const MonitorParams& params, double row_length_m, std::int64_t limit_ticks, double start_t_s)
    : params_(params),
      row_length_m_(row_length_m),
      limit_ticks_(limit_ticks),
      progress_(params.stuck_window_s, params.stuck_progress_m, start_t_s) {}

bool ProgressWindow::stalled(double t_s, double progress_m) {
  readings_.emplace_back(t_s, progress_m);
  while (readings_.size() > 1 && readings_.front().first < t_s - window_s_) readings_.pop_front();
  return t_s - start_t_s_ >= window_s_ && progress_m - readings_.front().second < min_progress_m_;
}

std::optional<Verdict> Monitors::check(const TickReading& r) {
  if (!r.finite || !std::isfinite(r.s_m)) return Verdict{Check::kNonFinite, Outcome::kDiverged, "non-finite physics state"};
  if (r.collided) return Verdict{Check::kCollision, Outcome::kCollision, ""};
  if (r.s_m >= row_length_m_) return Verdict{Check::kPassedRowEnd, Outcome::kSuccess, "passed the row's end"};
  if (std::abs(r.lateral_m) > params_.max_lateral_m) {
    return Verdict{Check::kLeftCorridor, Outcome::kDiverged, "left the corridor"};
  }
  if (r.decided) {
    if (r.end_of_row) {
      const double to_end = row_length_m_ - r.s_m;
      return Verdict{Check::kEndOfRow,
                     to_end <= params_.end_of_row_distance_m ? Outcome::kSuccess : Outcome::kEarlyEndOfRow,
                     "end of row reported " + std::to_string(to_end) + " m before the row's end", to_end};
    }
    if (row_lost(r.t_s, r.row_seen)) return Verdict{Check::kRowLost, Outcome::kRowLost, ""};
  }
  if (progress_.stalled(r.t_s, r.s_m)) return Verdict{Check::kStuck, Outcome::kStuck, ""};
  if (r.tick >= limit_ticks_) return Verdict{Check::kTimeLimit, Outcome::kTimeout, ""};
  return std::nullopt;
}

bool Monitors::row_lost(double t_s, bool row_seen) {
  if (row_seen) {
    no_gap_since_s_ = -1;
    return false;
  }
  if (no_gap_since_s_ < 0) no_gap_since_s_ = t_s;
  return t_s - no_gap_since_s_ >= params_.row_lost_s;
}

}  // namespace lavender::sim
