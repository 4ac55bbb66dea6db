// The camera frames of a ROS 1 bag, for replay and export: colour (rgb8 or
// bgr8), depth (16UC1 in mm, or 32FC1 in m; 0 = no reading) and a recorded
// mask (mono8, nonzero = crop), each paired with a reference stream (the
// colour, or the depth when colour is neither needed nor there) by header
// stamp: the nearest message within half a frame period (half the median
// interval of the reference stream's stamps). Reference frames without a
// depth partner are skipped and counted; a frame without a mask partner is
// kept and says so (masked()): a coverage run's headland frames, where
// nothing segments.
//
// With each frame, when the bag has them: the wheel odometry at its stamp
// (/odom: the message of that stamp, else interpolated between the two
// around it) and the camera's calibration (the first camera_info, and the
// camera's pose from /tf_static, base_link to the camera_info's frame).
//
// Everything is checked when the bag is opened, before any frame is
// handed out; a frame's images are decoded when it is loaded, so a long
// bag is not held in memory. Errors are InputError naming the file and the
// topic or the reason: not a bag, truncated, a topic missing or of another
// type, an encoding not listed above, images of mismatching sizes, no pairs.
#pragma once

#include <cstddef>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include <Eigen/Geometry>

#include "lavender/bag/topics.h"
#include "lavender/geometry/pose.h"
#include "lavender/perception/segmenter.h"

namespace lavender::bag {

struct FrameNeeds {
  bool rgb = false;   // colour must be there (else used when there)
  bool mask = false;  // the mask topic must be there, with a mask for some frame (else used when there)
};

// The recording camera: pinhole intrinsics at the images' size in the
// renderer's convention (render/camera.h: pixel centres at u + 0.5; ROS's
// camera_info has them at whole numbers), and the camera frame (x along the
// optical axis, y left, z up) in base_link when /tf_static links them.
struct Calibration {
  int width = 0, height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  std::optional<Eigen::Isometry3d> base_from_camera;
};

class BagFrames {
 public:
  BagFrames(const std::filesystem::path& bag, const Topics& topics, const FrameNeeds& needs);
  ~BagFrames();
  BagFrames(const BagFrames&) = delete;
  BagFrames& operator=(const BagFrames&) = delete;

  std::size_t size() const;
  std::size_t unpaired() const;   // reference frames skipped for want of a depth partner
  bool has_rgb() const;
  bool has_mask() const;           // the bag has the mask topic
  bool masked(std::size_t i) const;  // frame i has a mask
  std::size_t unmasked() const;    // frames without a mask
  // The wheel odometry's pose (odom frame) at frame i's stamp; none without
  // /odom or outside its span.
  std::optional<geometry::Pose2> odometry(std::size_t i) const;
  const std::optional<Calibration>& calibration() const;
  double stamp_s(std::size_t i) const;  // the reference message's header stamp
  // Frame i at the bag's own sizes: rgb (RGB order) and mask (0/1) empty
  // when the bag has none; depth in metres.
  perception::Frame load(std::size_t i) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Writes every frame as a replay folder (replay/recording.h):
// NNNNNN_rgb.png, NNNNNN_depth.png (16-bit mm) and NNNNNN_mask.png when the
// frame has one, numbered from 0 as the frames are; a mask of another size
// than the depth is resized to it (nearest). Depth is rounded to the mm,
// except that a pixel within half a mm of `depth_threshold_m`
// (controller.depth_threshold_m) is rounded to its own side of that cut
// (1 mm off at most), so that the paper's controller decides on the folder
// as on the bag.
void export_frames(const BagFrames& frames, const std::filesystem::path& out_dir, double depth_threshold_m);

}  // namespace lavender::bag
