// What a run follows and how it is judged: one corridor (RowCourse, below)
// or a whole-field coverage route (coverage.h). The loop (run.h) knows a
// run's course only through this interface; it asks it
//
//   perceive, decide  driver(): who decides this frame (and whether it
//                     reads a mask)
//   record            centerline(): what s and lateral are measured along
//                     now; annotate(): what else a sample says (leg, phase)
//   monitor           judge(): whether the run ends, and how
//   finish            finish(): the run's metrics from its samples
//
// A course offers each failure inside a row to the run's Supervisor before
// it acts on it (supervisor.h); one that is taken back does not end the run.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "lavender/geometry/polyline.h"
#include "lavender/physics/world.h"
#include "lavender/sim/driver.h"
#include "lavender/sim/monitors.h"
#include "lavender/sim/result.h"
#include "lavender/sim/run_plan.h"
#include "lavender/sim/supervisor.h"
#include "lavender/sim/world.h"

namespace lavender::sim {

class Course {
 public:
  virtual ~Course() = default;
  // The driver in charge this frame.
  virtual Driver& driver() = 0;
  // The same, to look at (choosing it changes nothing).
  const Driver& driver() const { return const_cast<Course&>(*this).driver(); }
  // The line the run's s and lateral are measured along now.
  virtual const geometry::Polyline2& centerline() const = 0;
  // Fills what the course adds to a sample (a coverage run's leg and phase).
  virtual void annotate(Sample& sample) const { (void)sample; }
  // After each tick: the verdict that ends the run, or nullopt. May add
  // events to the run's result so far (`so_far`), never samples.
  virtual std::optional<Verdict> judge(const TickReading& reading, const physics::RobotState& robot,
                                       RunResult& so_far) = 0;
  // The ended run's metrics and row length from its samples.
  virtual void finish(RunResult& result) const = 0;
  // The field's corridors it drives, in order.
  virtual std::vector<int> corridors() const = 0;
};

// One corridor, start to end: the row's monitors judge, the driver decides
// every frame.
class RowCourse final : public Course {
 public:
  RowCourse(const World& world, const RunPlan& plan, std::unique_ptr<Driver> driver, Supervisor& supervisor);

  Driver& driver() override { return *driver_; }
  const geometry::Polyline2& centerline() const override { return centerline_; }
  std::optional<Verdict> judge(const TickReading& reading, const physics::RobotState& robot,
                               RunResult& so_far) override;
  void finish(RunResult& result) const override;
  std::vector<int> corridors() const override { return {corridor_}; }

 private:
  std::unique_ptr<Driver> driver_;
  Supervisor& supervisor_;
  int corridor_ = 0;
  geometry::Polyline2 centerline_;
  double row_length_m_ = 0;
  double rmse_spacing_m_ = 0;
  Monitors monitors_;
};

// The physics ticks of `seconds` at the run's physics rate.
std::int64_t ticks_of(double seconds, const physics::PhysicsParams& physics);

// The course the plan asks for: its coverage route when the scenario has a
// `coverage` block, else its corridor; `row_driver` drives in the rows
// (null: the row follower of controller.mode); `supervisor` (the run's, it
// outlives the course) is offered its failures in the rows. Throws
// InputError when the route does not fit the field, std::out_of_range for a
// corridor the field does not have.
std::unique_ptr<Course> make_course(const World& world, const RunPlan& plan, std::unique_ptr<Driver> row_driver,
                                    Supervisor& supervisor);

}  // namespace lavender::sim
