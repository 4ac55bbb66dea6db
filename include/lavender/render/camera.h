// The RGB-D camera: pinhole intrinsics from the image size and fields of
// view, the mount on the robot, the valid depth range and the sensor-noise
// settings. Keys are the config keys under `camera.`.
//
// The default is the RealSense D435's colour stream (about 69° x 42°, 16:9)
// rendered straight at the network's 224 x 224, so pixels are anisotropic, as
// if the 16:9 frame had been resized; other sizes (640 x 480...) are a `--set`
// away.
//
// Frames: the camera frame is body-like, x along the optical axis, y left,
// z up (REP-103), so a mount pitch reads as in the robot's frame. Pixel (u, v)
// has its centre at (u + 0.5, v + 0.5), row 0 at the top; a point at camera
// coordinates (x, y, z) projects to u + 0.5 = cx - fx * y / x,
// v + 0.5 = cy - fy * z / x, and its depth (the D435's, along the optical
// axis, not along the ray) is x.
//
// Threading: plain values and pure functions.
#pragma once

#include <vector>

#include <Eigen/Geometry>

#include "lavender/config/visit.h"
#include "lavender/geometry/pose.h"

namespace lavender::field {
struct Terrain;
}

namespace lavender::render {

// Where the camera sits on the robot, relative to the base frame.
struct MountParams {
  double forward_m = 0.40;  // along the base's x (the Husky's front plate)
  double lateral_m = 0.0;   // along the base's y, positive left
  double height_m = 0.55;   // along the base's z, above the base origin
  double pitch_deg = 15.0;  // downwards; 15° keeps the horizon in view and the near row below it

  template <class V>
  void visit(V& v) {
    v("forward_m", forward_m);
    v("lateral_m", lateral_m);
    v("height_m", height_m);
    v("pitch_deg", pitch_deg, config::in_range(-90, 90));
  }
};

// Depth noise of a stereo camera: the error grows with the square of the
// distance (disparity quantisation), and some pixels have no reading.
struct DepthNoiseParams {
  double sigma_at_1m_m = 0.0;  // standard deviation at 1 m; sigma(z) = sigma_at_1m_m * z^2 (D435: about 0.002)
  double hole_fraction = 0.0;  // share of valid pixels that read 0 instead

  template <class V>
  void visit(V& v) {
    v("sigma_at_1m_m", sigma_at_1m_m, config::non_negative());
    v("hole_fraction", hole_fraction, config::in_range(0, 1));
  }
};

struct CameraParams {
  int width = 224;             // px
  int height = 224;            // px
  double hfov_deg = 69.4;      // D435 colour stream, horizontal
  double vfov_deg = 42.5;      // D435 colour stream, vertical
  MountParams mount;
  double depth_min_m = 0.28;   // the D435 reads nothing nearer (its minimum at 848 x 480)
  double depth_max_m = 10.0;   // nor farther than this
  DepthNoiseParams depth_noise;
  double rgb_noise = 0.0;      // standard deviation of per-channel noise, in 8-bit levels
  double exposure = 1.0;       // multiplies the scene's linear radiance before encoding

  template <class V>
  void visit(V& v) {
    v("width", width, config::int_in_range(1, 8192));
    v("height", height, config::int_in_range(1, 8192));
    v("hfov_deg", hfov_deg, config::in_open_range(0, 180));
    v("vfov_deg", vfov_deg, config::in_open_range(0, 180));
    v("mount", mount);
    v("depth_min_m", depth_min_m, config::positive());
    v("depth_max_m", depth_max_m, config::positive());
    v("depth_noise", depth_noise);
    v("rgb_noise", rgb_noise, config::non_negative());
    v("exposure", exposure, config::positive());
  }
  void validate(const config::Checker& c) const;
};

// Pinhole intrinsics in pixels; the principal point is the image centre.
struct Intrinsics {
  int width = 0;
  int height = 0;
  double fx = 0;  // = (width / 2) / tan(hfov / 2)
  double fy = 0;  // = (height / 2) / tan(vfov / 2)
  double cx = 0;  // = width / 2
  double cy = 0;  // = height / 2
};
Intrinsics intrinsics(const CameraParams& camera);

// The camera frame in the base frame: the mount's translation, then its
// downward pitch.
Eigen::Isometry3d base_from_camera(const MountParams& mount);

// The camera's pose from the robot base's full 3-D pose (from the physics).
Eigen::Isometry3d world_from_camera(const Eigen::Isometry3d& world_from_base, const MountParams& mount);

// A base pose from position and roll, pitch, yaw (rad, applied as
// Rz(yaw) * Ry(pitch) * Rx(roll), REP-103).
Eigen::Isometry3d base_pose(double x, double y, double z, double roll, double pitch, double yaw);

// A planar pose set on the terrain: the base origin at the ground height
// under (x, y), rolled and pitched to the terrain's local slope.
Eigen::Isometry3d base_pose_on_terrain(const field::Terrain& terrain, const geometry::Pose2& pose);

}  // namespace lavender::render
