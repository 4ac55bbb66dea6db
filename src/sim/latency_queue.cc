#include "lavender/sim/latency_queue.h"

namespace lavender::sim {

void LatencyQueue::push(std::int64_t decided_at_tick, const physics::DriveCommand& command) {
  pending_.emplace_back(decided_at_tick + latency_ticks_, command);
}

std::optional<physics::DriveCommand> LatencyQueue::take_due(std::int64_t tick) {
  std::optional<physics::DriveCommand> due;
  while (!pending_.empty() && pending_.front().first <= tick) {
    due = pending_.front().second;
    pending_.pop_front();
  }
  return due;
}

}  // namespace lavender::sim
