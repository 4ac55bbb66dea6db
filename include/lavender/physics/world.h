// The per-run physics: a Bullet world holding a field's static scene (its
// terrain and the plants' woody cores, static_scene.h) and one robot built
// from its URDF model, stepped at a fixed rate.
//
// Immutable inputs are shared: the StaticScene by shared_ptr, the RobotModel
// by reference (it must outlive the world). Everything mutable (the Bullet
// world and its objects, the robot's bodies, contacts, the rate-limited
// command, the tick) belongs to one PhysicsWorld, one per run. Stepping is
// single-threaded and deterministic: the same inputs and commands give
// bit-identical states, whether the scene is fresh or already used by other
// worlds. A PhysicsWorld is not thread-safe; different worlds, on the same
// scene or not, may step on different threads.
//
// Each tick reads: set_command(...) -> step() -> robot_state(), events().
//
// Collisions and brushes:
// - A plant's woody core (a static cylinder of core_radius_m and core_height_m,
//   grouped with its neighbours in one compound per 3 m x 1 m tile) is solid:
//   a contact within 1 mm with any robot collision shape is a collision event
//   (a run failure, docs/metrics.md#collision-and-brush). Weeds have a core
//   only when their Instance is `blocking`.
// - Wheels meet the terrain with a sphere of their radius at the axle and
//   everything else with their URDF cylinder (cylinder-vs-heightfield GJK
//   over every triangle under a wheel cost ~4x the whole step).
// - A canopy (plant or weed, canopy_radius_m) is not in Bullet at all: a brush
//   is counted when the circle starts to overlap the robot's footprint (the
//   planar bounds of its collision shapes), canopy_grid.h's 2-D test.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "lavender/field/field.h"
#include "lavender/geometry/pose.h"
#include "lavender/physics/canopy_grid.h"
#include "lavender/physics/params.h"
#include "lavender/physics/skid_steer.h"
#include "lavender/physics/static_scene.h"
#include "lavender/physics/urdf_model.h"

namespace lavender::physics {

struct RobotState {
  std::int64_t tick = 0;                          // physics steps since construction
  Eigen::Isometry3d world_from_base = Eigen::Isometry3d::Identity();  // the URDF root link (base_footprint)
  geometry::Pose2 pose;                           // world_from_base projected on the ground plane
  Eigen::Vector3d velocity_in_base = Eigen::Vector3d::Zero();       // of the base origin, m/s, base axes
  Eigen::Vector3d angular_velocity_in_base = Eigen::Vector3d::Zero();  // rad/s, base axes
  double yaw_rate_radps = 0;                      // about world z
  DriveCommand command_applied;                   // after the speed and acceleration limits
  WheelSpeeds wheels_measured;                    // mean surface speed of each side's wheels, from their joints
                                                  // (what the encoders read: slip included)
  bool finite = true;                             // false once the simulation has diverged (NaN/inf)
};

struct CoreContact {
  field::InstanceKind kind = field::InstanceKind::kLavender;
  int index = 0;                                  // into Field::plants (kLavender) or Field::weeds (kWeed)
  Eigen::Vector3d point = Eigen::Vector3d::Zero();// world, on the core
  bool operator==(const CoreContact&) const = default;
};

// What the last step() found.
struct StepEvents {
  std::vector<CoreContact> collisions;  // cores in contact after this step, ordered by (kind, index)
  int new_brushes = 0;                  // canopies that started to overlap the robot this step
  int canopies_touching = 0;            // canopies overlapping the robot now
};

class PhysicsWorld {
 public:
  // The robot on a scene built once for its field (static_scene.h). Throws
  // InputError when the robot model cannot be simulated.
  PhysicsWorld(std::shared_ptr<const StaticScene> scene, const RobotModel& robot, const PhysicsParams& physics,
               const RobotParams& robot_params);
  // The same on a scene of its own. Throws InputError when the field's
  // terrain or the robot model cannot be used.
  PhysicsWorld(const field::Field& field, const RobotModel& robot, const PhysicsParams& physics,
               const RobotParams& robot_params);
  ~PhysicsWorld();
  PhysicsWorld(const PhysicsWorld&) = delete;
  PhysicsWorld& operator=(const PhysicsWorld&) = delete;

  // Puts the robot at rest, level, with its wheels 1 mm above the terrain
  // under the given planar pose, and clears the command and contacts. Let it
  // settle for a few ticks before measuring.
  void set_robot_pose(const geometry::Pose2& pose);
  // The target command; speed and acceleration limits apply inside step().
  void set_command(const DriveCommand& command);
  // One tick of 1 / rate_hz seconds.
  void step();

  const RobotState& robot_state() const { return state_; }
  const StepEvents& events() const { return events_; }
  std::int64_t total_brushes() const { return brushes_.total(); }
  double dt_s() const { return dt_; }
  // World pose of any robot link (e.g. the camera), from the current state.
  Eigen::Isometry3d world_from_link(int link) const;

 private:
  struct Bullet;  // Bullet objects, kept out of this header
  void update_state();
  WheelSpeeds measured_wheel_speeds() const;
  // `count` false: a new start, whatever overlaps now is no brush.
  void update_brushes(bool count);

  std::shared_ptr<const StaticScene> scene_;  // before bullet_: its objects use the scene's shapes
  const RobotModel& robot_;
  PhysicsParams physics_;
  RobotParams robot_params_;
  double dt_ = 0;
  std::unique_ptr<Bullet> bullet_;
  DriveCommand target_;
  RobotState state_;
  StepEvents events_;
  Eigen::AlignedBox2d footprint_;  // the robot's collision bounds on the ground, base frame
  BrushCounter brushes_;
};

}  // namespace lavender::physics
