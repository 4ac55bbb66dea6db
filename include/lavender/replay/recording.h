// A folder of recorded frames: NNNNNN_rgb.png, NNNNNN_depth.png (16-bit mm,
// 0 = no reading) and NNNNNN_mask.png (8-bit, nonzero = crop), taken in index
// order, and no_mask.txt when some frames were recorded without a mask (one
// NNNNNN a line: a coverage run's leave and headland frames, where nothing
// segments; lavender export-bag writes it). Other files in the folder are
// ignored.
#pragma once

#include <filesystem>
#include <optional>
#include <vector>

#include "lavender/perception/segmenter.h"

namespace lavender::replay {

struct FrameFiles {
  long long index = 0;
  std::optional<std::filesystem::path> rgb, depth, mask;  // mask: none for a frame listed in no_mask.txt
};

// The frames recorded without a mask, one a line.
inline constexpr const char* kNoMaskList = "no_mask.txt";

struct RecordingNeeds {
  bool rgb = false;   // the colour and nn segmenters read RGB
  bool mask = false;  // the mask segmenter reads recorded masks
};

// Lists the frames of a folder in index order. Throws InputError when the
// folder is missing, a file, empty or unreadable, holds no frames, or a frame
// lacks a file it needs (the message names the missing file). A mask is
// needed by every frame but those no_mask.txt lists, and none of those may
// have one; a line of no_mask.txt that is not a frame of the folder, or
// not digits, is refused naming the file and the line.
std::vector<FrameFiles> scan_recording(const std::filesystem::path& dir, const RecordingNeeds& needs);

// Writes no_mask.txt into `dir` listing `indices`, unless there are none.
void write_no_mask_list(const std::filesystem::path& dir, const std::vector<long long>& indices);

// A frame's images (RGB and mask may be empty) resized to width x height
// as load_frame does; the frames of a bag go through it too.
perception::Frame fit_frame(const cv::Mat& rgb, const cv::Mat& depth_m, const cv::Mat& mask, int width, int height);

// Reads one frame and resizes it to width x height (area averaging for RGB,
// nearest neighbour for depth and masks, so no value is invented); the mask
// is empty for a frame without one. Throws
// InputError naming the file when an image is unreadable, a depth PNG is not
// 16-bit, or the images of one frame differ in size.
perception::Frame load_frame(const FrameFiles& files, const RecordingNeeds& needs, int width, int height);

}  // namespace lavender::replay
