// Driving a headland turn (route.h): out of the row along the path (leave),
// then round to the next corridor with a dynamic window approach controller
// (control/dwa.h) whose goal is the path point `lookahead_m` ahead, and the
// hand-over rule that gives the robot back to the row follower.
//
// The DWA's obstacles are circles: every plant's canopy (its woody core
// lies inside) and every blocking weed near the path, from the field's map;
// points along the field's border; and, each frame, the cells the depth
// image finds occupied above the map's ground. Inside the row the footprint
// circle overlaps the canopies, so the leave phase does not use the DWA: it
// pursues the path straight out, at the DWA's cruise speed.
//
// Localisation on the headland is the robot's true pose, as an RTK-GNSS
// receiver gives it to centimetres; wheel odometry would not do (a
// skid-steer's odometry overstates its turns about twice).
#pragma once

#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "lavender/control/dwa.h"
#include "lavender/control/robust.h"
#include "lavender/field/field.h"
#include "lavender/geometry/pose.h"
#include "lavender/mission/params.h"
#include "lavender/mission/route.h"

namespace lavender::mission {

// How far the DWA's footprint reaches from the base: its farthest circle's edge.
double footprint_reach(const control::DwaParams& dwa);

// Where a pose is relative to a path.
struct PathPoint {
  double s_m = 0;        // arc length of the nearest point (below 0 before the path's start)
  double lateral_m = 0;  // signed, positive left of the path
  double heading_error_rad = 0;  // the pose's yaw less the path's direction there
};

enum class Handover { kNotYet, kAligned, kMissed };

// The hand-over rule, a pure function of the robot's pose and the hand-over
// pose: aligned when the robot is within handover_window_m of it along the
// corridor's axis, within handover_lateral_m of the axis and within
// handover_heading_deg of its direction; missed once it is more than
// handover_window_m past it without having been aligned; else not yet.
Handover handover_check(const geometry::Pose2& handover, const geometry::Pose2& robot, const HeadlandParams& params);

// The map's obstacles near a turn's path: canopies of plants and blocking
// weeds, and points every 0.25 m on the terrain's border, all within
// `reach_m` of the path's bounding box.
std::vector<control::Obstacle> map_obstacles(const field::Field& field, const Turn& turn, double reach_m);

// Obstacles from one depth image: pixels (every depth_stride_px-th) nearer
// than depth_range_m whose world point stands more than depth_min_height_m
// above the map's ground, one obstacle per occupied depth_cell_m cell (at
// its centre, radius half a cell's diagonal), in cell order. `camera` is the
// calibration at the depth image's size.
std::vector<control::Obstacle> depth_obstacles(const cv::Mat& depth_m, const control::CameraGeometry& camera,
                                               const Eigen::Isometry3d& world_from_base,
                                               const field::Terrain& terrain, const HeadlandParams& params);

struct HeadlandCommand {
  double v = 0, omega = 0;
  bool admissible = true;   // false: the DWA found no admissible velocity and the robot stops
  double clearance_m = 0;   // the chosen arc's (DWA only)
};

// Follows one turn. Keeps only where the robot is along the path, so that a
// path that folds back (a U-turn) is never read on its other leg.
class HeadlandDriver {
 public:
  // `dwa`: the DWA's settings with the robot's limits applied.
  HeadlandDriver(const Turn& turn, std::vector<control::Obstacle> map_obstacles, const HeadlandParams& params,
                 const control::DwaParams& dwa);

  // Where the robot is now; searched near the last place found.
  PathPoint locate(const geometry::Pose2& pose);
  // Leave: pure pursuit of the path point lookahead_m ahead at dwa.v_max.
  HeadlandCommand leave(const geometry::Pose2& pose);
  // Headland: the DWA towards the path point lookahead_m ahead (and its
  // direction there), the map's obstacles near the robot and `seen`
  // (depth_obstacles) avoided, less the depth cells that lie within a mapped
  // obstacle (5 cm of slack: the map has them); its window is around
  // (v_now, omega_now).
  HeadlandCommand drive(const geometry::Pose2& pose, double v_now, double omega_now,
                        const std::vector<control::Obstacle>& seen);

  // The robot's yaw response, estimated as it goes: on every frame that
  // commands a turn of at least 0.2 rad/s, the estimate moves a tenth of
  // the way to measured / commanded (clamped to [0.2, 1]); the DWA's
  // rollouts use it. It starts at dwa.yaw_response.
  void observe(double omega_commanded, double omega_measured);
  double yaw_response() const { return dwa_.yaw_response; }

  const Turn& turn() const { return turn_; }
  double progress_m() const { return progress_m_; }

 private:
  Turn turn_;
  std::vector<control::Obstacle> map_;
  HeadlandParams params_;
  control::DwaParams dwa_;
  std::vector<double> cumulative_;  // arc length at each path point
  double progress_m_ = 0;
};

}  // namespace lavender::mission
