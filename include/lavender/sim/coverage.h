// A coverage run (docs/coverage.md): the closed loop of run.h driving the
// route of mission/route.h, corridor after corridor. The stages stay the
// same six; a run with a `coverage` block has this course (course.h), and
// three stages ask it:
//
//   decide   in the leave and headland phases the headland driver
//            (mission/headland.h behind the driver port) decides, not the
//            row driver; at each hand-over to a corridor the row driver is
//            reset();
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

#include <memory>

#include "lavender/sim/course.h"

namespace lavender::sim {

// The route is planned on the world's field; the robot starts in the first
// leg's corridor (plan.corridor: planning put it there). Throws InputError
// when the route does not fit the field.
std::unique_ptr<Course> make_coverage_course(const World& world, const RunPlan& plan,
                                             std::unique_ptr<Driver> row_driver, Supervisor& supervisor);

}  // namespace lavender::sim
