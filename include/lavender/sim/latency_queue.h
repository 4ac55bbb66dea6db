// Commands on their way to the wheels: the command decided at tick t takes
// effect at tick t + latency_ticks (loop.latency_s: the time an edge
// computer takes to infer and send it). 0 ticks: in force the tick it was
// decided.
#pragma once

#include <cstdint>
#include <deque>
#include <optional>
#include <utility>

#include "lavender/physics/skid_steer.h"

namespace lavender::sim {

class LatencyQueue {
 public:
  explicit LatencyQueue(std::int64_t latency_ticks) : latency_ticks_(latency_ticks) {}

  // Decisions come in tick order.
  void push(std::int64_t decided_at_tick, const physics::DriveCommand& command);
  // Takes every command due at or before `tick` off the queue and returns
  // the last of them, the one in force from now on; nullopt when none is due.
  std::optional<physics::DriveCommand> take_due(std::int64_t tick);

  std::size_t size() const { return pending_.size(); }
  // Drops every command on its way (the supervisor put the robot back).
  void clear() { pending_.clear(); }
  std::int64_t latency_ticks() const { return latency_ticks_; }

 private:
  std::int64_t latency_ticks_;
  std::deque<std::pair<std::int64_t, physics::DriveCommand>> pending_;  // (tick it takes effect, command)
};

}  // namespace lavender::sim
