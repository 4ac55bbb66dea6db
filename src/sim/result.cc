#include "lavender/sim/result.h"

#include <array>
#include <utility>

namespace lavender::sim {
namespace {

// One table for both directions, so a new outcome cannot get a name that
// does not read back.
constexpr std::array<std::pair<Outcome, const char*>, 9> kNames{{
    {Outcome::kSuccess, "success"},
    {Outcome::kCollision, "collision"},
    {Outcome::kTimeout, "timeout"},
    {Outcome::kStuck, "stuck"},
    {Outcome::kRowLost, "row_lost"},
    {Outcome::kEarlyEndOfRow, "early_end_of_row"},
    {Outcome::kDiverged, "diverged"},
    {Outcome::kMissedEntry, "missed_entry"},
    {Outcome::kError, "error"},
}};

constexpr std::array<std::pair<MissionPhase, const char*>, 4> kPhases{{
    {MissionPhase::kRow, "row"},
    {MissionPhase::kLeave, "leave"},
    {MissionPhase::kHeadland, "headland"},
    {MissionPhase::kEntry, "entry"},
}};

}  // namespace

double SetupTiming::total() const {
  double sum = 0;
  visit_setup_parts(*this, [&](const char*, double part) { sum += part; });
  return sum;
}

const char* outcome_name(Outcome o) {
  for (const auto& [outcome, name] : kNames) {
    if (outcome == o) return name;
  }
  return "error";
}

std::optional<Outcome> outcome_from_name(std::string_view name) {
  for (const auto& [outcome, n] : kNames) {
    if (name == n) return outcome;
  }
  return std::nullopt;
}

const char* phase_name(MissionPhase phase) {
  for (const auto& [p, name] : kPhases) {
    if (p == phase) return name;
  }
  return "row";
}

std::optional<MissionPhase> phase_from_name(std::string_view name) {
  for (const auto& [p, n] : kPhases) {
    if (name == n) return p;
  }
  return std::nullopt;
}

}  // namespace lavender::sim
