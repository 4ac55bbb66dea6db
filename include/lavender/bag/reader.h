// The camera frames of a ROS 1 bag, for replay and export: colour (rgb8 or
// bgr8), depth (16UC1 in mm, or 32FC1 in m; 0 = no reading) and a recorded
// mask (mono8, nonzero = crop), each paired with a reference stream (the
// colour, or the depth when colour is neither needed nor there) by header
// stamp: the nearest message within half a frame period (half the median
// interval of the reference stream's stamps). Reference frames with no
// partner are skipped and counted.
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
#include <string>

#include "lavender/bag/topics.h"
#include "lavender/perception/segmenter.h"

namespace lavender::bag {

struct FrameNeeds {
  bool rgb = false;   // colour must be there (else used when there)
  bool mask = false;  // the mask topic must be there (else used when there)
};

class BagFrames {
 public:
  BagFrames(const std::filesystem::path& bag, const Topics& topics, const FrameNeeds& needs);
  ~BagFrames();
  BagFrames(const BagFrames&) = delete;
  BagFrames& operator=(const BagFrames&) = delete;

  std::size_t size() const;
  std::size_t unpaired() const;   // reference frames skipped for want of a partner
  bool has_rgb() const;
  bool has_mask() const;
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
// bag has them, numbered from 0; a mask of another size than the depth is
// resized to it (nearest). Returns the number of frames written.
std::size_t export_frames(const BagFrames& frames, const std::filesystem::path& out_dir);

}  // namespace lavender::bag
