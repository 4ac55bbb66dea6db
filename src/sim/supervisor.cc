#include "lavender/sim/supervisor.h"

namespace lavender::sim {

bool takes_back(Check check) {
  switch (check) {
    case Check::kCollision:
    case Check::kLeftCorridor:
    case Check::kEndOfRow:  // only an early one reaches the supervisor: a success is no failure
    case Check::kRowLost:
    case Check::kStuck: return true;
    case Check::kNonFinite:
    case Check::kPassedRowEnd:
    case Check::kTimeLimit:
    case Check::kMissedEntry: return false;
  }
  return false;
}

bool Supervisor::takes(const Verdict& failure) {
  if (!params_ || failure.outcome == Outcome::kSuccess || !takes_back(failure.check)) return false;
  if (count_ >= params_->max_interventions) return false;
  ++count_;
  pending_ = failure;
  return true;
}

}  // namespace lavender::sim
