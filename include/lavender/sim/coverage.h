// A coverage run (docs/coverage.md): the closed loop of run.h driving the
// route of mission/route.h, corridor after corridor. The stages stay the
// same six; a run with a `coverage` block carries a Mission in its state,
// and three stages ask it:
//
//   decide   in the leave and headland phases the headland controller
//            (mission/headland.h) decides, not the row follower;
//   record   each sample names its leg and phase;
//   monitor  in a corridor the row's monitors run as for a single row; their
//            success is the corridor's end, not the run's: the headland
//            controller takes over (leave), drives the turn (headland) and
//            hands over at the next corridor's entrance (entry). Outside the
//            corridors the mission's own checks run (collision, stuck,
//            missed entry, off the path, time limit). Any failure ends the
//            run with its phase; the last corridor's end is its success.
//
// Hand-over rules, in order:
//   row -> leave        the row's monitors report success (the row's end reached, or end of row decided near it)
//   leave -> headland   the robot is exit_m past the row's end along the path
//   headland -> entry   handover_check() is aligned (checked on camera frames)
//   entry -> row        the robot is coverage.entry_check_m into the corridor (the entry metrics are taken there)
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "lavender/control/dwa.h"
#include "lavender/control/robust.h"
#include "lavender/mission/headland.h"
#include "lavender/mission/route.h"
#include "lavender/sim/run.h"

namespace lavender::sim {

struct Mission {
  const field::Field* field = nullptr;   // the world's: outlives the run
  mission::CoverageParams params;
  mission::Route route;
  control::DwaParams dwa;                // the robot's limits and the camera's period applied
  control::CameraGeometry depth_camera;  // at the rendered frame's size
  std::size_t leg = 0;                   // the route's leg being driven, or the one the turn leads to
  MissionPhase phase = MissionPhase::kRow;
  std::optional<mission::HeadlandDriver> driver;  // in leave and headland
  std::size_t leg_first_sample = 0;      // the current leg's first sample in the trajectory
  ProgressWindow progress{0, 0};         // path progress over the stuck window, from the phase's start (leave, headland)
  double blocked_since_s = -1;           // the DWA has found no admissible velocity since then; -1: it has
  CoverageResult result;
};

// The run's mission when its scenario has a coverage block, else null. The
// route is planned on the world's field; the robot starts in the first
// leg's corridor (start_run does that). Throws InputError when the route
// does not fit the field.
std::shared_ptr<Mission> start_mission(const World& world, const RunState& run);

// Whether the headland controller decides this frame (leave, headland).
bool mission_drives(const RunState& run);

// The headland controller's decision for this frame.
control::Decision mission_decide(RunState& run);

// After the row's monitors (`row_verdict`, nullopt while it goes on, and
// only asked in the entry and row phases): the hand-overs, the mission's
// own checks, and the verdict that ends the run, if any.
std::optional<Verdict> mission_monitor(RunState& run, const TickReading& reading,
                                       const std::optional<Verdict>& row_verdict);

// The run's metrics for a coverage run: per corridor and pooled (RMSE over
// all corridors' samples, paths summed, s_end_m the driven length), and
// result.coverage. Called by finish().
void finish_mission(Mission& mission, RunResult& r, double rmse_spacing_m);

}  // namespace lavender::sim
