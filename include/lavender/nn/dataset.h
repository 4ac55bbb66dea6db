// The on-disk layout of a segmentation dataset, shared by `lavender dataset`
// (which writes it), `lavender train`, `lavender eval-seg` and `lavender replay`.
//
//   DIR/NNNNNN_rgb.png    8-bit RGB PNG (required), NNNNNN = 6-digit frame id from 000000
//   DIR/NNNNNN_mask.png   8-bit PNG, nonzero = crop (required), same size as the RGB
//   DIR/NNNNNN_depth.png  16-bit PNG, millimetres, 0 = no reading (optional)
//   DIR/index.jsonl       optional; one JSON object per line, per frame:
//       {"frame": "000123", "conditions": {"lighting": "low_sun", "growth_stage": "young", "weeds": "dense"}}
//     "frame" names the frame id; "conditions" maps a condition name to its value
//     (strings; numbers and booleans are read as their JSON text). Other keys
//     on a line (poses, seeds, world names...) are the generator's and ignored here.
//     Evaluation reports metrics per condition name and value. A frame absent
//     from the index simply has no conditions.
//   DIR/dataset.json      optional; how the folder was made, as lavender dataset
//       writes it: {"command": "lavender dataset --worlds ... --seed 2026 --out DIR",
//       "seed": 2026}. Model cards name their data by it (see train.h).
//
// Frames are ordered by id. Anything else in DIR is ignored.
#pragma once

#include <filesystem>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace lavender::nn {

struct FrameRecord {
  std::string id;                                 // "000123"
  std::filesystem::path rgb, mask, depth;         // depth empty when absent
  std::map<std::string, std::string> conditions;  // from index.jsonl
};

struct Dataset {
  std::filesystem::path dir;
  std::vector<FrameRecord> frames;     // sorted by id
  std::optional<std::string> command;  // from dataset.json, if there is one
  std::optional<std::uint64_t> seed;   // from dataset.json, if there is one
};

// File names of frame `index` in `dir` ("000123_rgb.png" ...), for writers.
std::string frame_id(int index);
std::filesystem::path rgb_path(const std::filesystem::path& dir, const std::string& id);
std::filesystem::path mask_path(const std::filesystem::path& dir, const std::string& id);
std::filesystem::path depth_path(const std::filesystem::path& dir, const std::string& id);
inline constexpr const char* kIndexFile = "index.jsonl";
inline constexpr const char* kProvenanceFile = "dataset.json";

// Lists and checks a dataset folder: throws InputError naming the folder or
// file when the folder is missing, empty or has no frames, a frame lacks its
// mask, the index is empty, an index line is malformed or names an unknown
// frame, or dataset.json is not {"command": string, "seed": integer}.
Dataset scan_dataset(const std::filesystem::path& dir);

// A frame's images, resized to `size` x `size` if they differ (area
// interpolation for RGB, nearest for the mask); size 0 keeps them as they are.
// Throws InputError naming the file when an image is unreadable or the mask's
// size differs from the RGB's.
struct LoadedFrame {
  cv::Mat rgb;   // CV_8UC3, RGB order
  cv::Mat mask;  // CV_8U, 0/1
};
LoadedFrame load_frame(const FrameRecord& frame, int size = 0);

}  // namespace lavender::nn
