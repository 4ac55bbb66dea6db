// The person beside the robot (scenario key `supervisor`,
// docs/metrics.md#interventions). A course offers it each failure inside a
// row before acting on it; when it takes one, the course's row monitors
// start afresh and the loop (run.cc) puts the robot back on the centerline
// and resets the driver before the next tick.
#pragma once

#include <optional>

#include "lavender/sim/monitors.h"
#include "lavender/sim/scenario.h"

namespace lavender::sim {

// The failures a supervisor takes back: those a person fixes by lifting the
// robot (collision, left the corridor, end of row reported early, row lost,
// stuck), not a broken simulation or the time limit.
bool takes_back(Check check);

class Supervisor {
 public:
  explicit Supervisor(const std::optional<SupervisorParams>& params)
      : params_(params && params->enabled ? params : std::nullopt) {}

  bool enabled() const { return params_.has_value(); }
  const SupervisorParams& params() const { return *params_; }

  // Whether it takes back `failure`, a verdict of a row's monitors: enabled,
  // takes_back(its check), and fewer than max_interventions so far. When it
  // does, the failure is pending until the loop has put the robot back.
  bool takes(const Verdict& failure);
  // The failure taken back this tick, if any; clear_pending() once handled.
  const std::optional<Verdict>& pending() const { return pending_; }
  void clear_pending() { pending_.reset(); }
  int interventions() const { return count_; }

 private:
  std::optional<SupervisorParams> params_;
  int count_ = 0;
  std::optional<Verdict> pending_;
};

}  // namespace lavender::sim
